// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the camera has seen of the target so far, onboard: the planner's ObservedSurface (it
// plans only for the rest) and the mission's completion measure (the share of the predicted
// surface seen). Each camera view marks the coverage targets of the current predicted mesh it
// sees as the paper's completeness counts them (with the planner's incidence margin,
// kPlannedIncidenceDeg): in the image, within range, at an incidence of at most
// max_incidence_deg, with no mesh triangle in between. Marks are kept per world cell
// and facing (the normal's nearest of six axis directions), so they outlive the prediction
// that produced them: the next prediction's targets fall near, not on, the old ones, and a
// target counts as seen when a cell next to it holds a mark facing within 70 degrees of its
// normal. The facing keeps the far side of a thin predicted wall from counting as seen.
// Each mark counts the views that made it: the planner plans for what no view has seen yet,
// the completion measure counts what completion_views views have seen, as the paper's
// completeness does (two images); with one, the mission ended with a corner of the shed seen
// by no image and the estimate at 95%.
//
// A variant keeps the views too (CameraCoverageConfig::view_log) and, for a new prediction,
// asks them again about its targets that no mark credits (recheck): the marks are where the
// targets were when the views came, and a prediction that moves a seen wall by 0.5-1 m, a few
// cells, leaves the moved wall unseen. On the fire station (seed 3, 326-351 s) 80 % of the
// route's targets were such: on the true surface, seen by two delivered images, yet unmarked,
// because the west wall's upper part was predicted 0.5-0.8 m out of where the views saw it.
//
// With a mask (add_view's `eligible`), only the views of eligible targets count; a cell a view
// saw only ineligible targets in is imaged() and nothing more, for a planner that leaves imaged
// guessed surface alone (ImagedGuessObserved). Without one, imaged() is observed().
#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <vector>

#include "flyco/planning/camera_model.hpp"
#include "flyco/planning/facing_cell_map.hpp"
#include "flyco/planning/triangle_bvh.hpp"
#include "flyco/planning/viewpoint_generation.hpp"

namespace flyco::planning {

struct PinholeView {
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();  // optical frame (x right, y down, z forward)
  double fx = 0, fy = 0, cx = 0, cy = 0;  // px
  int width = 0, height = 0;              // px
};

struct CameraCoverageConfig {
  float cell = 0.35F;               // m; a target counts as seen with a marked cell within one cell
  float min_range = 0.5F;           // m
  float max_range = 8.0F;           // m (the planner's camera range)
  float max_incidence_deg = kPlannedIncidenceDeg;  // between the surface normal and the ray to the camera
  int completion_views = 2;         // views a target needs to count in covered_share
  // Cells either side of a target's own within which a mark makes it observed for the planner
  // (observed()); the completion measure looks completion_reach cells either side. A variant
  // (flyco-sim --observed-reach): a prediction that moves a seen wall 0.5-1 m leaves it outside
  // one cell's reach, so it reads unseen and is planned for again. With 2, fire station seeds
  // 1-3 gave 451.2 s / 99.5 %, a return on a planner failure at 75.5 %, and 446.3 s / 96.6 %,
  // against 427.5 s / 97.0 %, 513.0 s / 99.2 % and 477.3 s / 99.2 % with 1 (issue 8, session 28).
  // Seeds 2 and 3 with 1 were flown on an AVX2 machine, the rest on AVX-512, where seed 3 with 1
  // gives 557.6 s / 97.7 %: to be flown again on one machine before it is judged.
  int planner_reach = 1;
  // Cells either side within which a mark counts for the completion measure (views_of). 1 is
  // what the benchmark flies. A variant (flyco-sim --own-cell-marks) takes 0 here and for
  // planner_reach, leaving the moved surface to the recheck: on the fire station's seed 5, 4.0 %
  // of the true surface was missed by the delivered images yet lay within 0.7 m of a target
  // credited with two views, and for 70 % of those the target itself was in fewer than two
  // images' view even without occlusion; the marks that credited it lay up to a cell or two
  // away, at the edge of what the images took (issue 8, session 43).
  int completion_reach = 1;
  // Views a target needs before the planner stops planning for it (observed()). 1: the planner
  // leaves what any view saw, and the second view the completion measure asks for comes as the
  // drone flies past; the fire station's seed 5 with the map's free space ended with 3.4 % of
  // the true surface in one delivered image only, such as the north wall's bottom metre, which
  // one image looking down from 3 m took (issue 8, session 43). A variant (flyco-sim
  // --planner-views): completion_views, so that the planner flies for the second view too.
  int planner_views = 1;
  // Views kept for recheck, as pose and intrinsics (about 300 bytes each; when full, the oldest
  // make way: their marks stay). 0: none kept, no recheck.
  std::size_t view_log = 0;
};

class CameraCoverageRecord final : public ObservedSurface {
 public:
  explicit CameraCoverageRecord(CameraCoverageConfig config = {}) : c_(config), cells_(config.cell) { log_.reserve(c_.view_log); }

  // Marks what `view` sees of `targets`, occluded by the triangles in `bvh` (the predicted
  // mesh). Returns how many targets it saw. A view that is not finite is ignored. `eligible`,
  // when not empty (one entry per target, as recheck's; of another length, nothing is marked),
  // limits the marks that count (observed(), views_of()) to the targets whose entry is not 0; the
  // others it sees are only imaged(). The view is kept for recheck either way.
  std::size_t add_view(const PinholeView& view, const CoverageTargets& targets, const TriangleBvh& bvh,
                       std::span<const std::uint8_t> eligible = {});
  // Keeps `view` for recheck without marking (a view before there is a mesh to mark on).
  void log_view(const PinholeView& view);
  // Asks the kept views about each of `targets` that has fewer than completion_views views
  // (views_of): those that see it now, past `bvh`, are counted on its own cell. Returns how many
  // targets gained. Costs targets x kept views range checks: the prediction's rate, not the
  // camera's. `eligible`, when not empty (one entry per target; of another length, nothing is
  // rechecked), limits the recheck to the targets whose entry is not 0: a kept view credits
  // where the surface is now, and where it is only guessed (no target point measured near it),
  // it credits the guess.
  std::size_t recheck(const CoverageTargets& targets, const TriangleBvh& bvh, std::span<const std::uint8_t> eligible = {});
  std::size_t logged_views() const { return log_.size(); }

  // Seen by at least planner_views views that count (what the planner no longer plans for).
  bool observed(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const override;
  // Seen by at least one view, eligible or not, at observed()'s reach and at least one cell:
  // without masks, with one planner view and a planner reach of 1 or more, observed().
  bool imaged(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const;
  // The most views any mark within completion_reach cells of `p`, facing within the incidence
  // of `normal`, holds.
  int views_of(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const;
  // Area-weighted share of `targets` seen by completion_views views (0 for none).
  double covered_share(const CoverageTargets& targets) const;
  std::size_t marked_cells() const { return cells_.size(); }
  void clear() { cells_.clear(); }

 private:
  struct Mark {
    std::uint32_t views = 0;      // distinct views that marked the cell (of eligible targets)
    bool imaged = false;          // a view saw a target in the cell, eligible or not (every mark with views has it)
    std::uint64_t last_view = 0;  // the latest of them (a view marks a cell once however many targets fall in it)
  };
  // A view with what the visibility test derives from its pose.
  struct ViewGeometry {
    PinholeView view;
    Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
    Eigen::Vector3f eye = Eigen::Vector3f::Zero();
  };
  static bool usable(const PinholeView& view);
  static ViewGeometry geometry_of(const PinholeView& view);
  void keep(const ViewGeometry& view);  // into the ring, when view_log > 0
  // In range, within the incidence limit, in the image and in line of sight past `bvh`.
  bool sees(const ViewGeometry& view, const Eigen::Vector3f& p, const Eigen::Vector3f& normal, const TriangleBvh& bvh,
            float cos_max) const;
  float cos_max_incidence() const;
  // Whether a mark within `reach` cells of `p`, facing within the incidence of `normal`, holds.
  template <typename Holds>
  bool any_mark_near(const Eigen::Vector3f& p, const Eigen::Vector3f& normal, int reach, Holds&& holds) const;

  CameraCoverageConfig c_;
  FacingCellMap<Mark> cells_;
  std::uint64_t views_added_ = 0;
  std::vector<ViewGeometry> log_;  // ring of at most view_log, allocated at construction
  std::size_t log_next_ = 0;
};

}  // namespace flyco::planning
