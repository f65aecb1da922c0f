// SPDX-License-Identifier: Apache-2.0
#pragma once
// The HIL tests' mission script: authority, take-off, a 6 m square at 3 m and <= 1 m/s with the
// gimbal turned towards the next corner, land.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "flyco/hal/flight_controller.hpp"
#include "flyco/hal/gimbal.hpp"
#include "flyco/platform/clock.hpp"

namespace flyco::test {

constexpr double kDeg = M_PI / 180.0;

// A small mission script: authority, take-off, four corners at <= 1 m/s, land.
struct SquareMission {
  enum class Phase { kAuthority, kTakeOff, kClimb, kLeg, kLand, kDone, kFailed } phase = Phase::kAuthority;
  hal::FlightController* fc = nullptr;
  hal::Gimbal* gimbal = nullptr;
  std::array<hal::Vec3, 5> corners{{{0, 0, 3}, {6, 0, 3}, {6, 6, 3}, {0, 6, 3}, {0, 0, 3}}};
  std::size_t leg = 0;
  std::vector<double> corner_errors;
  std::string failure;

  void step(platform::Nanos) {
    const hal::FcTelemetry t = fc->telemetry();
    switch (phase) {
      case Phase::kAuthority:
        if (auto s = fc->request_authority(); !s) {
          failure = s.message();
          phase = Phase::kFailed;
          return;
        }
        phase = Phase::kTakeOff;
        return;
      case Phase::kTakeOff:
        if (fc->take_off()) phase = Phase::kClimb;
        return;
      case Phase::kClimb:
        if (t.state == hal::FlightState::kInAir) phase = Phase::kLeg;
        (void)fc->brake();
        return;
      case Phase::kLeg: {
        const hal::Vec3 goal = corners[leg];
        const hal::Vec3 e{goal.x - t.position.x, goal.y - t.position.y, goal.z - t.position.z};
        const double d = std::sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
        if (d < 0.15) {
          corner_errors.push_back(d);
          if (++leg == corners.size()) phase = Phase::kLand;
          return;
        }
        const double speed = std::min(1.0, 0.8 * d);
        (void)fc->command_velocity({{e.x / d * speed, e.y / d * speed, e.z / d * speed}, 0.0});
        // The gimbal looks down at 30 deg and turns toward the direction of travel.
        (void)gimbal->command_angles(-30 * kDeg, std::atan2(e.y, e.x), std::chrono::milliseconds(500));
        return;
      }
      case Phase::kLand:
        (void)fc->land();
        phase = Phase::kDone;
        return;
      default: return;
    }
  }
};

// Flies the whole mission on `rig` (a sim_app::LockstepStack): binds the mission to the rig's
// devices, starts the rig with `also(now)` run after each mission step on the control thread,
// drives it until the aircraft is back on the ground or `limit`, and stops it. The simulated end
// time, or nothing if the rig would not start.
template <class Rig, class Also>
std::optional<platform::Nanos> fly_square(Rig& rig, SquareMission& mission, Also&& also,
                                          platform::Nanos limit = std::chrono::seconds(120)) {
  mission.fc = &rig.fc();
  mission.gimbal = &rig.gimbal();
  if (!rig.start([&](platform::Nanos now) {
        mission.step(now);
        also(now);
      }))
    return std::nullopt;
  const platform::Nanos end = rig.run_until(
      [&] { return mission.phase == SquareMission::Phase::kDone && rig.sim().vehicle().flight == hal::FlightState::kOnGround; },
      limit);
  rig.stop();
  return end;
}

}  // namespace flyco::test
