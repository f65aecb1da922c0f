// SPDX-License-Identifier: Apache-2.0
#pragma once
// Coverage targets the camera keeps missing from the viewpoint that was planned to see them,
// with the drone there. The planner's frustum is a model: the camera sits a few decimetres off
// the drone's position on its gimbal, and the gimbal settles a degree or two off the planned
// pitch, so a target at the edge of a viewpoint's planned view can stay unseen however long
// the drone waits there. Such a viewpoint keeps something open to see, stays in the route, and
// being the nearest it heads it again every cycle: on the water tower (upper bound, seed 1) the
// drone circled one for 700 s, for a single target, until the scan time ran out. So each
// planning cycle spent at a route's first viewpoint counts a miss against each target it was
// to see and that is still unseen, and a target missed `misses_to_write_off` times is no
// longer planned for. It still counts against completeness: only the planner forgets it.
#include <cmath>
#include <cstdint>

#include "flyco/planning/camera_model.hpp"
#include "flyco/planning/facing_cell_map.hpp"
#include "flyco/planning/triangle_bvh.hpp"
#include "flyco/planning/viewpoint_generation.hpp"

namespace flyco::planning {

struct MissedTargetConfig {
  float cell = 0.35F;  // m, as the camera coverage record's (a miss counts for the targets next to it)
  // Planning cycles (1 Hz) at a viewpoint with the target still unseen. One is the cycle the
  // drone arrives in, before the camera has turned to the view; three leave two more for it.
  std::uint32_t misses_to_write_off = 3;
};

class MissedTargetRecord {
 public:
  explicit MissedTargetRecord(MissedTargetConfig config = {}) : c_(config), cells_(config.cell) {}

  // The drone is at `viewpoint` this cycle: each of `targets` its frustum sees past `bvh` and
  // `observed` does not hold (null: nothing observed) counts one miss. Returns how many did.
  std::size_t count_misses(const Viewpoint& viewpoint, const CameraModel& camera, const CoverageTargets& targets,
                           const TriangleBvh& bvh, const ObservedSurface* observed);

  // Missed often enough next to `p`, facing within acos(cos_max) of `normal`.
  bool written_off(const Eigen::Vector3f& p, const Eigen::Vector3f& normal, float cos_max) const;
  std::size_t written_off_cells() const { return written_off_; }
  void clear();

 private:
  struct Misses {
    std::uint32_t count = 0;
    std::uint64_t last_cycle = 0;  // a cycle counts once per cell however many targets fall in it
  };
  MissedTargetConfig c_;
  FacingCellMap<Misses> cells_;
  std::uint64_t cycles_ = 0;
  std::size_t written_off_ = 0;
};

// What the planner plans for: `seen` and what `missed` has written off (either may be null).
class SeenOrWrittenOff final : public ObservedSurface {
 public:
  // A written-off mark counts for targets facing within the camera's incidence limit of it.
  SeenOrWrittenOff(const ObservedSurface* seen, const MissedTargetRecord* missed, const CameraModel& camera)
      : seen_(seen), missed_(missed), cos_max_(std::cos(camera.max_incidence)) {}
  bool observed(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const override {
    return (seen_ != nullptr && seen_->observed(p, normal)) || (missed_ != nullptr && missed_->written_off(p, normal, cos_max_));
  }

 private:
  const ObservedSurface* seen_;
  const MissedTargetRecord* missed_;
  float cos_max_;
};

}  // namespace flyco::planning
