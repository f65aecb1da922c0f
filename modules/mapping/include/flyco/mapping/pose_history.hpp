// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where the body was at a given time: the pose source the map and perception project with.
// Today the poses come from the flight controller's telemetry (pose_from_telemetry); a
// LiDAR-inertial odometry (the paper uses FAST-LIO2) will implement the same PoseSource.
//
// PoseHistory keeps the last poses in a fixed ring and interpolates between them (linear in
// position, spherical in attitude), extrapolating a little past the newest. A lookup older than
// the ring or further ahead than the extrapolation limit fails with a reason: a point must not
// be placed with a pose it was not measured at. Owned by one thread; no allocation after
// construction.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "flyco/hal/flight_controller.hpp"
#include "flyco/platform/clock.hpp"

namespace flyco::mapping {

struct Pose {
  platform::Nanos t{0};
  Eigen::Vector3d position = Eigen::Vector3d::Zero();                 // body origin, m, world ENU
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();       // body FLU -> world ENU
};

enum class PoseLookup : std::uint8_t { kOk, kNoData, kTooOld, kTooNew, kInGap };
const char* to_string(PoseLookup result);

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  virtual PoseLookup pose_at(platform::Nanos t, Pose& out) const = 0;
};

struct PoseHistoryConfig {
  std::size_t capacity = 512;                              // 5 s of telemetry at 100 Hz
  platform::Nanos max_extrapolation{std::chrono::milliseconds(50)};
  platform::Nanos max_gap{std::chrono::milliseconds(200)};  // longer gaps are not interpolated
};

struct PoseHistoryCounters {
  std::uint64_t accepted = 0;
  std::uint64_t rejected_non_finite = 0;   // NaN/inf position or attitude, or a zero quaternion
  std::uint64_t rejected_out_of_order = 0; // not newer than the newest
};

class PoseHistory final : public PoseSource {
 public:
  explicit PoseHistory(PoseHistoryConfig config = {});

  // False (and counted) when the pose is not finite or not newer than the newest.
  bool push(const Pose& pose);
  PoseLookup pose_at(platform::Nanos t, Pose& out) const override;

  std::size_t size() const { return size_; }
  const PoseHistoryCounters& counters() const { return counters_; }

 private:
  const Pose& at(std::size_t k) const { return ring_[(head_ + k) % ring_.size()]; }  // k = 0: oldest

  PoseHistoryConfig config_;
  std::vector<Pose> ring_;
  std::size_t head_ = 0, size_ = 0;
  PoseHistoryCounters counters_;
};

// The flight controller's telemetry as a pose; false when the telemetry is not valid.
bool pose_from_telemetry(const hal::FcTelemetry& telemetry, Pose& out);

}  // namespace flyco::mapping
