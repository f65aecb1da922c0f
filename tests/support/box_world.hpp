// SPDX-License-Identifier: Apache-2.0
#pragma once
// A local planner's map made of axis-aligned boxes, with the exact distance and its gradient:
// the unit tests' stand-in for the mapping stage's distance field. Boxes can be added while a
// test runs, as obstacles the LiDAR has just seen.
#include <vector>

#include "flyco/planning/local_planner.hpp"

namespace flyco::test {

struct Box {
  Eigen::Vector3d lo, hi;
};

class BoxWorld final : public planning::LocalPlannerMap {
 public:
  explicit BoxWorld(std::vector<Box> boxes = {}) : boxes_(std::move(boxes)) {}
  void add(const Box& b) { boxes_.push_back(b); }

  float clearance(const Eigen::Vector3f& p) const override {
    Eigen::Vector3d g;
    return float(distance(p.cast<double>(), g));
  }
  bool known(const Eigen::Vector3f&) const override { return true; }
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const override {
    double best = 10.0;
    gradient = Eigen::Vector3d::UnitZ();
    for (const Box& b : boxes_) {
      const Eigen::Vector3d d = (b.lo - p).cwiseMax(p - b.hi).cwiseMax(0.0);
      const double r = d.norm();
      if (r < best) {
        best = r;
        // Outside the box the gradient points from its nearest point to p.
        const Eigen::Vector3d nearest = p.cwiseMax(b.lo).cwiseMin(b.hi);
        gradient = r > 1e-9 ? Eigen::Vector3d((p - nearest) / r) : Eigen::Vector3d::UnitZ();
      }
    }
    return best;
  }

 private:
  std::vector<Box> boxes_;
};

// A wall at x in [4.5, 4.9] with (or without) a 2 x 2 m door at y in [1, 3], z in [1, 3].
inline std::vector<Box> wall_with_door(bool door) {
  if (!door) return {{{4.5, -10, -1}, {4.9, 10, 10}}};
  return {{{4.5, -10, -1}, {4.9, 1, 10}}, {{4.5, 3, -1}, {4.9, 10, 10}}, {{4.5, 1, -1}, {4.9, 3, 1}}, {{4.5, 1, 3}, {4.9, 3, 10}}};
}

}  // namespace flyco::test
