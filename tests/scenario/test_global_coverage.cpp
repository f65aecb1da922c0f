// SPDX-License-Identifier: Apache-2.0
// The global planner on a whole building (issue "Consistency-aware global coverage planning"):
// with the complete closed mesh of the office building and nothing observed, one cycle's route
// must give at least 98% camera coverage in the simulator's evaluator, with every viewpoint
// outside the mesh and clear of it and of a tree standing next to it (known to the planner
// through its obstacle field, and occluding the camera in the evaluator as it would in flight).
#include <gtest/gtest.h>

#include <cstdio>

#include "flyco/planning/global_planner.hpp"
#include "flyco/planning/inside_tests.hpp"
#include "planner_scene.hpp"

namespace flyco {
namespace {

const std::string kSource = FLYCO_SOURCE_DIR;

// The simulator's distance query behind the planner's obstacle interface.
class WorldObstacles final : public planning::ObstacleField {
 public:
  WorldObstacles(const hal::sim::World& world, std::uint32_t target) : world_(world), target_(target) {}
  float clearance(const Eigen::Vector3f& p) const override {
    std::uint32_t nearest = 0;
    const double d = world_.clearance({p.x(), p.y(), p.z()}, 5.0, false, &nearest);
    // The target itself is the planner's mesh, not an obstacle.
    return nearest == target_ ? 5.0F : float(d);
  }

 private:
  const hal::sim::World& world_;
  std::uint32_t target_;
};

// The committed closed surfaces stand for a perfect predictor and are what completeness is
// scored on: each must be the building's outside. A wrap that went in through a door wraps
// the rooms as well (their air then lies outside the "solid"), and every mission's
// completeness is scored against walls and ceilings no outside camera sees.
TEST(ClosedMeshes, EachBuildingsWrapIsItsOutsideNotItsRooms) {
  for (const char* name : {"fire_station", "house_1", "office_building"}) {
    planning::SurfaceMesh mesh;
    ASSERT_TRUE(test::load_surface(kSource + "/tests/data/closed/" + name + ".obj", mesh).is_ok()) << name;
    Eigen::AlignedBox3f box;
    for (const Eigen::Vector3f& v : mesh.vertices) box.extend(v);
    // Low in the middle of the footprint: a ground-floor room.
    const Eigen::Vector3f room(box.center().x(), box.center().y(), box.min().z() + 0.25F * box.sizes().z());
    EXPECT_NEAR(planning::winding_number(mesh, room), 1.0, 0.1) << name << ": a room at (" << room.transpose() << ") is not inside";
  }
}

TEST(GlobalCoverage, OfficeBuildingFromTheCompleteMeshReaches98PercentSafely) {
  planning::SurfaceMesh office;
  ASSERT_TRUE(test::load_surface(kSource + "/tests/data/closed/office_building.obj", office).is_ok());

  planning::GlobalPlannerConfig config;  // the defaults: 75 x 55 degree camera, 8 m range, R_g = 8 m
  test::CoverageScene scene;
  scene.target = scene.world.add_mesh("office", hal::sim::ObjectRole::kTarget, test::to_world_mesh(office));
  std::uint32_t tree = 0;
  hal::sim::Placement beside;
  beside.position = {13.0, 4.0, 0.0};
  ASSERT_TRUE(scene.world
                  .load_mesh(kSource + "/hal/sim/scenes/default/oak_tree.obj", "oak", hal::sim::ObjectRole::kClutter, beside, tree)
                  .is_ok());
  ASSERT_TRUE(scene.world.commit().is_ok());
  hal::sim::CoverageConfig coverage;
  coverage.grid = 0.1;
  coverage.max_range = config.camera.max_range;
  coverage.max_incidence_deg = 70.0;
  scene.evaluator = std::make_unique<hal::sim::CoverageEvaluator>(scene.world, scene.target, coverage);
  // The face it stands on is not surface to scan (no camera above ground sees it).
  scene.evaluator->restrict_to([](const hal::sim::SurfaceSample& s) { return !(s.position[2] < 0.3F && std::abs(s.normal[2]) > 0.5F); });

  WorldObstacles obstacles(scene.world, scene.target);
  planning::GlobalPlanner planner(config);
  planning::PlannerInput input;
  input.mesh = &office;
  input.obstacles = &obstacles;
  input.drone.position = {0, -20, 2};
  planning::GlobalPlan plan;
  ASSERT_TRUE(planner.plan(input, plan).is_ok());

  std::vector<planning::Viewpoint> flown;
  for (const auto& w : plan.route.path)
    if (w.viewpoint >= 0) flown.push_back(w.pose);
  ASSERT_EQ(flown.size(), plan.viewpoints.size());
  const double completeness = test::fly_viewpoints(scene, flown, config.camera);
  std::printf("office: %zu viewpoints, %zu groups, path %.1f m, flight %.1f s, coverage %.2f%% of %.0f m^2, cycle %.1f ms\n",
              plan.viewpoints.size(), plan.route.groups.size(), plan.route.length, plan.route.flight_time,
              100 * completeness, scene.evaluator->surface_area(), plan.stats.total_ms);
  EXPECT_GE(completeness, 0.98);

  planning::TriangleBvh bvh;
  bvh.build(office);
  for (const auto& vp : plan.viewpoints) {
    EXPECT_LT(planning::winding_number(office, vp.position), 0.5) << "inside the mesh: " << vp.position.transpose();
    EXPECT_GE(bvh.closest(vp.position, 50).distance, config.viewpoints.safe_distance - 1e-3F) << vp.position.transpose();
    std::uint32_t nearest = 0;
    const double to_tree = scene.world.clearance({vp.position.x(), vp.position.y(), vp.position.z()}, 50, false, &nearest);
    if (nearest == tree) {
      EXPECT_GE(to_tree, config.viewpoints.safe_distance - 1e-3) << vp.position.transpose();
    }
  }
}

}  // namespace
}  // namespace flyco
