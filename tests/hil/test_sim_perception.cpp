// SPDX-License-Identifier: Apache-2.0
// HIL: perception in the loop. The square mission flies with the mapping stage on its 10 Hz
// thread and every scan labeled by cross-modal refinement on a camera frame the simulator
// renders at that moment; the camera's pose comes from the telemetry and the gimbal driver's
// feedback. The target map must hold the fire station and little else.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "hil_scene.hpp"
#include "lockstep_stack.hpp"
#include "square_mission.hpp"

namespace flyco::test {
namespace {

using namespace std::chrono_literals;

TEST(SimPerception, LabeledScansBuildTheTargetMap) {
  hal::sim::World world;
  ASSERT_TRUE(sim_app::build_test_world(world, kSceneDir));
  std::uint32_t station = 0, ground = 0;
  for (const auto& o : world.objects()) {
    if (o.role == hal::sim::ObjectRole::kTarget) station = o.id;
    if (o.role == hal::sim::ObjectRole::kGround) ground = o.id;
  }
  ASSERT_NE(station, 0U);
  hal::sim::SimulatorConfig config;
  config.camera.width = 320;  // a quarter of the pixels: the test needs the loop, not the detail
  config.camera.height = 180;
  sim_app::LockstepStack rig(world, config);
  // The user's box on the first frame: around the station's pixels, as a person would draw it.
  hal::sim::RenderedImage first;
  rig.sim().render({.colour = false, .object_ids = true, .depth = false}, first);
  const cv::Mat_<std::uint16_t> ids(first.intrinsics.height, first.intrinsics.width, first.object_id.data());
  cv::Mat1b station_pixels;
  cv::compare(ids, cv::Scalar(station), station_pixels, cv::CMP_EQ);
  cv::Rect box = cv::boundingRect(station_pixels);
  ASSERT_GT(box.area(), 100) << "the station is in the first frame";
  box -= cv::Point(box.width / 10, box.height / 10);
  box += cv::Size(box.width / 5, box.height / 5);

  rig.enable_mapping({});
  perception::SimSegmenterConfig model;
  model.ignore_ids = {0, std::uint16_t(ground)};
  rig.enable_perception(model, {}, {"scan the red-brick building", {cv::Rect2f(box)}, {}});
  SquareMission mission;
  ASSERT_TRUE(fly_square(rig, mission, [](platform::Nanos) {}).has_value());
  ASSERT_EQ(mission.phase, SquareMission::Phase::kDone) << mission.failure;
  sim_app::SimPerception& p = *rig.perception();
  ASSERT_TRUE(p.refiner().started()) << p.counters().start_failures << " failed starts, " << p.counters().no_view
                                     << " frames without a camera pose (" << mapping::to_string(p.last_no_view()) << ")";
  EXPECT_EQ(p.counters().refused, 0U);
  EXPECT_LE(p.counters().no_view, 2U) << "only before the first gimbal feedback";

  // The target map: voxels on the station (within 0.2 m of its mesh) and few elsewhere.
  std::vector<mapping::TargetVoxel> voxels;
  rig.mapping()->targets().export_voxels(voxels);
  ASSERT_GT(voxels.size(), 300U);
  std::size_t on_station = 0;
  for (const auto& v : voxels) {
    std::uint32_t nearest = 0;
    const double d = world.clearance({v.centre.x(), v.centre.y(), v.centre.z()}, 1.0, true, &nearest);
    on_station += d <= 0.2 && nearest == station;
  }
  const double precision = double(on_station) / double(voxels.size());
  EXPECT_GT(precision, 0.95);
  // Segmented frames reached the buffer the prediction stage reads.
  std::vector<perception::SegmentedFrame> frames;
  p.frames().snapshot(frames);
  EXPECT_EQ(frames.size(), perception::SegmentedFrameBuffer::kSlots);
  std::printf("perception in the loop: %llu frames, %llu re-initialisations, %zu target voxels, %.1f%% on the station\n",
              static_cast<unsigned long long>(p.counters().frames),
              static_cast<unsigned long long>(p.refiner().counters().reinitialisations), voxels.size(), 100 * precision);
}

}  // namespace
}  // namespace flyco::test
