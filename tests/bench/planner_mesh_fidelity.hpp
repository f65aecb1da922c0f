// SPDX-License-Identifier: Apache-2.0
#pragma once
// How close a predicted planner mesh is to the target's true outer surface, as the global
// planner feels it: its area, the share of that area within kNearM of the truth, and how far
// its facet normals there turn from the true surface's (area-weighted). The planner decides
// from the normals where a patch can be seen from (70 degrees incidence, paper, "Comparisons
// with State-of-the-Art Methods"), so a patch in the right place with a normal 45 degrees off
// asks for a viewpoint the real surface does not need. The prediction is sampled as the planner
// samples its targets. For bench_prediction --replay --truth.
#include <algorithm>
#include <cmath>
#include <vector>

#include "flyco/planning/point_kd_tree.hpp"
#include "flyco/planning/smoothed_normals.hpp"
#include "flyco/planning/surface_mesh.hpp"
#include "flyco/planning/viewpoint_generation.hpp"

namespace flyco::test {

struct MeshFidelity {
  double area_m2 = 0;
  double near_share = 0;          // of the area, within kNearM of the truth
  double normal_error_p50_deg = 0;  // over the near area
  double normal_error_p90_deg = 0;
  double normal_over_30_share = 0;  // of the near area, normals more than 30 degrees off
};

class TrueOuterSurface {
 public:
  static constexpr float kNearM = 0.5F;
  static constexpr float kTruthSpacingM = 0.05F;  // the evaluation's grid
  static constexpr float kPredictedSpacingM = 0.7F;  // the global planner's targets (0.14 x 5 m)

  explicit TrueOuterSurface(const planning::SurfaceMesh& truth) : samples_(planning::sample_surface(truth, kTruthSpacingM)) {
    tree_.build(samples_.points);
  }

  // normal_radius: the planner's target_normal_radius (0: facet normals).
  MeshFidelity compare(const planning::SurfaceMesh& predicted, float normal_radius = 0) const {
    planning::CoverageTargets patches = planning::sample_surface(predicted, kPredictedSpacingM);
    planning::smooth_target_normals(patches, normal_radius);
    struct Near {
      double degrees, area;
    };
    std::vector<Near> near;
    MeshFidelity f;
    double near_area = 0, over_30_area = 0;
    for (std::size_t i = 0; i < patches.points.size(); ++i) {
      const double area = patches.areas[i];
      f.area_m2 += area;
      const std::size_t j = tree_.nearest(patches.points[i]);
      if ((samples_.points[j] - patches.points[i]).norm() > kNearM) continue;
      // The outer mesh is closed and oriented outwards, and so is the prediction: the sign counts.
      const double c = std::clamp(double(patches.normals[i].dot(samples_.normals[j])), -1.0, 1.0);
      const double degrees = std::acos(c) * 180.0 / M_PI;
      near.push_back({degrees, area});
      near_area += area;
      over_30_area += degrees > 30 ? area : 0;
    }
    if (f.area_m2 > 0) f.near_share = near_area / f.area_m2;
    if (near.empty()) return f;
    f.normal_over_30_share = over_30_area / near_area;
    std::sort(near.begin(), near.end(), [](const Near& a, const Near& b) { return a.degrees < b.degrees; });
    // The error below which `share` of the near area lies.
    const auto area_quantile = [&](double share) {
      double below = 0;
      for (const Near& n : near)
        if ((below += n.area) >= share * near_area) return n.degrees;
      return near.back().degrees;
    };
    f.normal_error_p50_deg = area_quantile(0.5);
    f.normal_error_p90_deg = area_quantile(0.9);
    return f;
  }

 private:
  planning::CoverageTargets samples_;
  planning::PointKdTree tree_;
};

}  // namespace flyco::test
