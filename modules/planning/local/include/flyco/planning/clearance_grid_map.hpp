// SPDX-License-Identifier: Apache-2.0
#pragma once
// The local planner's map in the runtime: the mapping stage's newest clearance grid, as the
// A* (clearance, known) and the optimiser (distance and gradient) ask for it. Without a grid
// nothing is known and nothing is free, so the planner refuses to plan and the drone brakes.
#include "flyco/planning/local_planner.hpp"
#include "flyco/topics/clearance_grid.hpp"

namespace flyco::planning {

class ClearanceGridMap final : public LocalPlannerMap {
 public:
  // The grid the next queries read; it must stay unchanged while the planner runs.
  void use(const topics::ClearanceGrid* grid) { grid_ = grid; }
  const topics::ClearanceGrid* grid() const { return grid_; }

  float clearance(const Eigen::Vector3f& p) const override { return grid_ != nullptr ? grid_->clearance(p) : 0.0F; }
  bool known(const Eigen::Vector3f& p) const override { return grid_ != nullptr && grid_->known(p); }
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const override {
    Eigen::Vector3f g = Eigen::Vector3f::Zero();
    const float d = grid_ != nullptr ? grid_->clearance_and_gradient(p.cast<float>(), g) : 0.0F;
    gradient = g.cast<double>();
    return d;
  }

 private:
  const topics::ClearanceGrid* grid_ = nullptr;
};

}  // namespace flyco::planning
