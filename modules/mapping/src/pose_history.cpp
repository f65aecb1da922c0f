// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/pose_history.hpp"

#include <algorithm>

namespace flyco::mapping {

const char* to_string(PoseLookup result) {
  switch (result) {
    case PoseLookup::kOk:
      return "ok";
    case PoseLookup::kNoData:
      return "no pose yet";
    case PoseLookup::kTooOld:
      return "older than the pose history";
    case PoseLookup::kTooNew:
      return "newer than the latest pose allows";
    case PoseLookup::kInGap:
      return "in a gap of the pose history";
  }
  return "?";
}

PoseHistory::PoseHistory(PoseHistoryConfig config) : config_(config) {
  ring_.resize(std::max<std::size_t>(config_.capacity, 2));
}

bool PoseHistory::push(const Pose& pose) {
  if (!pose.position.allFinite() || !pose.attitude.coeffs().allFinite() || pose.attitude.norm() < 1e-6) {
    ++counters_.rejected_non_finite;
    return false;
  }
  if (size_ > 0 && pose.t <= at(size_ - 1).t) {
    ++counters_.rejected_out_of_order;
    return false;
  }
  Pose normalised = pose;
  normalised.attitude.normalize();
  if (size_ < ring_.size()) {
    ring_[(head_ + size_) % ring_.size()] = normalised;
    ++size_;
  } else {
    ring_[head_] = normalised;
    head_ = (head_ + 1) % ring_.size();
  }
  ++counters_.accepted;
  return true;
}

PoseLookup PoseHistory::pose_at(platform::Nanos t, Pose& out) const {
  if (size_ == 0) return PoseLookup::kNoData;
  const Pose& oldest = at(0);
  const Pose& newest = at(size_ - 1);
  if (t < oldest.t) return PoseLookup::kTooOld;
  if (t >= newest.t) {
    if (t - newest.t > config_.max_extrapolation) return PoseLookup::kTooNew;
    // Hold the attitude, carry the position on with the last velocity when there is one.
    out = newest;
    out.t = t;
    if (size_ >= 2) {
      const Pose& before = at(size_ - 2);
      const double dt = std::chrono::duration<double>(newest.t - before.t).count();
      if (dt > 0 && newest.t - before.t <= config_.max_gap)
        out.position += (newest.position - before.position) * (std::chrono::duration<double>(t - newest.t).count() / dt);
    }
    return PoseLookup::kOk;
  }
  // Binary search for the pair around t (ring order is time order).
  std::size_t lo = 0, hi = size_ - 1;  // at(lo).t <= t < at(hi).t
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (at(mid).t <= t) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const Pose& a = at(lo);
  const Pose& b = at(hi);
  if (b.t - a.t > config_.max_gap) {
    // A hole in the telemetry: only a pose close to one end is trusted.
    const Pose& near = (t - a.t) <= (b.t - t) ? a : b;
    if (std::chrono::abs(t - near.t) > config_.max_extrapolation) return PoseLookup::kInGap;
    out = near;
    out.t = t;
    return PoseLookup::kOk;
  }
  const double s = std::chrono::duration<double>(t - a.t).count() / std::chrono::duration<double>(b.t - a.t).count();
  out.t = t;
  out.position = a.position + (b.position - a.position) * s;
  out.attitude = a.attitude.slerp(s, b.attitude);
  return PoseLookup::kOk;
}

bool pose_from_telemetry(const hal::FcTelemetry& telemetry, Pose& out) {
  if (!telemetry.valid) return false;
  out.t = telemetry.t_sample;
  out.position = {telemetry.position.x, telemetry.position.y, telemetry.position.z};
  out.attitude = Eigen::Quaterniond(telemetry.attitude.w, telemetry.attitude.x, telemetry.attitude.y, telemetry.attitude.z);
  return true;
}

}  // namespace flyco::mapping
