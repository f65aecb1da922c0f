// SPDX-License-Identifier: Apache-2.0
// HIL: the mapping stage on its 10 Hz thread, fed by the real Mid-360 driver's packets and the
// flight controller's telemetry, while the drivers fly the square mission in lockstep. The map
// must match the simulated world: occupied voxels on real surfaces, free space where the drone
// flew, distances consistent with the world's own.
#include <gtest/gtest.h>

#include "hil_scene.hpp"
#include "lockstep_stack.hpp"
#include "square_mission.hpp"

namespace flyco::test {
namespace {

using namespace std::chrono_literals;

// Upright on top, or inverted under the body: the stack must deskew with the mount the
// simulator uses (a wrong rotation mirrors every point).
class SimMapping : public ::testing::TestWithParam<hal::LidarMount> {};

TEST_P(SimMapping, TheMapOfTheSquareFlightMatchesTheWorld) {
  hal::sim::World world;
  ASSERT_TRUE(sim_app::build_test_world(world, kSceneDir));
  hal::sim::SimulatorConfig config;
  config.lidar_mount = GetParam();
  if (GetParam() == hal::LidarMount::kInverted) config.lidar_offset = hal::sim::kUnderBodyLidarOffset;
  sim_app::LockstepStack rig(world, config);
  rig.enable_mapping({});
  SquareMission mission;
  std::vector<hal::Vec3> path;
  const std::optional<platform::Nanos> flown = fly_square(rig, mission, [&](platform::Nanos) {
    const hal::FcTelemetry t = rig.fc().telemetry();
    if (t.valid && t.position.z > 2.0) path.push_back(t.position);
  });
  ASSERT_TRUE(flown.has_value());
  const platform::Nanos end = *flown;
  ASSERT_EQ(mission.phase, SquareMission::Phase::kDone) << mission.failure;
  const mapping::MappingStage& m = *rig.mapping();
  const double seconds = std::chrono::duration<double>(end).count();

  // 10 Hz scans, nothing dropped between the threads. Of the Mid-360's 20,000 rays per scan
  // only a few thousand return here upright (from 3 m up most go to the sky); inverted, most
  // reach the ground.
  EXPECT_NEAR(double(m.counters().scans), 10.0 * seconds, 3.0);
  EXPECT_GT(double(m.counters().points) / double(m.counters().scans), 1'500.0);
  EXPECT_EQ(rig.mapping_drops(), 0U);
  // Only the packets of the first LiDAR cycle, older than the first telemetry sample, lack a pose.
  EXPECT_LE(m.assembler().counters().packets_pose_too_old + m.assembler().counters().packets_no_pose, 25U);
  EXPECT_EQ(m.assembler().counters().packets_pose_gap, 0U);
  EXPECT_EQ(m.counters().distance_overflows, 0U);
  const platform::LoopStats loop = rig.mapping_loop_stats();
  EXPECT_EQ(loop.overruns, 0U);

  // Every occupied voxel lies on a real surface (deskewed with the right poses): within a voxel
  // diagonal plus the LiDAR's range noise of the world's meshes, ground included.
  const mapping::OccupancyMap& map = m.map();
  const Eigen::Vector3i o = map.window_origin(), s = map.config().size_voxels;
  std::size_t occupied = 0, on_surface = 0;
  for (int z = 0; z < s.z(); ++z)
    for (int y = 0; y < s.y(); ++y)
      for (int x = 0; x < s.x(); ++x) {
        const Eigen::Vector3i v = o + Eigen::Vector3i(x, y, z);
        if (!map.occupied(v)) continue;
        ++occupied;
        const Eigen::Vector3f c = map.centre_of(v);
        on_surface += world.clearance({c.x(), c.y(), c.z()}, 1.0, /*include_ground=*/true) <= 0.15;
      }
  ASSERT_GT(occupied, 5'000U);
  EXPECT_GT(double(on_surface) / double(occupied), 0.97) << on_surface << " of " << occupied;

  // Where the drone flew is free, and the distance field agrees with the world's clearance.
  std::size_t free = 0, checked = 0;
  for (std::size_t i = 0; i < path.size(); i += 25) {
    const Eigen::Vector3f p(float(path[i].x), float(path[i].y), float(path[i].z + config.lidar_offset.z));  // the sensor
    ++checked;
    free += map.state(p) == mapping::VoxelState::kFree;
    const double truth = world.clearance(path[i], 1.5, true);
    EXPECT_NEAR(m.field().distance(p), std::min(truth, double(m.field().max_distance())), 0.25) << "at path sample " << i;
  }
  EXPECT_GT(double(free) / double(checked), 0.9);
  std::printf("mapping (%s): %llu scans in %.1f s, %.0f points per scan, %zu occupied voxels (%.1f%% on a surface); "
              "CPU per 10 Hz cycle: mean %.2f ms, max %.2f ms (this build)\n",
              GetParam() == hal::LidarMount::kInverted ? "inverted" : "upright", static_cast<unsigned long long>(m.counters().scans), seconds,
              double(m.counters().points) / double(m.counters().scans), occupied, 100.0 * double(on_surface) / double(occupied),
              double(rig.mapping_cpu_sum_ns()) / double(loop.cycles) / 1e6, double(rig.mapping_cpu_max_ns()) / 1e6);
}

INSTANTIATE_TEST_SUITE_P(Mounts, SimMapping, ::testing::Values(hal::LidarMount::kUpright, hal::LidarMount::kInverted),
                         [](const ::testing::TestParamInfo<hal::LidarMount>& mount_info) {
                           return mount_info.param == hal::LidarMount::kInverted ? std::string("Inverted") : std::string("Upright");
                         });

}  // namespace
}  // namespace flyco::test
