// SPDX-License-Identifier: Apache-2.0
#include "flyco/control/control_stage.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::control {
namespace {

bool finite(const ControlCommand& c) {
  return c.velocity.velocity.finite() && std::isfinite(c.velocity.yaw_rate) && std::isfinite(c.gimbal_pitch) &&
         std::isfinite(c.gimbal_yaw);
}

}  // namespace

const char* to_string(ControlHold hold) {
  switch (hold) {
    case ControlHold::kInactive: return "inactive";
    case ControlHold::kFollowing: return "following";
    case ControlHold::kNoTrajectory: return "no trajectory yet";
    case ControlHold::kPlannerBrake: return "local planner asked to brake";
    case ControlHold::kPlannerSilent: return "watchdog: local planner silent";
    case ControlHold::kBadTelemetry: return "telemetry stale, invalid or non-finite";
    case ControlHold::kNonFiniteCommand: return "non-finite command refused";
  }
  return "?";
}

ControlStage::ControlStage(ControlStageConfig config, hal::FlightController& fc, hal::Gimbal* gimbal,
                           const platform::LatestValue<planning::LocalTrajectory>& trajectories)
    : config_(config), fc_(fc), gimbal_(gimbal), trajectories_(trajectories), tracker_(config.tracker) {}

void ControlStage::hold(ControlHold why) {
  if (why == ControlHold::kPlannerSilent && stats_.hold != ControlHold::kPlannerSilent) ++stats_.watchdog_trips;
  stats_.hold = why;
  ++stats_.brake_cycles;
  tracking_ = false;
  if (!fc_.brake().is_ok()) ++stats_.fc_errors;
}

void ControlStage::step(platform::Nanos now) {
  const platform::Nanos cpu0 = platform::cpu_stopwatch_now();
  ++stats_.cycles;
  const double dt = last_step_.count() > 0 ? std::clamp(platform::to_seconds(now - last_step_), 1e-3, 0.1) : 0.02;
  last_step_ = now;
  std::uint64_t version = 0;
  if (trajectories_.version() != trajectory_version_ && trajectories_.read(trajectory_, version))
    trajectory_version_ = version;

  if (!active_.load(std::memory_order_acquire)) {
    stats_.hold = ControlHold::kInactive;
    tracking_ = false;
  } else {
    const hal::FcTelemetry t = fc_.telemetry();
    const bool telemetry_ok = t.valid && t.position.finite() && t.velocity.finite() && t.attitude.finite() &&
                              now - t.t_sample <= config_.telemetry_timeout;
    if (!telemetry_ok) {
      hold(ControlHold::kBadTelemetry);
    } else if (trajectory_version_ == 0 || trajectory_.mode == planning::TrajectoryMode::kNone) {
      hold(ControlHold::kNoTrajectory);
    } else if (now - trajectory_.t_pub > config_.trajectory_timeout) {
      hold(ControlHold::kPlannerSilent);
    } else if (trajectory_.mode == planning::TrajectoryMode::kBrake) {
      hold(ControlHold::kPlannerBrake);
    } else {
      const Eigen::Vector3d position(t.position.x, t.position.y, t.position.z);
      const Eigen::Vector3d velocity(t.velocity.x, t.velocity.y, t.velocity.z);
      if (!tracking_) tracker_.reset(position);
      const planning::TrajectorySample ref = planning::sample_trajectory(trajectory_, platform::to_seconds(now - trajectory_.t_start));
      const ControlCommand c = tracker_.update(ref, position, velocity, hal::yaw_of(t.attitude), dt);
      if (!finite(c)) {
        ++stats_.non_finite;
        hold(ControlHold::kNonFiniteCommand);
      } else {
        tracking_ = true;
        stats_.hold = ControlHold::kFollowing;
        if (fc_.command_velocity(c.velocity).is_ok()) ++stats_.commands; else ++stats_.fc_errors;
        if (gimbal_ != nullptr && !gimbal_->command_angles(c.gimbal_pitch, c.gimbal_yaw, config_.gimbal_move_time).is_ok())
          ++stats_.gimbal_errors;
        stats_.saturated += c.saturated ? 1 : 0;
        stats_.error = (ref.position - position).norm();
        stats_.max_error = std::max(stats_.max_error, stats_.error);
        stats_.sum_squared_error += stats_.error * stats_.error;
        ++stats_.error_samples;
      }
    }
  }
  const platform::Nanos took = platform::cpu_stopwatch_now() - cpu0;
  stats_.max_ms = std::max(stats_.max_ms, platform::to_seconds(took) * 1e3);
  if (took > config_.budget) ++stats_.overruns;
}

}  // namespace flyco::control
