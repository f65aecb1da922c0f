// SPDX-License-Identifier: Apache-2.0
#include "survey_route.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::sim_app {

std::vector<planning::GlobalPathPoint> lawnmower(const Eigen::AlignedBox2f& area, const Eigen::Vector2f& from,
                                                 const LawnmowerConfig& c) {
  std::vector<planning::GlobalPathPoint> out;
  if (area.isEmpty() || !(c.lane_spacing > 0) || !(c.point_step > 0)) return out;
  const Eigen::Vector2f lo = area.min(), hi = area.max();
  const int lanes = std::max(1, int(std::ceil((hi.y() - lo.y()) / c.lane_spacing)) + 1);
  const int steps = std::max(1, int(std::ceil((hi.x() - lo.x()) / c.point_step)));
  // Start at the corner nearest the drone: first lane at its y end, first pass from its x end.
  const bool from_low_y = std::abs(from.y() - lo.y()) <= std::abs(from.y() - hi.y());
  bool towards_high_x = std::abs(from.x() - lo.x()) <= std::abs(from.x() - hi.x());
  for (int lane = 0; lane < lanes; ++lane) {
    const float t = lanes == 1 ? 0.5F : float(lane) / float(lanes - 1);
    const float y = from_low_y ? lo.y() + t * (hi.y() - lo.y()) : hi.y() - t * (hi.y() - lo.y());
    const float yaw = towards_high_x ? 0.0F : float(M_PI);
    for (int s = 0; s <= steps; ++s) {
      const float u = float(s) / float(steps);
      const float x = towards_high_x ? lo.x() + u * (hi.x() - lo.x()) : hi.x() - u * (hi.x() - lo.x());
      out.push_back({x, y, c.height, c.camera_pitch, yaw, std::int32_t(out.size())});
    }
    towards_high_x = !towards_high_x;
  }
  return out;
}

void RouteProgress::reset(std::vector<planning::GlobalPathPoint> route) {
  route_ = std::move(route);
  done_ = 0;
}

void RouteProgress::update(const Eigen::Vector3f& drone, const planning::UnreachablePoints& given_up, float given_up_radius) {
  const auto at = [](const planning::GlobalPathPoint& p) { return Eigen::Vector3f(p.x, p.y, p.z); };
  std::size_t reached = done_;
  for (std::size_t i = done_; i < route_.size(); ++i)
    if ((at(route_[i]) - drone).norm() <= reach_) reached = i + 1;
  done_ = reached;
  // Given up: the local planner could not reach it (inside a building, say).
  while (done_ < route_.size() && given_up.near(at(route_[done_]), given_up_radius)) ++done_;
}

void RouteProgress::remaining(planning::GlobalPath& out) const {
  out.count = 0;
  out.truncated = route_.size() - done_ > planning::GlobalPath::kCapacity;
  for (std::size_t i = done_; i < route_.size() && out.count < planning::GlobalPath::kCapacity; ++i) out.points[out.count++] = route_[i];
}

}  // namespace flyco::sim_app
