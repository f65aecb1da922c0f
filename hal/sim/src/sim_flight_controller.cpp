// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/sim/sim_flight_controller.hpp"

#include <cmath>

namespace flyco::hal::sim {

platform::Status SimFlightController::request_authority() {
  if (refuse_authority_.load())
    return platform::Status::error("flight controller refused control authority (remote controller not in P-mode)");
  authority_.store(true);
  return platform::Status::ok();
}

platform::Status SimFlightController::take_off() {
  if (!authority_.load()) return platform::Status::error("take-off refused: no control authority");
  const FlightState state = telemetry().state;
  if (state != FlightState::kOnGround && state != FlightState::kStopped)
    return platform::Status::error("take-off refused: not on the ground");
  takeoff_requested_.store(true);
  return platform::Status::ok();
}

platform::Status SimFlightController::land() {
  if (!authority_.load()) return platform::Status::error("landing refused: no control authority");
  land_requested_.store(true);
  return platform::Status::ok();
}

platform::Status SimFlightController::command_velocity(const VelocityCommand& c) {
  if (!c.velocity.finite() || !std::isfinite(c.yaw_rate))
    return platform::Status::error("velocity command with a non-finite value refused");
  if (!authority_.load()) return platform::Status::error("velocity command refused: no control authority");
  command_.publish({c, clock_.now().count()});
  return platform::Status::ok();
}

platform::Status SimFlightController::brake() {
  if (!authority_.load()) return platform::Status::error("brake refused: no control authority");
  command_.publish({VelocityCommand{}, clock_.now().count()});
  return platform::Status::ok();
}

FcTelemetry SimFlightController::telemetry() const {
  return telemetry_.latest();
}

void SimFlightController::apply(VehicleSim& vehicle, platform::Nanos now) {
  if (takeoff_requested_.exchange(false)) vehicle.take_off();
  if (land_requested_.exchange(false)) vehicle.land();
  TimedCommand c;
  if (!command_.read(c)) return;
  if (now - platform::Nanos{c.t_ns} > watchdog_) {
    // Commands stopped: hold position, as the aircraft's own failsafe does.
    if (!watchdog_tripped_ && vehicle.state().flight == FlightState::kInAir) {
      watchdog_tripped_ = true;
      watchdog_trips_.fetch_add(1);
    }
    vehicle.command(VelocityCommand{});
    return;
  }
  watchdog_tripped_ = false;
  vehicle.command(c.command);
}

void SimFlightController::publish(const VehicleState& s, platform::Nanos now) {
  FcTelemetry t;
  t.t_sample = now;
  t.position = s.position;
  t.velocity = s.velocity;
  t.attitude = {std::cos(s.yaw / 2), 0, 0, std::sin(s.yaw / 2)};
  t.battery_fraction = s.battery;
  t.battery_voltage = 44.0 + 8.8 * s.battery;  // 12S pack, roughly linear
  t.state = s.flight;
  t.have_authority = authority_.load();
  t.valid = true;
  telemetry_.publish(t);
}

}  // namespace flyco::hal::sim
