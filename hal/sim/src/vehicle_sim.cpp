// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/sim/vehicle_sim.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::hal::sim {

VehicleSim::VehicleSim(VehicleConfig config, Vec3 start, double start_yaw)
    : config_(config), ground_z_(start.z), rng_(config.seed) {
  state_.position = start;
  state_.yaw = start_yaw;
}

bool VehicleSim::take_off() {
  if (state_.flight != FlightState::kOnGround && state_.flight != FlightState::kStopped) return false;
  state_.flight = FlightState::kTakingOff;
  return true;
}

bool VehicleSim::land() {
  if (state_.flight != FlightState::kInAir && state_.flight != FlightState::kTakingOff) return false;
  state_.flight = FlightState::kLanding;
  return true;
}

void VehicleSim::step(double dt, const World* world) {
  if (dt <= 0 || state_.collided) return;
  VehicleState& s = state_;
  // What velocity the autopilot is trying to reach.
  Vec3 want{0, 0, 0};
  double yaw_rate = 0;
  switch (s.flight) {
    case FlightState::kTakingOff:
      want.z = config_.vertical_speed;
      if (s.position.z >= ground_z_ + config_.takeoff_height) s.flight = FlightState::kInAir;
      break;
    case FlightState::kInAir:
      want = command_.velocity;
      yaw_rate = std::clamp(command_.yaw_rate, -config_.max_yaw_rate, config_.max_yaw_rate);
      break;
    case FlightState::kLanding:
      want.z = -config_.vertical_speed;
      break;
    default:
      s.velocity = {0, 0, 0};
      s.acceleration = {0, 0, 0};
      s.yaw_rate = 0;
      return;  // on the ground: nothing moves
  }
  const double speed = std::sqrt(want.x * want.x + want.y * want.y + want.z * want.z);
  if (speed > config_.max_speed) {
    const double k = config_.max_speed / speed;
    want = {want.x * k, want.y * k, want.z * k};
  }
  // Wind: the mean plus gusts, an Ornstein-Uhlenbeck process per axis (horizontal only).
  if (config_.gust_sigma > 0) {
    const double a = dt / config_.gust_time_constant;
    const double b = config_.gust_sigma * std::sqrt(2 * a);
    gust_.x += -a * gust_.x + b * unit_(rng_);
    gust_.y += -a * gust_.y + b * unit_(rng_);
  }
  const Vec3 wind{config_.mean_wind.x + gust_.x, config_.mean_wind.y + gust_.y, 0.0};
  // First-order tracking of the command relative to the air, with an acceleration limit and
  // quadratic drag that the controller does not cancel instantly.
  const Vec3 air{s.velocity.x - wind.x, s.velocity.y - wind.y, s.velocity.z};
  const double air_speed = std::sqrt(air.x * air.x + air.y * air.y + air.z * air.z);
  Vec3 acc{(want.x - s.velocity.x) / config_.velocity_time_constant - config_.drag * air_speed * air.x,
           (want.y - s.velocity.y) / config_.velocity_time_constant - config_.drag * air_speed * air.y,
           (want.z - s.velocity.z) / config_.velocity_time_constant - config_.drag * air_speed * air.z};
  const double a_norm = std::sqrt(acc.x * acc.x + acc.y * acc.y + acc.z * acc.z);
  if (a_norm > config_.max_acceleration) {
    const double k = config_.max_acceleration / a_norm;
    acc = {acc.x * k, acc.y * k, acc.z * k};
  }
  s.velocity = {s.velocity.x + acc.x * dt, s.velocity.y + acc.y * dt, s.velocity.z + acc.z * dt};
  s.acceleration = acc;
  s.yaw_rate = yaw_rate;
  s.position = {s.position.x + s.velocity.x * dt, s.position.y + s.velocity.y * dt, s.position.z + s.velocity.z * dt};
  s.yaw = std::remainder(s.yaw + yaw_rate * dt, 2 * M_PI);
  s.battery = std::max(0.0, s.battery - dt / config_.endurance_s);

  if (s.flight == FlightState::kLanding && s.position.z <= ground_z_) {
    s.position.z = ground_z_;
    s.velocity = {0, 0, 0};
    s.flight = FlightState::kOnGround;
    return;
  }
  if (s.position.z < ground_z_) s.position.z = ground_z_;
  if (world != nullptr) {
    // Any mesh but the ground within the drone's radius is a crash.
    std::uint32_t hit = 0;
    if (world->clearance(s.position, config_.radius, false, &hit) < config_.radius) {
      s.collided = true;
      s.collided_with = hit;
      s.velocity = {0, 0, 0};
    }
  }
}

}  // namespace flyco::hal::sim
