// SPDX-License-Identifier: Apache-2.0
#pragma once
// The controller's runtime wrapper, run by the 50-100 Hz control thread: samples the newest
// local trajectory, tracks it (TrajectoryTracker) and sends velocity + yaw-rate commands to the
// FlightController and angles to the Gimbal. The last line of defence before the HAL:
//   - watchdog: when the local planner's messages stop (its thread died or stalled) or the
//     telemetry goes stale or invalid, the aircraft is braked;
//   - a planner brake, or no trajectory yet, brakes as well;
//   - a command with any non-finite value is never sent: it is counted and the aircraft brakes.
// The mission decides when the stage flies (set_active); inactive, it sends nothing, so take-off
// and landing belong to the mission alone. step() does not allocate, lock or block.
#include <atomic>
#include <cstdint>

#include "flyco/control/trajectory_tracker.hpp"
#include "flyco/hal/flight_controller.hpp"
#include "flyco/hal/gimbal.hpp"
#include "flyco/planning/local_trajectory.hpp"
#include "flyco/platform/latest_value.hpp"

namespace flyco::control {

struct ControlStageConfig {
  TrackerConfig tracker;
  platform::Nanos trajectory_timeout = std::chrono::milliseconds(500);  // 10 missed 20 Hz cycles
  platform::Nanos telemetry_timeout = std::chrono::milliseconds(200);
  platform::Nanos gimbal_move_time = std::chrono::milliseconds(100);  // per angle command
  platform::Nanos budget = std::chrono::milliseconds(20);             // the 50 Hz period
};

// Why the stage is braking (kFollowing when it is not).
enum class ControlHold : std::uint8_t {
  kInactive,        // the mission has not handed over control
  kFollowing,
  kNoTrajectory,    // nothing planned yet
  kPlannerBrake,    // the local planner asked for it
  kPlannerSilent,   // watchdog: no trajectory message within trajectory_timeout
  kBadTelemetry,    // stale, invalid or non-finite telemetry
  kNonFiniteCommand,
};
const char* to_string(ControlHold hold);

struct ControlStats {
  std::uint64_t cycles = 0, commands = 0, brake_cycles = 0, watchdog_trips = 0, non_finite = 0;
  std::uint64_t fc_errors = 0, gimbal_errors = 0, saturated = 0, overruns = 0;
  double max_ms = 0;
  ControlHold hold = ControlHold::kInactive;
  // Tracking error while following: the last, the largest, and the sum of squares for the RMS.
  double error = 0, max_error = 0, sum_squared_error = 0;
  std::uint64_t error_samples = 0;
  double rms_error() const { return error_samples ? std::sqrt(sum_squared_error / double(error_samples)) : 0.0; }
};

class ControlStage {
 public:
  ControlStage(ControlStageConfig config, hal::FlightController& fc, hal::Gimbal* gimbal,
               const platform::LatestValue<planning::LocalTrajectory>& trajectories);

  // Mission thread: hand control to the stage (true) or take it back (false).
  void set_active(bool active) { active_.store(active, std::memory_order_release); }
  bool active() const { return active_.load(std::memory_order_acquire); }

  // Control thread, every period.
  void step(platform::Nanos now);

  const ControlStats& stats() const { return stats_; }  // control thread
  const TrajectoryTracker& tracker() const { return tracker_; }

 private:
  void hold(ControlHold why);

  ControlStageConfig config_;
  hal::FlightController& fc_;
  hal::Gimbal* gimbal_;
  const platform::LatestValue<planning::LocalTrajectory>& trajectories_;
  planning::LocalTrajectory trajectory_;  // the newest message, copied
  std::uint64_t trajectory_version_ = 0;
  TrajectoryTracker tracker_;
  std::atomic<bool> active_{false};
  platform::Nanos last_step_{0};
  bool tracking_ = false;  // the tracker's state belongs to the current stretch of following
  ControlStats stats_;
};

}  // namespace flyco::control
