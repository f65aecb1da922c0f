// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/mapping_stage.hpp"

namespace flyco::mapping {

MappingStage::MappingStage(MappingStageConfig config)
    : config_(config),
      poses_(config.poses),
      assembler_(config.scans),
      map_(config.map),
      field_(map_, config.field),
      targets_(config.targets) {
  labeled_.points.reserve(config.scans.max_points);
  labeled_.times.reserve(config.scans.max_points);
}

bool MappingStage::add_packet(const hal::LidarPacket& packet) {
  if (!assembler_.add(packet, poses_)) return false;
  const DeskewedScan& scan = assembler_.completed();
  // Copy into storage reserved for max_points: assign() into it does not allocate.
  labeled_.t_begin = scan.t_begin;
  labeled_.t_end = scan.t_end;
  labeled_.origin = scan.origin;
  labeled_.points.assign(scan.points.begin(), scan.points.end());
  labeled_.times.assign(scan.times.begin(), scan.times.end());
  if (label_scan) label_scan(labeled_);
  const Eigen::Vector3f centre =
      (map_.window_origin() + map_.config().size_voxels / 2).cast<float>() * float(map_.resolution());
  if ((labeled_.origin - centre).norm() > config_.recenter_distance) {
    if (before_recenter) before_recenter(map_);
    if (map_.recenter(labeled_.origin)) ++counters_.recenters;
  }
  counters_.last = map_.integrate(labeled_.points, labeled_.origin);
  if (field_.update().queue_overflow) ++counters_.distance_overflows;
  targets_.add(labeled_.points);
  ++counters_.scans;
  counters_.points += labeled_.points.size();
  return true;
}

}  // namespace flyco::mapping
