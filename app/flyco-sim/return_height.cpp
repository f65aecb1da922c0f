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

namespace {

enum class Side { kBelow, kAbove };

// Some finite point of `structure` on `side` of `at` (below: at or under its height; above:
// higher) lies within `radius_m` of it horizontally.
bool structure_near(const Eigen::Vector3d& at, std::span<const Eigen::Vector3f> structure, double radius_m, Side side) {
  const double r2 = radius_m * radius_m;
  for (const Eigen::Vector3f& p : structure) {
    if (!p.allFinite() || (double(p.z()) > at.z()) != (side == Side::kAbove)) continue;
    if ((p.head<2>().cast<double>() - at.head<2>()).squaredNorm() <= r2) return true;
  }
  return false;
}

}  // namespace

bool over_structure(const Eigen::Vector3d& drone, std::span<const Eigen::Vector3f> structure, double radius_m) {
  return drone.allFinite() && structure_near(drone, structure, radius_m, Side::kBelow);
}

std::optional<Eigen::Vector3d> way_out_from_under(const Eigen::Vector3d& drone, const Eigen::Vector2d& home,
                                                  std::span<const Eigen::Vector3f> structure, double overhead_m, double clear_m,
                                                  double step_m) {
  if (!drone.allFinite() || !home.allFinite() || !(step_m > 0)) return std::nullopt;
  if (!structure_near(drone, structure, overhead_m, Side::kAbove)) return drone;
  const Eigen::Vector2d along = home - drone.head<2>();
  const double length = along.norm();
  if (length <= 0) return std::nullopt;
  for (double s = step_m; s < length + step_m; s += step_m) {
    Eigen::Vector3d at = drone;
    at.head<2>() += along * (std::min(s, length) / length);
    if (!structure_near(at, structure, clear_m, Side::kAbove)) return at;
  }
  return std::nullopt;
}

}  // namespace flyco::sim_app
