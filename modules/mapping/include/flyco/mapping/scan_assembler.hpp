// SPDX-License-Identifier: Apache-2.0
#pragma once
// Turns the LiDAR driver's packets into 10 Hz scans in the world frame, each point placed with
// the pose at its own measurement time (deskewing: at 1 m/s and 100 ms per scan the body moves
// a voxel during one scan, and a yaw rate smears far points by much more).
//
// Per packet the pose is looked up at its first and its last point and interpolated between
// them (a packet spans ~0.5 ms); a packet whose poses cannot be had (too old, too new, a gap in
// the history) is dropped whole and counted under its reason. Points with no return (all zero),
// non-finite coordinates or inside the blind zone are counted and dropped. A scan is complete
// when a packet starts a new period; its ray origin is the sensor's position at the middle of
// the scan. Two scan buffers are allocated at construction; add() does not allocate.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "flyco/hal/lidar.hpp"
#include "flyco/mapping/occupancy_map.hpp"
#include "flyco/mapping/pose_history.hpp"

namespace flyco::mapping {

struct ScanAssemblerConfig {
  platform::Nanos period{std::chrono::milliseconds(100)};  // 10 Hz (paper: Implementation Details)
  std::size_t max_points = 40'000;                          // per scan; the Mid-360 gives ~20,000
  Eigen::Isometry3d lidar_in_body = Eigen::Isometry3d::Identity();
  float min_range = 0.1F;  // m, the Mid-360's blind zone
};

struct DeskewedScan {
  platform::Nanos t_begin{0}, t_end{0};
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();  // sensor position at mid-scan, m, world
  std::vector<LabeledPoint> points;                   // world, unlabeled until perception runs
  std::vector<platform::Nanos> times;                 // per point
};

struct ScanAssemblerCounters {
  std::uint64_t packets = 0;
  std::uint64_t points = 0;             // kept
  std::uint64_t no_return = 0;
  std::uint64_t rejected_non_finite = 0;
  std::uint64_t rejected_blind_zone = 0;
  std::uint64_t packets_no_pose = 0;    // by reason below
  std::uint64_t packets_pose_too_old = 0;
  std::uint64_t packets_pose_too_new = 0;
  std::uint64_t packets_pose_gap = 0;
  std::uint64_t packets_out_of_order = 0;  // started before the scan being assembled
  std::uint64_t points_overflow = 0;       // scan already held max_points
  std::uint64_t scans = 0;
};

class ScanAssembler {
 public:
  explicit ScanAssembler(ScanAssemblerConfig config = {});

  // Adds one packet. Returns true when this packet completed the previous scan, which is then
  // available from completed() until the next call that returns true; the caller may edit it
  // in between (perception sets the points' labels in place).
  bool add(const hal::LidarPacket& packet, const PoseSource& poses);
  const DeskewedScan& completed() const { return scans_[1 - current_]; }
  DeskewedScan& completed() { return scans_[1 - current_]; }
  const ScanAssemblerCounters& counters() const { return counters_; }

 private:
  void start_scan(platform::Nanos t);
  bool finish_scan(const PoseSource& poses);

  ScanAssemblerConfig config_;
  DeskewedScan scans_[2];
  int current_ = 0;
  bool started_ = false;
  ScanAssemblerCounters counters_;
};

}  // namespace flyco::mapping
