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

}  // namespace flyco::sim_app
