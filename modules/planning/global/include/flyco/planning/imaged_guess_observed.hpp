// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the planner reads as observed when the camera record counts only views of measured
// surface (flyco-sim --mark-support): a target a counting view has seen, or one a view has
// imaged while no mapped target point lies within the support radius of it, the predictor's
// guess of surface the LiDAR has not reached.
//
// Why: with mark support alone, imaged guessed surface earns no mark, so the planner keeps
// viewpoints for it until the LiDAR maps it; on the fire station that cost about 30 s of
// scanning against no support (issue 8, session 38). Here the planner leaves imaged guesses
// alone; once the LiDAR maps one, the mask takes it in, the record's recheck asks the kept views
// about it, and if none sees it where it now is, it reads unobserved and is planned for again.
// The completion measure still counts only the counting views (views_of).
#include <Eigen/Core>

#include "flyco/planning/camera_coverage_record.hpp"
#include "flyco/planning/point_kd_tree.hpp"
#include "flyco/planning/viewpoint_generation.hpp"

namespace flyco::planning {

class ImagedGuessObserved final : public ObservedSurface {
 public:
  // Both must outlive the cycles that read this; `mapped` holds the mapped target points the
  // record's mask was made from, `support_radius` (m) the mask's radius.
  ImagedGuessObserved(const CameraCoverageRecord* record, const PointKdTree* mapped, float support_radius)
      : record_(record), mapped_(mapped), support_radius_(support_radius) {}

  bool observed(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const override {
    if (record_->observed(p, normal)) return true;
    return record_->imaged(p, normal) && !mapped_->any_within(p, support_radius_);
  }

 private:
  const CameraCoverageRecord* record_;
  const PointKdTree* mapped_;
  float support_radius_;
};

}  // namespace flyco::planning
