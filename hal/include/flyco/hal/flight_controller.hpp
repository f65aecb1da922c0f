// SPDX-License-Identifier: Apache-2.0
#pragma once
// The aircraft's flight controller seen from the onboard computer: control authority, take-off
// and landing, velocity + yaw-rate commands in the world frame, and telemetry.
#include <cstdint>

#include "flyco/hal/geometry.hpp"
#include "flyco/platform/clock.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::hal {

enum class FlightState : std::uint8_t { kUnknown, kStopped, kOnGround, kTakingOff, kInAir, kLanding };

struct FcTelemetry {
  platform::Nanos t_sample{0};
  Vec3 position;           // m, world ENU, origin at take-off
  Vec3 velocity;           // m/s, world ENU
  Quat attitude;           // body FLU -> world ENU
  double battery_fraction = 0;  // 0..1
  double battery_voltage = 0;   // V
  FlightState state = FlightState::kUnknown;
  bool have_authority = false;
  bool valid = false;
};

struct VelocityCommand {
  Vec3 velocity;          // m/s, world ENU
  double yaw_rate = 0;    // rad/s, positive counter-clockwise seen from above
};

class FlightController {
 public:
  virtual ~FlightController() = default;

  // Mission thread. May block up to a back end's stated timeout (the vendor SDK's calls take
  // up to ~1 s). Authority can be refused (RC not in the right mode) or lost at any time.
  virtual platform::Status request_authority() = 0;
  virtual void release_authority() = 0;
  virtual platform::Status take_off() = 0;
  virtual platform::Status land() = 0;

  // Control thread at 50-100 Hz: never blocks. Non-finite values are refused with an error and
  // nothing reaches the aircraft. A back end brakes if commands stop for its watchdog period.
  virtual platform::Status command_velocity(const VelocityCommand& command) = 0;
  // Control thread: stop and hold position now.
  virtual platform::Status brake() = 0;

  // Any thread, lock-free: the latest telemetry.
  virtual FcTelemetry telemetry() const = 0;
};

}  // namespace flyco::hal
