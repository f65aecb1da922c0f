// SPDX-License-Identifier: Apache-2.0
#pragma once
// The FlightController the onboard stack sees in simulation. Onboard threads call the
// FlightController methods; the simulator thread applies what they asked for to the VehicleSim
// and publishes telemetry back. The two sides meet only in lock-free channels and atomics.
//
// Behaviour copied from the real aircraft where the stack depends on it: commands need
// authority, authority can be refused (scripted), and a command watchdog brakes the aircraft
// when velocity commands stop arriving.
#include <atomic>

#include "flyco/hal/flight_controller.hpp"
#include "flyco/hal/sim/vehicle_sim.hpp"
#include "flyco/platform/latest_value.hpp"

namespace flyco::hal::sim {

struct TimedCommand {
  VelocityCommand command;
  std::int64_t t_ns = 0;
};

class SimFlightController final : public FlightController {
 public:
  explicit SimFlightController(platform::Clock& clock,
                               platform::Nanos watchdog = std::chrono::milliseconds(500))
      : clock_(clock), watchdog_(watchdog) {}

  // ---- onboard side ----
  platform::Status request_authority() override;
  void release_authority() override { authority_.store(false); }
  platform::Status take_off() override;
  platform::Status land() override;
  platform::Status command_velocity(const VelocityCommand& command) override;
  platform::Status brake() override;
  FcTelemetry telemetry() const override;

  // ---- simulator side (one thread) ----
  // Applies pending requests and the latest command (or a brake, if it is older than the
  // watchdog) to the vehicle.
  void apply(VehicleSim& vehicle, platform::Nanos now);
  void publish(const VehicleState& state, platform::Nanos now);

  // Fault scripting.
  void refuse_authority(bool refuse) { refuse_authority_.store(refuse); }
  std::uint64_t watchdog_trips() const { return watchdog_trips_.load(); }

 private:
  platform::Clock& clock_;
  const platform::Nanos watchdog_;
  std::atomic<bool> authority_{false};
  std::atomic<bool> refuse_authority_{false};
  std::atomic<bool> takeoff_requested_{false};
  std::atomic<bool> land_requested_{false};
  platform::LatestValue<TimedCommand> command_;
  platform::LatestValue<FcTelemetry> telemetry_;
  std::atomic<std::uint64_t> watchdog_trips_{0};
  bool watchdog_tripped_ = false;  // simulator side
};

}  // namespace flyco::hal::sim
