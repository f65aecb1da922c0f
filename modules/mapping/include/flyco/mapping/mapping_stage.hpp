// SPDX-License-Identifier: Apache-2.0
#pragma once
// The mapping stage as the mapping thread runs it: poses from the flight controller's telemetry
// and the LiDAR driver's packets in, deskewed 10 Hz scans out into the local map, its distance
// field and the target map; the window follows the drone. Optional hooks: label a scan before
// it is integrated (perception), and see the map before its window moves (the mission octree
// drains it then). Everything is allocated at construction; the per-packet and per-scan paths
// do not allocate. Rejected input (points without a pose, non-finite points, packets out of
// order) is counted by the assembler and reported in the log at most once a second.
#include <functional>

#include "flyco/mapping/distance_field.hpp"
#include "flyco/mapping/occupancy_map.hpp"
#include "flyco/mapping/pose_history.hpp"
#include "flyco/mapping/scan_assembler.hpp"
#include "flyco/mapping/target_map.hpp"
#include "flyco/platform/log.hpp"

namespace flyco::mapping {

struct MappingStageConfig {
  OccupancyMapConfig map;
  DistanceFieldConfig field;
  TargetMapConfig targets;
  ScanAssemblerConfig scans;
  PoseHistoryConfig poses;
  float recenter_distance = 2.0F;  // m the sensor may drift from the window's centre before it moves
};

struct MappingStageCounters {
  std::uint64_t scans = 0;
  std::uint64_t points = 0;
  std::uint64_t recenters = 0;
  std::uint64_t distance_overflows = 0;  // distance-field updates cut short
  IntegrationStats last;                 // the last scan's
};

class MappingStage {
 public:
  explicit MappingStage(MappingStageConfig config);

  bool add_pose(const Pose& pose) { return poses_.push(pose); }
  // One LiDAR packet; when it completes a scan, that scan is labeled (hook), integrated and the
  // distance field updated. Returns whether a scan was integrated.
  bool add_packet(const hal::LidarPacket& packet);

  // Called with each completed scan's points before integration, to set their labels.
  std::function<void(DeskewedScan&)> label_scan;
  // Called before the window moves, with the map as it still is.
  std::function<void(OccupancyMap&)> before_recenter;

  const OccupancyMap& map() const { return map_; }
  OccupancyMap& mutable_map() { return map_; }  // when the stage is not running (export at the end)
  const DistanceField& field() const { return field_; }
  const TargetMap& targets() const { return targets_; }
  const PoseHistory& poses() const { return poses_; }
  const ScanAssembler& assembler() const { return assembler_; }
  const MappingStageCounters& counters() const { return counters_; }

 private:
  MappingStageConfig config_;
  PoseHistory poses_;
  ScanAssembler assembler_;
  OccupancyMap map_;
  DistanceField field_;
  TargetMap targets_;
  void report_rejections(platform::Nanos now);

  MappingStageCounters counters_;
  platform::LogThrottle rejection_log_{std::chrono::seconds(1)};
  std::uint64_t rejections_logged_ = 0;
};

}  // namespace flyco::mapping
