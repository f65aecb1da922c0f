// SPDX-License-Identifier: Apache-2.0
// The onboard record of what the camera has seen of the predicted surface: the face a camera
// looks at is marked, the faces it cannot see (behind, or at a grazing angle) are not, and the
// marks still count for the next prediction's targets nearby; and the planner's view of it that
// leaves imaged, still unmapped surface alone (ImagedGuessObserved).
#include <gtest/gtest.h>

#include <cmath>

#include "flyco/planning/camera_coverage_record.hpp"
#include "flyco/planning/imaged_guess_observed.hpp"
#include "flyco/planning/point_kd_tree.hpp"
#include "pinhole_view.hpp"
#include "voxel_solids.hpp"

namespace flyco::planning {
namespace {

// The camera at `eye`, looking along +x.
PinholeView looking_along_x(const Eigen::Vector3d& eye) { return flyco::test::pinhole_towards(eye, eye + Eigen::Vector3d::UnitX()); }

TEST(CameraCoverageRecord, MarksTheFaceInViewAndNotTheHiddenOrGrazingOnes) {
  const SurfaceMesh box = test::box_block(4, 4, 4);  // x, y in [-2, 2], z in [0, 4]
  TriangleBvh bvh;
  bvh.build(box);
  const CoverageTargets targets = sample_surface(box, 0.5F);
  CameraCoverageConfig one_view;  // the share of what one view saw (the default wants two)
  one_view.completion_views = 1;
  CameraCoverageRecord record(one_view);
  const std::size_t seen = record.add_view(looking_along_x({-7.0, 0.0, 2.0}), targets, bvh);
  std::size_t front = 0, front_seen = 0, other_seen = 0;
  for (std::size_t i = 0; i < targets.points.size(); ++i) {
    const bool is_front = targets.normals[i].x() < -0.9F;
    const bool marked = record.observed(targets.points[i], targets.normals[i]);
    front += is_front;
    front_seen += is_front && marked;
    // A mark reaches one cell (0.35 m) around, for surface facing within 60 degrees of it:
    // none of the other faces (all at 90 degrees or more) counts.
    if (!is_front && marked) {
      ++other_seen;
      ADD_FAILURE() << "hidden or grazing target counted at " << targets.points[i].transpose();
    }
  }
  EXPECT_GT(front, 0U);
  EXPECT_EQ(front_seen, front) << "the whole face is in view, within range and head-on";
  EXPECT_GT(seen, front / 2);
  const double share = record.covered_share(targets);
  EXPECT_NEAR(share, 1.0 / 6.0, 0.01);
}

PinholeView looking_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) { return flyco::test::pinhole_towards(eye, target); }

TEST(CameraCoverageRecord, AViewBeyondThePlannedIncidenceIsNotCreditedOneWithinItIs) {
  // The front face (x = -2, normal -x) seen 7 m from its centre, at 68 degrees and at 50: the
  // planner's margin (kPlannedIncidenceDeg, 60) refuses the first, which the paper's 70 would
  // have counted, and takes the second.
  const SurfaceMesh box = test::box_block(4, 4, 4);
  TriangleBvh bvh;
  bvh.build(box);
  const CoverageTargets targets = sample_surface(box, 0.5F);
  const Eigen::Vector3d centre(-2, 0, 2);
  std::size_t nearest = 0;
  for (std::size_t i = 0; i < targets.points.size(); ++i)
    if ((targets.points[i].cast<double>() - centre).norm() < (targets.points[nearest].cast<double>() - centre).norm()) nearest = i;
  const auto seen_from = [&](double incidence_deg) {
    const double a = incidence_deg * M_PI / 180.0;
    CameraCoverageRecord record;
    record.add_view(looking_at(centre + 7.0 * Eigen::Vector3d(-std::cos(a), std::sin(a), 0), centre), targets, bvh);
    return record.observed(targets.points[nearest], targets.normals[nearest]);
  };
  EXPECT_LT(kPlannedIncidenceDeg, 70.0F);
  EXPECT_FALSE(seen_from(68.0)) << "a grazing view of a predicted face counts for nothing";
  EXPECT_TRUE(seen_from(50.0));
}

TEST(CameraCoverageRecord, OutOfRangeBehindAndNonFiniteViewsMarkNothing) {
  const SurfaceMesh box = test::box_block(4, 4, 4);
  TriangleBvh bvh;
  bvh.build(box);
  const CoverageTargets targets = sample_surface(box, 0.5F);
  CameraCoverageRecord record;
  EXPECT_EQ(record.add_view(looking_along_x({-20.0, 0.0, 2.0}), targets, bvh), 0U) << "beyond max_range";
  PinholeView away = looking_along_x({-7.0, 0.0, 2.0});
  away.world_from_camera.linear() = -away.world_from_camera.linear();  // looking along -x
  away.world_from_camera.linear().col(1) *= -1;
  EXPECT_EQ(record.add_view(away, targets, bvh), 0U) << "behind the camera";
  PinholeView bad = looking_along_x({-7.0, std::nan(""), 2.0});
  EXPECT_EQ(record.add_view(bad, targets, bvh), 0U);
  EXPECT_EQ(record.marked_cells(), 0U);
  EXPECT_EQ(record.covered_share(targets), 0.0);
}

TEST(CameraCoverageRecord, TheFarSideOfAThinWallIsNotSeenFromTheNearSide) {
  const SurfaceMesh wall = test::box_block(0.4F, 4, 4, 0.2F);  // x in [-0.2, 0.2]
  TriangleBvh bvh;
  bvh.build(wall);
  const CoverageTargets targets = sample_surface(wall, 0.5F);
  CameraCoverageRecord record;
  ASSERT_GT(record.add_view(looking_along_x({-5.0, 0.0, 2.0}), targets, bvh), 0U);
  std::size_t back = 0, back_seen = 0;
  for (std::size_t i = 0; i < targets.points.size(); ++i) {
    if (targets.normals[i].x() < 0.9F) continue;
    ++back;
    back_seen += record.observed(targets.points[i], targets.normals[i]);
  }
  EXPECT_GT(back, 0U);
  EXPECT_EQ(back_seen, 0U) << "0.4 m behind the marks, facing away";
}

TEST(CameraCoverageRecord, MarksCountForTheNextPredictionsTargetsNearby) {
  const SurfaceMesh box = test::box_block(4, 4, 4);
  TriangleBvh bvh;
  bvh.build(box);
  CameraCoverageRecord record;
  record.add_view(looking_along_x({-7.0, 0.0, 2.0}), sample_surface(box, 0.5F), bvh);
  // The next prediction: the same box 15 cm further back, sampled differently.
  SurfaceMesh moved = box;
  for (auto& v : moved.vertices) v.x() += 0.15F;
  CoverageTargets next = sample_surface(moved, 0.7F);
  std::size_t front = 0, front_seen = 0;
  for (std::size_t i = 0; i < next.points.size(); ++i) {
    if (next.normals[i].x() > -0.9F) continue;
    ++front;
    front_seen += record.observed(next.points[i], next.normals[i]);
  }
  EXPECT_EQ(front_seen, front);
}

// The targets facing -x (a box's front face as the cameras here see it).
CoverageTargets front_face_of(const CoverageTargets& all) {
  CoverageTargets front;
  for (std::size_t i = 0; i < all.points.size(); ++i) {
    if (all.normals[i].x() > -0.9F) continue;
    front.points.push_back(all.points[i]);
    front.normals.push_back(all.normals[i]);
    front.areas.push_back(all.areas[i]);
  }
  return front;
}

// The 4 m box of these tests with its front face's targets (x = -2, normal -x).
struct BoxFront {
  SurfaceMesh box = test::box_block(4, 4, 4);
  TriangleBvh bvh;
  CoverageTargets front;
  BoxFront() {
    bvh.build(box);
    front = front_face_of(sample_surface(box, 0.5F));
  }
};

TEST(CameraCoverageRecord, ThePlannersReachWidensObservedAndLeavesTheCompletionMeasure) {
  // A prediction that moves the front face 0.8 m back (two cells of 0.35 m): the marks of the
  // old face reach its targets only with planner_reach = 2; the completion measure still looks
  // one cell either side, so it does not count them.
  SurfaceMesh moved = test::box_block(4, 4, 4);
  TriangleBvh seen_bvh;
  seen_bvh.build(moved);
  const CoverageTargets seen_targets = sample_surface(moved, 0.5F);
  for (auto& v : moved.vertices)
    if (v.x() < 0) v.x() += 0.8F;  // the front face at x = -1.2
  const CoverageTargets front = front_face_of(sample_surface(moved, 0.5F));
  ASSERT_FALSE(front.points.empty());
  CameraCoverageConfig one_view;
  one_view.completion_views = 1;
  CameraCoverageConfig wide = one_view;
  wide.planner_reach = 2;
  CameraCoverageRecord near_only(one_view), reaching(wide);
  ASSERT_GT(near_only.add_view(looking_along_x({-7.0, 0.0, 2.0}), seen_targets, seen_bvh), 0U);
  ASSERT_GT(reaching.add_view(looking_along_x({-7.0, 0.0, 2.0}), seen_targets, seen_bvh), 0U);
  for (std::size_t i = 0; i < front.points.size(); ++i) {
    EXPECT_FALSE(near_only.observed(front.points[i], front.normals[i])) << front.points[i].transpose();
    EXPECT_TRUE(reaching.observed(front.points[i], front.normals[i])) << front.points[i].transpose();
    EXPECT_EQ(reaching.views_of(front.points[i], front.normals[i]), 0) << front.points[i].transpose();
  }
  EXPECT_DOUBLE_EQ(reaching.covered_share(front), 0.0);
}

TEST(CameraCoverageRecord, CompletionCountsATargetOnlyOnceTwoViewsHaveSeenIt) {
  // The paper's completeness counts a cell seen by two images; the planner plans for what no
  // image has seen. One view of the front face satisfies the planner, not the completion measure.
  const BoxFront scene;
  const TriangleBvh& bvh = scene.bvh;
  const CoverageTargets& front = scene.front;
  ASSERT_FALSE(front.points.empty());
  CameraCoverageRecord record;
  record.add_view(looking_along_x({-7.0, 0.0, 2.0}), front, bvh);
  for (std::size_t i = 0; i < front.points.size(); ++i) {
    EXPECT_TRUE(record.observed(front.points[i], front.normals[i]));
    EXPECT_EQ(record.views_of(front.points[i], front.normals[i]), 1);
  }
  EXPECT_DOUBLE_EQ(record.covered_share(front), 0.0) << "one view, the measure wants two";
  // A second view from a little aside: two images of the face. (Each view marked many targets
  // in each cell, and counts once for it.)
  record.add_view(looking_along_x({-6.5, 0.2, 2.1}), front, bvh);
  EXPECT_DOUBLE_EQ(record.covered_share(front), 1.0);
  for (std::size_t i = 0; i < front.points.size(); ++i) EXPECT_EQ(record.views_of(front.points[i], front.normals[i]), 2);
}

TEST(CameraCoverageRecord, WithTwoPlannerViewsThePlannerKeepsWhatOneViewSawUntilASecondSeesIt) {
  // The variant --planner-views 2: one image of the face leaves it for the planner to fly to
  // again; the second makes it observed, for the planner and the completion measure alike.
  const BoxFront scene;
  ASSERT_FALSE(scene.front.points.empty());
  CameraCoverageConfig config;
  config.planner_views = 2;
  CameraCoverageRecord record(config);
  record.add_view(looking_along_x({-7.0, 0.0, 2.0}), scene.front, scene.bvh);
  for (std::size_t i = 0; i < scene.front.points.size(); ++i) {
    EXPECT_EQ(record.views_of(scene.front.points[i], scene.front.normals[i]), 1);
    EXPECT_FALSE(record.observed(scene.front.points[i], scene.front.normals[i])) << "one view of two";
    EXPECT_TRUE(record.imaged(scene.front.points[i], scene.front.normals[i])) << "imaged counts any view";
  }
  record.add_view(looking_along_x({-6.5, 0.2, 2.1}), scene.front, scene.bvh);
  for (std::size_t i = 0; i < scene.front.points.size(); ++i)
    EXPECT_TRUE(record.observed(scene.front.points[i], scene.front.normals[i]));
  EXPECT_DOUBLE_EQ(record.covered_share(scene.front), 1.0);
}

// A record that keeps `views` views for recheck and counts a target seen by one.
CameraCoverageConfig one_view_keeping(std::size_t views) {
  CameraCoverageConfig c;
  c.view_log = views;
  c.completion_views = 1;
  return c;
}

// The 4 m box as the views saw it, and the next prediction's box with its front face (x = -2)
// moved `dx` along x: the targets of each, the moved front face's alone.
struct MovedFront {
  SurfaceMesh box = test::box_block(4, 4, 4);
  SurfaceMesh moved = box;
  TriangleBvh seen_bvh, moved_bvh;
  CoverageTargets seen, front;
  explicit MovedFront(float dx) {
    for (auto& v : moved.vertices)
      if (v.x() < 0) v.x() += dx;
    seen_bvh.build(box);
    moved_bvh.build(moved);
    seen = sample_surface(box, 0.5F);
    front = front_face_of(sample_surface(moved, 0.5F));
  }
};

TEST(CameraCoverageRecord, WithOwnCellMarksAFaceMovedIntoTheNextCellIsLeftToTheRecheck) {
  // The variant --own-cell-marks (planner_reach and completion_reach 0): the front face moved
  // 0.3 m back, from the cell at x in [-2.1, -1.75) into the next, is not credited by the old
  // face's marks, as it is with the default reach of one cell; the kept view, asked again about
  // where the face is now, credits it in its own cells.
  const MovedFront scene(0.3F);  // the front face at x = -1.7
  const TriangleBvh& seen_bvh = scene.seen_bvh;
  const TriangleBvh& moved_bvh = scene.moved_bvh;
  const CoverageTargets& seen = scene.seen;
  const CoverageTargets& front = scene.front;
  ASSERT_FALSE(front.points.empty());
  CameraCoverageConfig reach_one = one_view_keeping(8);
  CameraCoverageConfig own_cell = reach_one;
  own_cell.planner_reach = 0;
  own_cell.completion_reach = 0;
  CameraCoverageRecord wide(reach_one), own(own_cell);
  const PinholeView view = looking_along_x({-7.0, 0.0, 2.0});
  ASSERT_GT(wide.add_view(view, seen, seen_bvh), 0U);
  ASSERT_GT(own.add_view(view, seen, seen_bvh), 0U);
  for (std::size_t i = 0; i < front.points.size(); ++i) {
    EXPECT_TRUE(wide.observed(front.points[i], front.normals[i])) << front.points[i].transpose();
    EXPECT_EQ(wide.views_of(front.points[i], front.normals[i]), 1) << front.points[i].transpose();
    EXPECT_FALSE(own.observed(front.points[i], front.normals[i])) << front.points[i].transpose();
    EXPECT_EQ(own.views_of(front.points[i], front.normals[i]), 0) << front.points[i].transpose();
    // Imaged (what ImagedGuessObserved reads for guessed surface) keeps one cell's reach.
    EXPECT_TRUE(own.imaged(front.points[i], front.normals[i])) << front.points[i].transpose();
  }
  // A target whose cell another's recheck has marked already counts, so fewer gain than there are.
  EXPECT_GT(own.recheck(front, moved_bvh), front.points.size() / 2);
  for (std::size_t i = 0; i < front.points.size(); ++i) EXPECT_TRUE(own.observed(front.points[i], front.normals[i]));
  EXPECT_DOUBLE_EQ(own.covered_share(front), 1.0);
}

TEST(CameraCoverageRecord, RecheckCreditsAMovedFaceToTheViewsThatSeeItWhereItIsNow) {
  // Two views of the front face at x = -2; the next prediction has it 1 m out, at x = -3 (three
  // cells of 0.35 m): no mark reaches it. Asked again, both views see it there.
  const MovedFront scene(-1.0F);
  const TriangleBvh& bvh = scene.seen_bvh;
  const TriangleBvh& moved_bvh = scene.moved_bvh;
  const CoverageTargets& seen_targets = scene.seen;
  const CoverageTargets& front = scene.front;
  ASSERT_FALSE(front.points.empty());
  CameraCoverageConfig kept;
  kept.view_log = 8;
  CameraCoverageRecord without(CameraCoverageConfig{}), with(kept);
  for (CameraCoverageRecord* r : {&without, &with}) {
    ASSERT_GT(r->add_view(looking_along_x({-7.0, 0.0, 2.0}), seen_targets, bvh), 0U);
    ASSERT_GT(r->add_view(looking_along_x({-7.5, 0.2, 2.1}), seen_targets, bvh), 0U);
  }
  EXPECT_DOUBLE_EQ(without.covered_share(front), 0.0) << "the marks are 1 m behind the moved face";
  EXPECT_EQ(without.recheck(front, moved_bvh), 0U) << "no view kept";
  EXPECT_EQ(with.logged_views(), 2U);
  // A target credited marks its cell, which then counts for its neighbours: fewer gain than are seen.
  const std::size_t gained = with.recheck(front, moved_bvh);
  EXPECT_GT(gained, 0U);
  EXPECT_LE(gained, front.points.size());
  EXPECT_DOUBLE_EQ(with.covered_share(front), 1.0);
  for (std::size_t i = 0; i < front.points.size(); ++i) EXPECT_EQ(with.views_of(front.points[i], front.normals[i]), 2);
  EXPECT_EQ(with.recheck(front, moved_bvh), 0U) << "nothing more to gain: the views are counted once";
}

TEST(CameraCoverageRecord, RecheckDoesNotCreditWhatTheKeptViewsCouldNotSee) {
  // The moved face is checked like a new view's targets: out of range, hidden or behind the
  // camera, it gains nothing.
  const SurfaceMesh box = test::box_block(4, 4, 4);
  TriangleBvh bvh;
  bvh.build(box);
  CameraCoverageRecord record(one_view_keeping(8));
  const CoverageTargets all = sample_surface(box, 0.5F);
  record.log_view(looking_along_x({-10.5, 0.0, 2.0}));  // 8.5 m off the face: beyond max_range
  record.log_view(looking_along_x({7.0, 0.0, 2.0}));    // behind the box, looking away from it
  PinholeView bad = looking_along_x({-7.0, 0.0, 2.0});
  bad.fx = 0;
  record.log_view(bad);  // not a camera: not kept
  EXPECT_EQ(record.logged_views(), 2U);
  EXPECT_EQ(record.recheck(all, bvh), 0U);
  EXPECT_DOUBLE_EQ(record.covered_share(all), 0.0);
  // From the far side, looking back at the box: the back face, not the front one.
  record.log_view(looking_at({7.0, 0.0, 2.0}, {0.0, 0.0, 2.0}));
  EXPECT_GT(record.recheck(all, bvh), 0U);
  for (std::size_t i = 0; i < all.points.size(); ++i) {
    if (all.normals[i].x() > -0.9F) continue;
    EXPECT_EQ(record.views_of(all.points[i], all.normals[i]), 0) << all.points[i].transpose();
  }
}

TEST(CameraCoverageRecord, RecheckSkipsTheTargetsNotMarkedEligible) {
  // The front face seen by one kept view; only its upper half is eligible (the part a measured
  // point supports): only that half gains. A mask that is not one entry per target rechecks none.
  const BoxFront scene;
  const TriangleBvh& bvh = scene.bvh;
  const CoverageTargets& front = scene.front;
  ASSERT_FALSE(front.points.empty());
  CameraCoverageRecord record(one_view_keeping(8));
  record.log_view(looking_along_x({-7.0, 0.0, 2.0}));
  EXPECT_EQ(record.recheck(front, bvh, std::vector<std::uint8_t>(front.points.size() + 1, 1)), 0U);
  std::vector<std::uint8_t> upper(front.points.size(), 0);
  std::size_t eligible = 0;
  for (std::size_t i = 0; i < front.points.size(); ++i)
    if (front.points[i].z() > 3.0F) eligible += (upper[i] = 1);
  ASSERT_GT(eligible, 0U);
  ASSERT_LT(eligible, front.points.size());
  EXPECT_GT(record.recheck(front, bvh, upper), 0U);
  for (std::size_t i = 0; i < front.points.size(); ++i) {
    // A credited cell counts for its neighbours one cell (0.35 m) around: the band just below
    // the eligible part may read seen, nothing lower.
    const int views = record.views_of(front.points[i], front.normals[i]);
    if (front.points[i].z() > 3.0F) {
      EXPECT_EQ(views, 1) << front.points[i].transpose();
    } else if (front.points[i].z() < 2.5F) {
      EXPECT_EQ(views, 0) << front.points[i].transpose();
    }
  }
}

TEST(CameraCoverageRecord, AViewMarksOnlyTheEligibleTargetsAndIsKeptForTheRest) {
  // The front face in view; only its upper half eligible (mapped): only that half is marked.
  // Once the whole face is eligible, the recheck credits the lower half to the kept view.
  const BoxFront scene;
  const TriangleBvh& bvh = scene.bvh;
  const CoverageTargets& front = scene.front;
  std::vector<std::uint8_t> upper(front.points.size(), 0);
  for (std::size_t i = 0; i < front.points.size(); ++i) upper[i] = front.points[i].z() > 3.0F;
  CameraCoverageRecord record(one_view_keeping(8));
  const std::size_t seen = record.add_view(looking_along_x({-7.0, 0.0, 2.0}), front, bvh, upper);
  EXPECT_GT(seen, 0U);
  EXPECT_LT(seen, front.points.size());
  EXPECT_EQ(record.logged_views(), 1U);
  for (std::size_t i = 0; i < front.points.size(); ++i) {
    if (front.points[i].z() < 2.5F) {
      EXPECT_EQ(record.views_of(front.points[i], front.normals[i]), 0) << front.points[i].transpose();
      EXPECT_FALSE(record.observed(front.points[i], front.normals[i])) << front.points[i].transpose();
    }
    EXPECT_TRUE(record.imaged(front.points[i], front.normals[i])) << "seen, eligible or not: " << front.points[i].transpose();
  }
  EXPECT_LT(record.covered_share(front), 0.5);
  EXPECT_GT(record.recheck(front, bvh, std::vector<std::uint8_t>(front.points.size(), 1)), 0U);
  EXPECT_DOUBLE_EQ(record.covered_share(front), 1.0);
}

TEST(ImagedGuessObserved, ImagedUnmappedSurfaceReadsObservedUntilTheLidarMapsIt) {
  // The front face in view, its upper half mapped (eligible) when the view came: to the planner
  // the lower half, imaged but unmapped, reads observed; once points are mapped there it reads
  // unobserved (no counting view) until the recheck credits it. The unseen back face never reads
  // observed.
  const BoxFront scene;
  const CoverageTargets& front = scene.front;
  std::vector<Eigen::Vector3f> mapped;
  std::vector<std::uint8_t> upper(front.points.size(), 0);
  for (std::size_t i = 0; i < front.points.size(); ++i) {
    upper[i] = front.points[i].z() > 3.0F;
    if (upper[i] != 0) mapped.push_back(front.points[i]);
  }
  CameraCoverageRecord record(one_view_keeping(8));
  record.add_view(looking_along_x({-7.0, 0.0, 2.0}), front, scene.bvh, upper);
  PointKdTree tree;
  tree.build(mapped);
  const ImagedGuessObserved planner_view(&record, &tree, 0.5F);
  std::size_t lower = 0;
  for (std::size_t i = 0; i < front.points.size(); ++i) {
    // Between the halves a target may be mapped (within 0.5 m of the upper half) yet too far
    // from its marks: only the parts well apart are certain.
    const float z = front.points[i].z();
    if (z < 2.0F || z > 3.0F) {
      EXPECT_TRUE(planner_view.observed(front.points[i], front.normals[i])) << front.points[i].transpose();
    }
    if (z < 2.0F) {
      EXPECT_FALSE(record.observed(front.points[i], front.normals[i])) << front.points[i].transpose();
    }
    lower += z < 2.0F;
  }
  ASSERT_GT(lower, 0U);
  const Eigen::Vector3f back(2.0F, 0.0F, 2.0F), back_normal = Eigen::Vector3f::UnitX();
  EXPECT_FALSE(planner_view.observed(back, back_normal));

  tree.build(front.points);  // the LiDAR has mapped the whole face
  for (std::size_t i = 0; i < front.points.size(); ++i) {
    if (front.points[i].z() < 2.0F) {
      EXPECT_FALSE(planner_view.observed(front.points[i], front.normals[i])) << front.points[i].transpose();
    }
  }
  EXPECT_GT(record.recheck(front, scene.bvh, std::vector<std::uint8_t>(front.points.size(), 1)), 0U);
  for (std::size_t i = 0; i < front.points.size(); ++i)
    EXPECT_TRUE(planner_view.observed(front.points[i], front.normals[i])) << front.points[i].transpose();
}

TEST(CameraCoverageRecord, TheViewLogKeepsTheNewestWhenFull) {
  const SurfaceMesh box = test::box_block(4, 4, 4);
  TriangleBvh bvh;
  bvh.build(box);
  CameraCoverageRecord record(one_view_keeping(2));
  record.log_view(looking_along_x({-7.0, 0.0, 2.0}));  // sees the front face: made way for the next two
  record.log_view(looking_along_x({-10.5, 0.0, 2.0}));
  record.log_view(looking_along_x({-10.6, 0.0, 2.0}));
  EXPECT_EQ(record.logged_views(), 2U);
  EXPECT_EQ(record.recheck(front_face_of(sample_surface(box, 0.5F)), bvh), 0U);
}

}  // namespace
}  // namespace flyco::planning
