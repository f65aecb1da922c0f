// SPDX-License-Identifier: Apache-2.0
#pragma once
// Drives a MissionStateMachine the way the mission thread does, at 10 Hz, with inputs that
// stay healthy (fresh sensors, link up, a safe trajectory, battery full) unless a test changes
// them, and a flight controller that follows the action it is given.
#include <chrono>
#include <functional>

#include "flyco/mission/mission_state_machine.hpp"

namespace flyco::mission::test {

using namespace std::chrono_literals;

class MissionHarness {
 public:
  explicit MissionHarness(MissionConfig config = {}) : sm(config) {}

  // Prompt accepted, climbed and scanning.
  void fly_to_scanning() {
    sm.start(in.now);
    run_for(1s);
  }

  // Advances time, keeping the sensors fresh, and lets the aircraft obey: it leaves the ground
  // on take-off, touches down half a second into a landing, and (with auto_home) is home when
  // returning.
  void run_for(platform::Nanos span, const std::function<void(MissionInputs&)>& each = {}) {
    const platform::Nanos end = in.now + span;
    while (in.now < end) {
      in.now += 100ms;
      if (sensors_alive) {
        in.last_scan = in.now;
        in.last_frame = in.now;
      }
      if (each) each(in);
      const FlightAction a = sm.step(in);
      in.command = GroundCommand::kNone;  // a command is one message
      obey(a);
    }
  }
  void command(GroundCommand c) {
    in.command = c;
    run_for(100ms);
  }
  // Whether any event so far has this reason.
  bool saw(Reason r) const {
    for (std::uint64_t i = sm.first_event(); i < sm.event_count(); ++i)
      if (sm.event(i).reason == r) return true;
    return false;
  }

  MissionStateMachine sm;
  MissionInputs in = [] {
    MissionInputs i;
    i.telemetry_valid = true;
    i.flight_state = hal::FlightState::kOnGround;
    i.position = {0, 0, 0};
    return i;
  }();
  bool sensors_alive = true;
  bool auto_home = false;  // returning reaches home at once

 private:
  int landing_steps_ = 0;
  void obey(FlightAction a) {
    switch (a) {
      case FlightAction::kTakeOff:
        in.flight_state = hal::FlightState::kInAir;
        in.position = {0, 0, 5};
        break;
      case FlightAction::kFollowRoute:
        if (in.position.head<2>().norm() < 10) in.position = {20, 0, 8};
        break;
      case FlightAction::kReturnHome:
        if (auto_home) in.position = {0, 0, 8};
        break;
      case FlightAction::kLand:
        // Touch-down half a second after the landing starts.
        if (++landing_steps_ >= 5) in.flight_state = hal::FlightState::kOnGround;
        break;
      default: break;
    }
  }
};

}  // namespace flyco::mission::test
