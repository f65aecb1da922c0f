// SPDX-License-Identifier: Apache-2.0
#include "check_flight.hpp"

namespace flyco::sim_app {
namespace {
constexpr double kHoverHeight = 5.0;  // m
}

const char* CheckFlight::phase_name() const {
  switch (phase()) {
    case Phase::kAuthority: return "authority";
    case Phase::kTakeOff: return "take-off";
    case Phase::kClimb: return "climb";
    case Phase::kHover: return "hover";
    case Phase::kLand:
    case Phase::kLanding: return "landing";
    case Phase::kDone: return "landed";
    case Phase::kFailed: return "failed";
  }
  return "?";
}

void CheckFlight::step(platform::Nanos now) {
  const hal::FcTelemetry t = fc_.telemetry();
  switch (phase()) {
    case Phase::kAuthority:
      if (auto s = fc_.request_authority(); !s) {
        failure_ = s.message();
        phase_ = Phase::kFailed;
      } else {
        phase_ = Phase::kTakeOff;
      }
      return;
    case Phase::kTakeOff:
      if (auto s = fc_.take_off(); !s) {
        failure_ = s.message();
        phase_ = Phase::kFailed;
      } else {
        phase_ = Phase::kClimb;
      }
      return;
    case Phase::kClimb:
      if (t.state != hal::FlightState::kInAir) return;
      (void)fc_.command_velocity({{0, 0, std::clamp(kHoverHeight - t.position.z, -1.0, 1.0)}, 0});
      if (std::abs(t.position.z - kHoverHeight) < 0.1) {
        phase_ = Phase::kHover;
        hover_start_ = now;
      }
      return;
    case Phase::kHover: {
      const double s = double((now - hover_start_).count()) / 1e9;
      // Hold height, turn slowly, and sweep the gimbal through its pitch range and back.
      (void)fc_.command_velocity({{0, 0, std::clamp(kHoverHeight - t.position.z, -1.0, 1.0)}, 0.15});
      const double pitch = -0.5 * (1 - std::cos(0.4 * s)) * (60.0 * M_PI / 180.0);
      (void)gimbal_.command_angles(pitch, 0.4 * std::sin(0.2 * s), std::chrono::milliseconds(200));
      if (now - hover_start_ >= hover_for_) phase_ = Phase::kLand;
      return;
    }
    case Phase::kLand:
      if (auto s = fc_.land(); !s) {
        failure_ = s.message();
        phase_ = Phase::kFailed;
      } else {
        phase_ = Phase::kLanding;
      }
      return;
    case Phase::kLanding:
      if (t.state == hal::FlightState::kOnGround) phase_ = Phase::kDone;
      return;
    default: return;
  }
}

}  // namespace flyco::sim_app
