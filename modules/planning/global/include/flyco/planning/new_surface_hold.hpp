// SPDX-License-Identifier: Apache-2.0
#pragma once
// Surface that only the newest predictions have is not planned for until `predictions` successive
// ones have it.
//
// Why it was built: on the fire station the predictor's surface flips from one second to the
// next between two shapes (about 11 k and 14-19 k triangles; false rises over the roof, halls
// behind the bay doors), and each large state sent the route to the surface it added, which the
// small state took away a second later: ours reached ~1.4x as many route leads as with the true
// mesh, at the same time per lead. This asks of a prediction's new part what consistency
// (paper, Eqs. 11-12) asks of the route: that it lasts. Real new surface waits
// predictions - 1 predictions (about a second each).
//
// What it did (issue 8's note, session 27), fire station seed 1: 494.8 s (2 predictions, 1 m)
// and 540.3 s (2 predictions, 2.5 m) against 427.5 s without it. The route's jumps of 20 or more
// viewpoints stayed as frequent (0.07 per second of scanning in all three), and the camera had
// seen 59-62 % at 200 s against 72 %: while the target is being discovered much of each
// prediction is new, and holding it slowed the first half. So flyco-sim flies without it unless
// asked (--new-surface-hold).
//
// It works on the targets, not the mesh: the mesh the planner checks safety and occlusion on
// stays the newest prediction whole. To the planner a held target reads as observed (it plans
// only for what is not), so it takes no viewpoint and holds no route this cycle.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "flyco/planning/triangle_bvh.hpp"
#include "flyco/planning/viewpoint_generation.hpp"

namespace flyco::planning {

struct NewSurfaceHoldConfig {
  // m: a target of the newest prediction within this of an earlier one's surface was in that
  // one too. Above the surface's jitter between predictions of the same shape (0.2-0.5 m), below
  // the size of what a flip adds (metres). Zero: nothing is held.
  float tolerance = 1.0F;
  // How many successive predictions, the newest among them, must have a surface before it is
  // planned for (1: none is held).
  std::size_t predictions = 2;
};

class NewSurfaceHold final : public ObservedSurface {
 public:
  explicit NewSurfaceHold(NewSurfaceHoldConfig config = {}) : config_(config) {}

  // A new prediction replaces the newest: `before_it` is the surface that was newest until
  // now, copied (the oldest dropped) as one of the predictions the next targets are checked
  // against. Off (predictions 1), nothing is copied. Allocates: the prediction's rate (about
  // 1 Hz) on the global thread.
  void push(const TriangleBvh& before_it) {
    if (config_.predictions <= 1 || before_it.empty()) return;
    if (earlier_.size() + 1 >= config_.predictions) earlier_.erase(earlier_.begin());
    earlier_.push_back(before_it);
  }
  void reset() { earlier_.clear(); }
  // What the camera saw (may be null; it must outlive the cycles that read this).
  void set_seen(const ObservedSurface* seen) { seen_ = seen; }

  // The target is not in every kept earlier prediction, so it waits. Before any is kept (the
  // first prediction) nothing is held.
  bool held(const Eigen::Vector3f& p) const {
    if (config_.tolerance <= 0) return false;
    for (const TriangleBvh& b : earlier_)
      if (!b.any_within(p, config_.tolerance)) return true;
    return false;
  }
  bool observed(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const override {
    return (seen_ != nullptr && seen_->observed(p, normal)) || held(p);
  }

 private:
  NewSurfaceHoldConfig config_;
  const ObservedSurface* seen_ = nullptr;
  std::vector<TriangleBvh> earlier_;  // oldest first, at most predictions - 1
};

}  // namespace flyco::planning
