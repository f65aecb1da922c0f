// SPDX-License-Identifier: Apache-2.0
#include "return_height.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::sim_app {

double return_height(double floor_m, std::span<const Eigen::Vector3f> structure, double clearance_m) {
  double height = floor_m;
  for (const Eigen::Vector3f& p : structure)
    if (p.allFinite()) height = std::max(height, double(p.z()) + clearance_m);
  return height;
}

bool over_structure(const Eigen::Vector3d& drone, std::span<const Eigen::Vector3f> structure, double radius_m) {
  if (!drone.allFinite()) return false;
  const double r2 = radius_m * radius_m;
  for (const Eigen::Vector3f& p : structure) {
    if (!p.allFinite() || double(p.z()) > drone.z()) continue;
    if ((p.head<2>().cast<double>() - drone.head<2>()).squaredNorm() <= r2) return true;
  }
  return false;
}

}  // namespace flyco::sim_app
