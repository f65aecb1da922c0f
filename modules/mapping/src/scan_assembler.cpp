// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/scan_assembler.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::mapping {

ScanAssembler::ScanAssembler(ScanAssemblerConfig config) : config_(config) {
  for (DeskewedScan& s : scans_) {
    s.points.reserve(config_.max_points);
    s.times.reserve(config_.max_points);
  }
}

void ScanAssembler::start_scan(platform::Nanos t) {
  DeskewedScan& s = scans_[current_];
  s.points.clear();
  s.times.clear();
  // Periods are aligned to multiples of the period on the stack clock, so scans from two runs
  // of the same data fall on the same boundaries.
  s.t_begin = platform::Nanos(t.count() - t.count() % config_.period.count());
  s.t_end = s.t_begin + config_.period;
  started_ = true;
}

// Closes the scan being assembled: its ray origin is the sensor's position at mid-scan.
bool ScanAssembler::finish_scan(const PoseSource& poses) {
  DeskewedScan& s = scans_[current_];
  Pose mid;
  if (s.points.empty()) {
    // Nothing in range (above the Mid-360's -7 degree edge, open sky): still a scan, so that
    // what runs per scan (perception's camera frame) goes on; it carves nothing.
    if (poses.pose_at(s.t_begin + config_.period / 2, mid) != PoseLookup::kOk) return false;
  } else if (const platform::Nanos t_mid = s.times[s.times.size() / 2]; poses.pose_at(t_mid, mid) != PoseLookup::kOk) {
    // The points were placed with poses from the same history, so this cannot fail in
    // practice; if it does, the first point's time is as good an origin time.
    if (poses.pose_at(s.times.front(), mid) != PoseLookup::kOk) return false;
  }
  s.origin = (mid.position + mid.attitude * config_.lidar_in_body.translation()).cast<float>();
  current_ = 1 - current_;
  ++counters_.scans;
  return true;
}

bool ScanAssembler::add(const hal::LidarPacket& packet, const PoseSource& poses) {
  ++counters_.packets;
  bool completed = false;
  if (!started_) {
    start_scan(packet.t_sample);
  } else if (packet.t_sample < scans_[current_].t_begin) {
    ++counters_.packets_out_of_order;
    return false;
  } else if (packet.t_sample >= scans_[current_].t_end) {
    completed = finish_scan(poses);
    start_scan(packet.t_sample);
  }
  if (packet.count == 0) return completed;
  const std::size_t count = std::min<std::size_t>(packet.count, packet.points.size());
  const platform::Nanos t_first = packet.t_sample + platform::Nanos(packet.points[0].t_offset_ns);
  const platform::Nanos t_last = packet.t_sample + platform::Nanos(packet.points[count - 1].t_offset_ns);
  Pose first, last;
  PoseLookup r = poses.pose_at(t_first, first);
  if (r == PoseLookup::kOk) r = poses.pose_at(t_last, last);
  switch (r) {
    case PoseLookup::kOk:
      break;
    case PoseLookup::kNoData:
      ++counters_.packets_no_pose;
      return completed;
    case PoseLookup::kTooOld:
      ++counters_.packets_pose_too_old;
      return completed;
    case PoseLookup::kTooNew:
      ++counters_.packets_pose_too_new;
      return completed;
    case PoseLookup::kInGap:
      ++counters_.packets_pose_gap;
      return completed;
  }
  // q and -q are the same attitude; interpolate between the nearer pair.
  if (first.attitude.dot(last.attitude) < 0) last.attitude.coeffs() = -last.attitude.coeffs();
  const Eigen::Matrix3d r_bl = config_.lidar_in_body.rotation();
  const Eigen::Vector3d t_bl = config_.lidar_in_body.translation();
  const double span = double((t_last - t_first).count());
  DeskewedScan& s = scans_[current_];
  const float min_range2 = config_.min_range * config_.min_range;
  for (std::size_t i = 0; i < count; ++i) {
    const hal::LidarPoint& p = packet.points[i];
    if (p.x == 0.0F && p.y == 0.0F && p.z == 0.0F) {
      ++counters_.no_return;
      continue;
    }
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++counters_.rejected_non_finite;
      continue;
    }
    if (p.x * p.x + p.y * p.y + p.z * p.z < min_range2) {
      ++counters_.rejected_blind_zone;
      continue;
    }
    if (s.points.size() == config_.max_points) {
      ++counters_.points_overflow;
      continue;
    }
    const platform::Nanos t = packet.t_sample + platform::Nanos(p.t_offset_ns);
    // Within a packet the motion is tiny: linear position, normalised linear attitude.
    const double u = span > 0 ? double((t - t_first).count()) / span : 0.0;
    const Eigen::Vector3d position = first.position + (last.position - first.position) * u;
    Eigen::Quaterniond q(first.attitude.coeffs() * (1.0 - u) + last.attitude.coeffs() * u);
    q.normalize();
    const Eigen::Vector3d body = r_bl * Eigen::Vector3d(p.x, p.y, p.z) + t_bl;
    s.points.push_back({(q * body + position).cast<float>(), PointLabel::kUnlabeled});
    s.times.push_back(t);
    ++counters_.points;
  }
  return completed;
}

}  // namespace flyco::mapping
