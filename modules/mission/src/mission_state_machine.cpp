// SPDX-License-Identifier: Apache-2.0
#include "flyco/mission/mission_state_machine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace flyco::mission {

using platform::Nanos;

Nanos MissionStateMachine::seconds(double s) const { return std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(s)); }

FlightAction MissionStateMachine::action_for(MissionState s) {
  switch (s) {
    case MissionState::kPromptReceived:
    case MissionState::kTakingOff: return FlightAction::kTakeOff;
    case MissionState::kScanning: return FlightAction::kFollowRoute;
    case MissionState::kPaused:
    case MissionState::kHolding: return FlightAction::kHover;
    case MissionState::kReturning: return FlightAction::kReturnHome;
    case MissionState::kLanding: return FlightAction::kLand;
    case MissionState::kIdle:
    case MissionState::kDelivering:
    case MissionState::kDone: return FlightAction::kStayOnGround;
  }
  return FlightAction::kHover;
}

void MissionStateMachine::go(MissionState to, Reason why, Nanos now) {
  events_[events_total_ % kEventCapacity] = {now, state_, to, why};
  ++events_total_;
  state_ = to;
  since_ = now;
}

void MissionStateMachine::end_scan(MissionState to, Reason why, Nanos now) {
  if (outcome_ == Reason::kNone) outcome_ = why;
  go(to, why, now);
}

bool MissionStateMachine::trajectory_recovered(Nanos now) const {
  return trajectory_good_since_.count() >= 0 && now - trajectory_good_since_ >= seconds(c_.planner_recover_s);
}

bool MissionStateMachine::airborne() const {
  switch (state_) {
    case MissionState::kTakingOff:
    case MissionState::kScanning:
    case MissionState::kPaused:
    case MissionState::kHolding:
    case MissionState::kReturning: return true;
    default: return false;
  }
}

bool MissionStateMachine::start(Nanos now) {
  if (state_ != MissionState::kIdle) return false;
  started_ = now;
  last_telemetry_ = now;
  go(MissionState::kPromptReceived, Reason::kPromptAccepted, now);
  return true;
}

void MissionStateMachine::take_off_refused(Nanos now) {
  if (state_ == MissionState::kPromptReceived) end_scan(MissionState::kDone, Reason::kTakeOffFailed, now);
}

void MissionStateMachine::delivery_finished(Nanos now, bool ok) {
  if (state_ == MissionState::kDelivering) go(MissionState::kDone, ok ? Reason::kDelivered : Reason::kDeliveryFailed, now);
}

// What every state needs to know about time: when the inputs were last good.
void MissionStateMachine::track(const MissionInputs& in) {
  if (in.telemetry_valid && in.position.allFinite() && std::isfinite(in.battery_fraction)) last_telemetry_ = in.now;
  if (in.target_in_map) target_found_ = true;
  if (in.link_up) {
    link_down_since_ = Nanos{-1};
  } else if (link_down_since_.count() < 0) {
    link_down_since_ = in.now;
  }
  if (!in.trajectory_ok) {
    trajectory_good_since_ = Nanos{-1};
  } else if (trajectory_good_since_.count() < 0) {
    trajectory_good_since_ = in.now;
  }
  // Given-up viewpoints are counted where the hold reads them (holding()); here only the mark.
  if (state_ != MissionState::kHolding) given_up_seen_ = in.viewpoints_given_up;
  if (in.viewpoints_left != 0) {
    unreachable_since_ = Nanos{-1};
  } else if (unreachable_since_.count() < 0) {
    unreachable_since_ = in.now;
  }
  // "The prediction has stopped changing": successive predictions within settled_change_m.
  if (in.predictions > predictions_seen_) {
    predictions_seen_ = in.predictions;
    const bool settled = std::isfinite(in.prediction_change_m) && in.prediction_change_m <= c_.settled_change_m;
    settled_run_ = settled ? settled_run_ + 1 : 0;
    recent_[recent_next_] = {in.now, in.predicted_coverage, settled};
    recent_next_ = (recent_next_ + 1) % recent_.size();
    recent_count_ = std::min(recent_count_ + 1, recent_.size());
  } else if (recent_count_ > 0) {
    // The coverage rises as images come in while a prediction is the newest.
    RecentPrediction& newest = recent_[(recent_next_ + recent_.size() - 1) % recent_.size()];
    newest.best_coverage = std::max(newest.best_coverage, in.predicted_coverage);
  }
}

bool MissionStateMachine::windowed_complete(Nanos now) const {
  double best = 0;
  std::int64_t settled = 0;
  for (std::size_t k = 0; k < recent_count_; ++k) {
    const RecentPrediction& p = recent_[(recent_next_ + recent_.size() - 1 - k) % recent_.size()];
    if (now - p.arrived > seconds(c_.completion_window_s)) break;  // newest first: the rest are older
    best = std::max(best, p.best_coverage);
    settled += p.settled ? 1 : 0;
  }
  return best >= c_.coverage_threshold && settled >= c_.settled_predictions;
}

bool MissionStateMachine::failsafe(const MissionInputs& in) {
  const Nanos now = in.now;
  // A sensor's silence counts from its last sample, or from the prompt if it never sent one.
  const auto silent_for = [&](Nanos last) { return now - std::max(last, started_); };
  if (now - last_telemetry_ > seconds(c_.telemetry_timeout_s)) {
    end_scan(MissionState::kLanding, Reason::kTelemetryTimeout, now);
    return true;
  }
  if (silent_for(in.last_scan) > seconds(c_.lidar_timeout_s)) {
    end_scan(MissionState::kLanding, Reason::kLidarTimeout, now);
    return true;
  }
  if (in.battery_fraction < c_.battery_critical) {
    end_scan(MissionState::kLanding, Reason::kBatteryCritical, now);
    return true;
  }
  const bool going_home = state_ == MissionState::kReturning || (state_ == MissionState::kPaused && paused_from_ == MissionState::kReturning);
  if (going_home) return false;  // already doing what the rest would ask
  if (in.battery_fraction < c_.battery_return_reserve) {
    end_scan(MissionState::kReturning, Reason::kBatteryLow, now);
    return true;
  }
  const double horizontal = in.position.head<2>().norm();
  if ((c_.geofence_radius_m > 0 && horizontal > c_.geofence_radius_m) ||
      (c_.geofence_max_height_m > 0 && in.position.z() > c_.geofence_max_height_m)) {
    end_scan(MissionState::kReturning, Reason::kGeofence, now);
    return true;
  }
  if (link_down_since_.count() >= 0 && now - link_down_since_ > seconds(c_.link_carry_on_s + c_.link_hold_s)) {
    end_scan(MissionState::kReturning, Reason::kLinkLost, now);
    return true;
  }
  return false;
}

void MissionStateMachine::scanning(const MissionInputs& in) {
  const Nanos now = in.now;
  if (in.command == GroundCommand::kAbort) return end_scan(MissionState::kReturning, Reason::kAbortedFromGround, now);
  if (now - std::max(in.last_frame, scan_started_) > seconds(c_.camera_timeout_s))
    return end_scan(MissionState::kReturning, Reason::kCameraTimeout, now);
  if (link_down_since_.count() >= 0 && now - link_down_since_ > seconds(c_.link_carry_on_s)) {
    hold_reason_ = Reason::kLinkLost;
    return go(MissionState::kHolding, Reason::kLinkLost, now);
  }
  if (!in.trajectory_ok) {
    hold_reason_ = Reason::kPlannerFailed;
    hover_clock_ = now;
    return go(MissionState::kHolding, Reason::kPlannerFailed, now);
  }
  if (!target_found_ && now - scan_started_ > seconds(c_.target_search_s))
    return end_scan(MissionState::kReturning, Reason::kTargetNotFound, now);
  if (now - scan_started_ > seconds(c_.max_scan_s)) return end_scan(MissionState::kReturning, Reason::kScanTimeLimit, now);
  const bool complete = c_.completion_window_s > 0 ? windowed_complete(now)
                                                   : in.predicted_coverage >= c_.coverage_threshold && settled_run_ >= c_.settled_predictions;
  if (target_found_ && complete) return end_scan(MissionState::kReturning, Reason::kScanComplete, now);
  if (unreachable_since_.count() >= 0 && now - unreachable_since_ >= seconds(c_.nothing_reachable_s))
    return end_scan(MissionState::kReturning, Reason::kNothingReachable, now);
  // A new best, saturation_gain over the last, restarts the saturation clock. A fall does not:
  // predictions that flicker with surface they drop again a second later (rooms seen through
  // a window) pulled the house row's coverage from 96 % to 45-60 % every minute or two, and a
  // clock restarted by each fall never ran out. New surface that is real keeps the coverage
  // under saturated_coverage until it is seen.
  if (coverage_rose_at_.count() < 0 || in.predicted_coverage >= coverage_best_ + c_.saturation_gain) {
    coverage_best_ = std::max(coverage_best_, in.predicted_coverage);
    coverage_rose_at_ = now;
  }
  if (target_found_ && in.predicted_coverage >= c_.saturated_coverage && now - coverage_rose_at_ > seconds(c_.saturation_window_s))
    return end_scan(MissionState::kReturning, Reason::kCoverageSaturated, now);
  if (in.command == GroundCommand::kPause) {
    paused_from_ = MissionState::kScanning;
    return go(MissionState::kPaused, Reason::kPausedFromGround, now);
  }
}

void MissionStateMachine::holding(const MissionInputs& in) {
  const Nanos now = in.now;
  if (in.command == GroundCommand::kAbort) return end_scan(MissionState::kReturning, Reason::kAbortedFromGround, now);
  if (hold_reason_ == Reason::kLinkLost) {
    if (in.link_up) return go(MissionState::kScanning, Reason::kLinkBack, now);
    return;  // the return after link_hold_s is a failsafe: it applies to a pause as well
  }
  // The planner keeps trying while the aircraft hovers. A trajectory that comes and goes is
  // not a recovery: it must last, and the hold's own length decides the landing.
  if (trajectory_recovered(now)) return go(MissionState::kScanning, Reason::kPlannerBack, now);
  // Each viewpoint the local planner gives up is progress through the route: it restarts the
  // hover's clock, for as long as the whole hold is younger than planner_hold_max_s. A count of
  // four give-ups returned the fire station with a third of it unseen, from in front of seven
  // viewpoints behind a wall; the bound in time still ends a hold that never gets anywhere.
  if (in.viewpoints_given_up > given_up_seen_) {
    given_up_seen_ = in.viewpoints_given_up;
    if (now - since_ < seconds(c_.planner_hold_max_s)) hover_clock_ = now;
  }
  // Landing where it hovers could put it on the structure it scans (a roof under it): it
  // goes home instead, and lands where it is only if no way home can be planned either.
  if (now - hover_clock_ > seconds(c_.planner_hover_s)) return end_scan(MissionState::kReturning, Reason::kPlannerFailed, now);
}

void MissionStateMachine::returning(const MissionInputs& in) {
  const Nanos now = in.now;
  // A second abort: land where it is.
  if (in.command == GroundCommand::kAbort) return go(MissionState::kLanding, Reason::kAbortedFromGround, now);
  const double to_home = in.position.head<2>().norm();
  if (return_started_ != since_) {
    // A new way home (or one resumed from a pause): its clocks start now. The hover that sent it
    // home does not count against the way home: that gets its own planner_hover_s.
    return_started_ = since_;
    closest_to_home_ = to_home;
    closer_since_ = now;
    way_home_failing_since_ = Nanos{-1};
  }
  // As in the hold, a trajectory that comes and goes is not a recovery: only one that lasts
  // planner_recover_s stops the clock.
  if (!in.trajectory_ok) {
    if (way_home_failing_since_.count() < 0) way_home_failing_since_ = now;
  } else if (trajectory_recovered(now)) {
    way_home_failing_since_ = Nanos{-1};
  }
  // The way home failing (no trajectory, or no progress) lands where the aircraft is, unless
  // that is on the structure: there it keeps trying, and the battery's critical level (a
  // failsafe above) or the ground's abort lands it. On the house row a stuck return over the
  // roof landed on it.
  if (way_home_failing_since_.count() >= 0 && now - way_home_failing_since_ > seconds(c_.planner_hover_s) && !in.over_structure)
    return end_scan(MissionState::kLanding, Reason::kPlannerFailed, now);
  if (to_home <= c_.home_radius_m) return go(MissionState::kLanding, Reason::kArrivedHome, now);
  if (std::isfinite(to_home) && to_home < closest_to_home_ - c_.return_progress_m) {
    closest_to_home_ = to_home;
    closer_since_ = now;
  }
  if (now - closer_since_ > seconds(c_.return_progress_s) && !in.over_structure)
    return end_scan(MissionState::kLanding, Reason::kNoProgressHome, now);
  if (in.command == GroundCommand::kPause) {
    paused_from_ = MissionState::kReturning;
    return go(MissionState::kPaused, Reason::kPausedFromGround, now);
  }
}

void MissionStateMachine::paused(const MissionInputs& in) {
  const Nanos now = in.now;
  if (in.command == GroundCommand::kAbort) {
    if (paused_from_ == MissionState::kReturning) return go(MissionState::kLanding, Reason::kAbortedFromGround, now);
    return end_scan(MissionState::kReturning, Reason::kAbortedFromGround, now);
  }
  if (in.command == GroundCommand::kResume) {
    // Time spent paused is neither searching nor scanning time.
    if (paused_from_ == MissionState::kScanning) scan_started_ += now - since_;
    return go(paused_from_, Reason::kResumedFromGround, now);
  }
}

FlightAction MissionStateMachine::step(const MissionInputs& in) {
  track(in);
  const Nanos now = in.now;
  if (airborne() && failsafe(in)) return action();
  switch (state_) {
    case MissionState::kIdle:
    case MissionState::kDelivering:
    case MissionState::kDone: break;
    case MissionState::kPromptReceived:
      if (in.command == GroundCommand::kAbort) {
        end_scan(MissionState::kDone, Reason::kAbortedFromGround, now);
      } else if (in.telemetry_valid && (in.flight_state == hal::FlightState::kTakingOff || in.flight_state == hal::FlightState::kInAir)) {
        go(MissionState::kTakingOff, Reason::kNone, now);
      } else if (now - since_ > seconds(c_.takeoff_timeout_s)) {
        end_scan(MissionState::kDone, Reason::kTakeOffFailed, now);
      }
      break;
    case MissionState::kTakingOff:
      if (in.command == GroundCommand::kAbort) {
        end_scan(MissionState::kLanding, Reason::kAbortedFromGround, now);
      } else if (in.telemetry_valid && in.flight_state == hal::FlightState::kInAir) {
        scan_started_ = now;
        go(MissionState::kScanning, Reason::kAirborne, now);
      } else if (now - started_ > seconds(c_.takeoff_timeout_s)) {
        end_scan(MissionState::kLanding, Reason::kTakeOffFailed, now);
      }
      break;
    case MissionState::kScanning: scanning(in); break;
    case MissionState::kHolding: holding(in); break;
    case MissionState::kReturning: returning(in); break;
    case MissionState::kPaused: paused(in); break;
    case MissionState::kLanding:
      if (in.telemetry_valid && (in.flight_state == hal::FlightState::kOnGround || in.flight_state == hal::FlightState::kStopped))
        go(MissionState::kDelivering, Reason::kLanded, now);
      break;
  }
  return action();
}

}  // namespace flyco::mission
