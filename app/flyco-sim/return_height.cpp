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

namespace {

bool under_structure(const Eigen::Vector3d& at, std::span<const Eigen::Vector3f> structure, double r2) {
  for (const Eigen::Vector3f& p : structure) {
    if (!p.allFinite() || double(p.z()) <= at.z()) continue;
    if ((p.head<2>().cast<double>() - at.head<2>()).squaredNorm() <= r2) return true;
  }
  return false;
}

}  // namespace

std::optional<Eigen::Vector3d> way_out_from_under(const Eigen::Vector3d& drone, const Eigen::Vector2d& home,
                                                  std::span<const Eigen::Vector3f> structure, double overhead_m, double clear_m,
                                                  double step_m) {
  if (!drone.allFinite() || !home.allFinite() || !(step_m > 0)) return std::nullopt;
  if (!under_structure(drone, structure, overhead_m * overhead_m)) return drone;
  const Eigen::Vector2d along = home - drone.head<2>();
  const double length = along.norm();
  if (length <= 0) return std::nullopt;
  for (double s = step_m; s < length + step_m; s += step_m) {
    Eigen::Vector3d at = drone;
    at.head<2>() += along * (std::min(s, length) / length);
    if (!under_structure(at, structure, clear_m * clear_m)) return at;
  }
  return std::nullopt;
}

}  // namespace flyco::sim_app
