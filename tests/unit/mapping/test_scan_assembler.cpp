// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flyco/mapping/scan_assembler.hpp"

namespace flyco::mapping {
namespace {

using namespace std::chrono_literals;

// The body flies along x at 1 m/s while yawing at 1 rad/s; the LiDAR sits 10 cm above it.
Pose body_at(platform::Nanos t) {
  const double s = std::chrono::duration<double>(t).count();
  Pose p;
  p.t = t;
  p.position = {s, 0, 2};
  p.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(s, Eigen::Vector3d::UnitZ()));
  return p;
}

ScanAssemblerConfig config() {
  ScanAssemblerConfig c;
  c.lidar_in_body.translation() = Eigen::Vector3d(0, 0, 0.1);
  return c;
}

// A packet of points that all measure the world point `w`, one every 5 us from t.
hal::LidarPacket packet_seeing(const Eigen::Vector3d& w, platform::Nanos t, int count = 96) {
  hal::LidarPacket pk;
  pk.t_sample = t;
  pk.count = std::uint16_t(count);
  for (int i = 0; i < count; ++i) {
    const std::uint32_t offset = std::uint32_t(i) * 5000U;
    const Pose b = body_at(t + platform::Nanos(offset));
    const Eigen::Vector3d in_lidar = b.attitude.conjugate() * (w - b.position) - Eigen::Vector3d(0, 0, 0.1);
    pk.points[std::size_t(i)] = {float(in_lidar.x()), float(in_lidar.y()), float(in_lidar.z()), offset, 100, 0};
  }
  return pk;
}

PoseHistory telemetry_until(platform::Nanos end) {
  PoseHistory h;
  for (platform::Nanos t = 0ms; t <= end; t += 10ms) h.push(body_at(t));  // 100 Hz telemetry
  return h;
}

TEST(ScanAssembler, PlacesEachPointWithThePoseAtItsOwnTime) {
  const PoseHistory poses = telemetry_until(400ms);
  ScanAssembler scans(config());
  const Eigen::Vector3d wall(10, 0, 2);
  int completed = 0;
  for (platform::Nanos t = 100ms; t < 300ms; t += 1ms) completed += scans.add(packet_seeing(wall, t), poses);
  ASSERT_EQ(completed, 1) << "the scan of [100, 200) ms completed when the first packet of the next arrived";
  const DeskewedScan& s = scans.completed();
  EXPECT_EQ(s.t_begin, platform::Nanos(100ms));
  EXPECT_EQ(s.points.size(), 100U * 96U);
  float worst = 0;
  for (const LabeledPoint& p : s.points) worst = std::max(worst, (p.position - wall.cast<float>()).norm());
  EXPECT_LT(worst, 0.005F) << "every point lands on the world point it measured";
  // Without deskewing (one pose for the scan) the same points spread over half a metre.
  const Pose mid = body_at(150ms);
  const hal::LidarPacket first = packet_seeing(wall, 100ms);
  const Eigen::Vector3d p0(first.points[0].x, first.points[0].y, first.points[0].z + 0.1);
  EXPECT_GT((mid.attitude * p0 + mid.position - wall).norm(), 0.4);
  // The ray origin is the sensor at mid-scan.
  EXPECT_NEAR(s.origin.x(), 0.15F, 0.002F);
  EXPECT_NEAR(s.origin.z(), 2.1F, 1e-4F);
}

TEST(ScanAssembler, DropsBadPointsAndPacketsWithoutPoses) {
  const PoseHistory poses = telemetry_until(400ms);
  ScanAssembler scans(config());
  hal::LidarPacket pk = packet_seeing({10, 0, 2}, 150ms);
  pk.points[0] = {};  // no return
  pk.points[1].x = std::numeric_limits<float>::quiet_NaN();
  pk.points[2] = {0.01F, 0.0F, 0.0F, pk.points[2].t_offset_ns, 0, 0};  // blind zone
  scans.add(pk, poses);
  EXPECT_EQ(scans.counters().no_return, 1U);
  EXPECT_EQ(scans.counters().rejected_non_finite, 1U);
  EXPECT_EQ(scans.counters().rejected_blind_zone, 1U);
  EXPECT_EQ(scans.counters().points, 93U);
  // Telemetry stops at 400 ms: a packet at 600 ms has no pose and is dropped whole.
  scans.add(packet_seeing({10, 0, 2}, 160ms), poses);
  scans.add(packet_seeing({10, 0, 2}, 155ms), poses);  // fine: same scan, a bit earlier
  scans.add(packet_seeing({10, 0, 2}, 50ms), poses);   // before the scan being assembled
  EXPECT_EQ(scans.counters().packets_out_of_order, 1U);
  EXPECT_TRUE(scans.add(packet_seeing({10, 0, 2}, 600ms), poses)) << "closes [100, 200)";
  EXPECT_EQ(scans.counters().packets_pose_too_new, 1U);
  EXPECT_EQ(scans.completed().points.size(), 93U + 2U * 96U);
}

TEST(ScanAssembler, AScanWithNoReturnIsStillAScan) {
  // Open sky or above the Mid-360's lower edge: packets arrive with no return in them. The
  // scan completes empty, its origin the sensor at mid-period, so what runs per scan goes on.
  const PoseHistory poses = telemetry_until(400ms);
  ScanAssembler scans(config());
  int completed = 0;
  for (platform::Nanos t = 100ms; t < 300ms; t += 1ms) {
    hal::LidarPacket pk = packet_seeing({10, 0, 2}, t);
    for (auto& p : pk.points) p = {0.0F, 0.0F, 0.0F, p.t_offset_ns, 0, 0};
    completed += scans.add(pk, poses);
  }
  ASSERT_EQ(completed, 1);
  EXPECT_TRUE(scans.completed().points.empty());
  EXPECT_NEAR(scans.completed().origin.x(), 0.15F, 0.002F);
  // Without a pose for the period it does not complete.
  ScanAssembler late(config());
  for (platform::Nanos t = 500ms; t < 700ms; t += 1ms) {
    hal::LidarPacket pk;
    pk.t_sample = t;
    EXPECT_FALSE(late.add(pk, poses));
  }
}

}  // namespace
}  // namespace flyco::mapping
