// SPDX-License-Identifier: Apache-2.0
#pragma once
// The mission (issue "The closed loop"): idle -> prompt received -> take off -> scan -> return
// -> land -> deliver, with pause, resume and abort from the ground and the failsafes. A pure
// core: the mission thread fills MissionInputs from the stages' outputs, calls step(), and
// carries out the FlightAction it returns (HAL calls, which may block, stay in that wrapper).
// No allocation, no locks, no I/O after construction; every transition goes into a fixed
// ring of events with its time and reason, which the wrapper logs.
//
// Failsafes, checked in this order while airborne (the first that applies wins):
//   telemetry missing or not finite  -> land where it is
//   no LiDAR scan                    -> land where it is (obstacles unseen: no flying back)
//   battery critical                 -> land where it is
//   battery below the return reserve -> return
//   outside the geofence             -> return
//   ground link down past carry-on + hold -> return (from any hover, too: no one can resume it)
// and while scanning: no camera frame -> return; link down past carry-on -> hold (the onboard
// predictor carried on until then), back when the link is; no safe trajectory -> hold (the
// planner keeps trying the route), back once it has had one for planner_recover_s, return after
// planner_hover_s in the hold however it flickers (landing there could put it on the structure
// it scans; each viewpoint the local planner gives up in the hold restarts that clock, while the
// hold is younger than planner_hold_max_s: it is working through the route), and land where it
// is when the way home has no safe trajectory for planner_hover_s either (flickering or not);
// target never in the map -> return; scanning longer than
// max_scan_s -> return. And while returning: no return_progress_m closer to the take-off point
// for return_progress_s -> land where it is.
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "flyco/hal/flight_controller.hpp"
#include "flyco/mission/mission_config.hpp"
#include "flyco/mission/mission_types.hpp"
#include "flyco/platform/clock.hpp"

namespace flyco::mission {

struct MissionInputs {
  platform::Nanos now{0};  // stack clock
  // Flight controller.
  bool telemetry_valid = false;
  hal::FlightState flight_state = hal::FlightState::kUnknown;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, world ENU, origin at take-off
  double battery_fraction = 1;                         // 0..1
  // When (stack clock) the LiDAR last delivered data and the camera a frame; negative: never.
  platform::Nanos last_scan{-1}, last_frame{-1};
  bool target_in_map = false;  // perception has labeled target voxels
  bool link_up = true;         // the ground link answers (prediction client's view)
  bool trajectory_ok = true;   // the local planner flies a checked trajectory (false: braking)
  // Some of the structure being scanned lies below the aircraft (close beside it, horizontally):
  // a landing here would put the aircraft on it. Read while returning.
  bool over_structure = false;
  std::uint64_t viewpoints_given_up = 0;  // by the local planner so far (it grows: it is working through the route)
  // Prediction and route.
  double predicted_coverage = 0;  // share of the newest predicted surface seen
  std::uint64_t predictions = 0;  // predictions received so far; a new one when this grows
  double prediction_change_m = 0; // newest vs the one before (not finite: no comparison)
  int viewpoints_left = -1;       // in the newest route; -1: no route yet
  GroundCommand command = GroundCommand::kNone;
};

struct MissionEvent {
  platform::Nanos t{0};
  MissionState from = MissionState::kIdle, to = MissionState::kIdle;
  Reason reason = Reason::kNone;
};

class MissionStateMachine {
 public:
  static constexpr std::size_t kEventCapacity = 64;

  explicit MissionStateMachine(MissionConfig config = {}) : c_(config) {}

  // Idle only: a prompt that check_prompt() accepted starts the mission (take-off next). False
  // when not idle.
  bool start(platform::Nanos now);
  // Prompt received: the flight layer could not get authority or take off.
  void take_off_refused(platform::Nanos now);
  // Delivering: the delivery folder was written (or could not be).
  void delivery_finished(platform::Nanos now, bool ok);

  // One decision; the mission thread calls it at a fixed rate (10 Hz or faster).
  FlightAction step(const MissionInputs& in);

  MissionState state() const { return state_; }
  FlightAction action() const { return action_for(state_); }
  // Why scanning ended (or the mission never scanned); kNone while it has not.
  Reason outcome() const { return outcome_; }
  Reason hold_reason() const { return hold_reason_; }
  platform::Nanos state_since() const { return since_; }
  // Events in order: event(i) for first_event() <= i < event_count() (older ones are overwritten).
  std::uint64_t event_count() const { return events_total_; }
  std::uint64_t first_event() const { return events_total_ > kEventCapacity ? events_total_ - kEventCapacity : 0; }
  const MissionEvent& event(std::uint64_t i) const { return events_[i % kEventCapacity]; }
  const MissionConfig& config() const { return c_; }

 private:
  static FlightAction action_for(MissionState s);
  void go(MissionState to, Reason why, platform::Nanos now);
  void end_scan(MissionState to, Reason why, platform::Nanos now);  // records the outcome once
  bool airborne() const;
  // A safe trajectory for planner_recover_s at least: a recovery, not a flicker.
  bool trajectory_recovered(platform::Nanos now) const;
  void track(const MissionInputs& in);
  bool failsafe(const MissionInputs& in);  // true when it made a transition
  void scanning(const MissionInputs& in);
  void holding(const MissionInputs& in);
  void returning(const MissionInputs& in);
  void paused(const MissionInputs& in);
  platform::Nanos seconds(double s) const;

  MissionConfig c_;
  MissionState state_ = MissionState::kIdle;
  MissionState paused_from_ = MissionState::kScanning;
  Reason outcome_ = Reason::kNone;
  Reason hold_reason_ = Reason::kNone;
  platform::Nanos since_{0};
  platform::Nanos started_{0};        // prompt accepted: the sensors' grace starts here
  platform::Nanos scan_started_{0};
  platform::Nanos last_telemetry_{0};  // newest valid, finite telemetry
  platform::Nanos link_down_since_{-1};
  platform::Nanos trajectory_good_since_{-1};  // the planner's safe trajectory, unbroken since then
  platform::Nanos unreachable_since_{-1};
  // The planner-failure hover's clock: from entering the hold, or from the last viewpoint the
  // local planner gave up in it (while the hold is younger than planner_hold_max_s).
  platform::Nanos hover_clock_{0};
  // The way home's clocks (returning()): which return they belong to (its state_since), the
  // closest it has come to the take-off point and when, and since when it has had no lasting
  // safe trajectory.
  platform::Nanos return_started_{-1};
  double closest_to_home_ = 0;
  platform::Nanos closer_since_{0};
  platform::Nanos way_home_failing_since_{-1};
  std::uint64_t given_up_seen_ = 0;
  std::uint64_t predictions_seen_ = 0;
  std::int64_t settled_run_ = 0;       // successive predictions that changed less than settled_change_m
  // The latest predictions, for the windowed completion (MissionConfig::completion_window_s):
  // when each arrived, the best coverage read while it was the newest, and whether it was
  // unchanged. A ring; recent_count_ of them hold data, the newest at recent_next_ - 1.
  struct RecentPrediction {
    platform::Nanos arrived{0};
    double best_coverage = 0;
    bool settled = false;
  };
  std::array<RecentPrediction, kCompletionWindowPredictions> recent_{};
  std::size_t recent_next_ = 0, recent_count_ = 0;
  bool windowed_complete(platform::Nanos now) const;
  double coverage_best_ = 0;            // the best coverage so far, and when it last rose
  platform::Nanos coverage_rose_at_{-1};  // saturation_gain over the best before (saturation)
  bool target_found_ = false;
  std::array<MissionEvent, kEventCapacity> events_{};
  std::uint64_t events_total_ = 0;
};

}  // namespace flyco::mission
