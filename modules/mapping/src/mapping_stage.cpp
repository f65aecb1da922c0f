// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/mapping_stage.hpp"

namespace flyco::mapping {

MappingStage::MappingStage(MappingStageConfig config)
    : config_(config),
      poses_(config.poses),
      assembler_(config.scans),
      map_(config.map),
      field_(map_, config.field),
      targets_(config.targets) {}

void MappingStage::report_rejections(platform::Nanos now) {
  const ScanAssemblerCounters& c = assembler_.counters();
  const std::uint64_t packets =
      c.packets_no_pose + c.packets_pose_too_old + c.packets_pose_too_new + c.packets_pose_gap + c.packets_out_of_order;
  const std::uint64_t total = packets + c.rejected_non_finite + poses_.counters().rejected_non_finite +
                              poses_.counters().rejected_out_of_order;
  if (total == rejections_logged_) return;
  std::uint64_t suppressed = 0;
  if (!rejection_log_.allow(now, suppressed)) return;
  rejections_logged_ = total;
  FLYCO_LOG_WARN("mapping",
                 "LiDAR packets dropped so far: %llu (no pose %llu, pose too old %llu, too new %llu, in a telemetry gap "
                 "%llu, out of order %llu); non-finite points %llu; telemetry poses refused %llu",
                 static_cast<unsigned long long>(packets), static_cast<unsigned long long>(c.packets_no_pose),
                 static_cast<unsigned long long>(c.packets_pose_too_old), static_cast<unsigned long long>(c.packets_pose_too_new),
                 static_cast<unsigned long long>(c.packets_pose_gap), static_cast<unsigned long long>(c.packets_out_of_order),
                 static_cast<unsigned long long>(c.rejected_non_finite),
                 static_cast<unsigned long long>(poses_.counters().rejected_non_finite + poses_.counters().rejected_out_of_order));
}

bool MappingStage::add_packet(const hal::LidarPacket& packet) {
  const bool completed = assembler_.add(packet, poses_);
  report_rejections(packet.t_sample);
  if (!completed) return false;
  DeskewedScan& scan = assembler_.completed();
  if (label_scan) label_scan(scan);  // labels set in place
  const Eigen::Vector3f centre =
      (map_.window_origin() + map_.config().size_voxels / 2).cast<float>() * float(map_.resolution());
  if ((scan.origin - centre).norm() > config_.recenter_distance) {
    if (before_recenter) before_recenter(map_);
    if (map_.recenter(scan.origin)) ++counters_.recenters;
  }
  counters_.last = map_.integrate(scan.points, scan.origin);
  if (field_.update().queue_overflow) ++counters_.distance_overflows;
  targets_.add(scan.points);
  ++counters_.scans;
  counters_.points += scan.points.size();
  return true;
}

}  // namespace flyco::mapping
