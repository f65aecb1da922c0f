// SPDX-License-Identifier: Apache-2.0
#pragma once
// The systems-check flight flyco-sim flies until the flight stages (perception, prediction,
// planning, control) exist: authority, take-off, climb to 5 m, a gimbal sweep and a slow yaw
// turn while hovering, landing. It exercises every device path of the onboard stack against
// the simulator; it does not scan anything.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

#include "flyco/hal/flight_controller.hpp"
#include "flyco/hal/gimbal.hpp"

namespace flyco::sim_app {

class CheckFlight {
 public:
  enum class Phase { kAuthority, kTakeOff, kClimb, kHover, kLand, kLanding, kDone, kFailed };

  CheckFlight(hal::FlightController& fc, hal::Gimbal& gimbal, platform::Nanos hover_for)
      : fc_(fc), gimbal_(gimbal), hover_for_(hover_for) {}

  // Control thread, 50 Hz.
  void step(platform::Nanos now);

  Phase phase() const { return phase_.load(); }
  const char* phase_name() const;
  const std::string& failure() const { return failure_; }

 private:
  hal::FlightController& fc_;
  hal::Gimbal& gimbal_;
  platform::Nanos hover_for_;
  std::atomic<Phase> phase_{Phase::kAuthority};
  platform::Nanos hover_start_{0};
  std::string failure_;
};

}  // namespace flyco::sim_app
