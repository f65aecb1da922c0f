// SPDX-License-Identifier: Apache-2.0
#pragma once
// The local planner's output topic: the trajectory in use as MINCO coefficients, in a fixed-size
// message that goes through a latest-value channel to the controller, so the 50-100 Hz control
// loop samples the newest trajectory without waiting, locking or allocating. A message either
// carries a trajectory to follow from `t_start` on, or tells the controller to brake and hover
// (no feasible trajectory, or an obstacle within stopping distance).
#include <array>
#include <cstdint>

#include "flyco/planning/minco_snap.hpp"
#include "flyco/platform/clock.hpp"

namespace flyco::planning {

enum class TrajectoryMode : std::uint8_t {
  kNone,    // nothing planned yet: the controller holds the aircraft braked
  kFollow,  // follow the polynomial from t_start
  kBrake,   // stop now and hover where the aircraft stops
};

struct LocalTrajectory {
  static constexpr std::size_t kMaxPieces = 48;
  static constexpr std::size_t kPieceWords = MincoSnap::kCoefficients * MincoSnap::kDim;
  platform::Nanos t_pub{0};    // stack clock
  platform::Nanos t_start{0};  // stack clock time of the trajectory's t = 0
  std::uint64_t sequence = 0;  // 1, 2, ... per message
  TrajectoryMode mode = TrajectoryMode::kNone;
  std::uint32_t pieces = 0;
  std::array<double, kMaxPieces> durations{};  // s
  // Piece i, coefficient of t^j, channel c (x, y, z in m world ENU; gimbal pitch, heading in rad)
  // at [i * kPieceWords + j * kDim + c].
  std::array<double, kMaxPieces * kPieceWords> coefficients{};

  double total_duration() const;
};

// The reference at one instant, from the trajectory's 5 channels.
struct TrajectorySample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero(),
                  acceleration = Eigen::Vector3d::Zero(), jerk = Eigen::Vector3d::Zero();
  double pitch = 0, heading = 0;  // rad: gimbal pitch (down negative), camera heading (CCW from east)
  double pitch_rate = 0, heading_rate = 0;  // rad/s
  Eigen::Vector2d angle_acceleration = Eigen::Vector2d::Zero(), angle_jerk = Eigen::Vector2d::Zero();  // pitch, heading
  bool finished = false;  // t at or past the end: the end point, at rest
};

// Copies a generated trajectory into `out` (mode kFollow). False when it has more pieces than
// the message holds.
bool store_trajectory(const MincoSnap& trajectory, platform::Nanos t_start, LocalTrajectory& out);

// The reference `t` seconds after t_start; before 0 it is the start, past the end the end point.
TrajectorySample sample_trajectory(const LocalTrajectory& trajectory, double t);

}  // namespace flyco::planning
