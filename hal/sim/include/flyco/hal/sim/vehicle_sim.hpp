// SPDX-License-Identifier: Apache-2.0
#pragma once
// A quadrotor as the flight controller flies it: velocity tracking with a first-order response
// and an acceleration limit, quadratic drag, optional wind gusts, automatic take-off and
// landing, battery drain over its endurance, and collision against every mesh of the World
// with the drone's radius (a collision ends the run as a failure).
#include <cstdint>
#include <random>

#include "flyco/hal/flight_controller.hpp"
#include "flyco/hal/sim/world.hpp"
#include "flyco/platform/clock.hpp"

namespace flyco::hal::sim {

struct VehicleConfig {
  double velocity_time_constant = 0.3;  // s, first-order response to a velocity command
  double max_acceleration = 4.0;        // m/s^2
  double max_speed = 10.0;              // m/s, the aircraft's own limit
  double drag = 0.05;                   // 1/m, quadratic drag coefficient per unit mass
  double max_yaw_rate = 150.0 * M_PI / 180.0;
  double takeoff_height = 1.5;          // m above the start, as DJI's auto take-off
  double vertical_speed = 1.0;          // m/s during take-off and landing
  double radius = 0.55;                 // m, for collisions
  double endurance_s = 24 * 60.0;       // full battery to empty
  Vec3 mean_wind{};                     // m/s, world ENU, the steady wind (horizontal)
  double gust_sigma = 0.0;              // m/s, wind gust strength around the mean (0 = steady)
  double gust_time_constant = 2.0;      // s
  std::uint64_t seed = 1;
};

struct VehicleState {
  Vec3 position;  // m, world ENU
  Vec3 velocity;  // m/s
  Vec3 acceleration;  // m/s^2, world ENU, over the last step
  double yaw = 0;  // rad, counter-clockwise from +x (east)
  double yaw_rate = 0;  // rad/s
  double battery = 1.0;
  FlightState flight = FlightState::kOnGround;
  bool collided = false;
  std::uint32_t collided_with = 0;  // object id
};

class VehicleSim {
 public:
  VehicleSim(VehicleConfig config, Vec3 start, double start_yaw);

  void command(const VelocityCommand& c) { command_ = c; }
  bool take_off();  // false unless on the ground
  bool land();      // false unless in the air
  // Advances by dt; checks collisions against `world` (pass nullptr to skip).
  void step(double dt, const World* world);

  const VehicleState& state() const { return state_; }
  const VehicleConfig& config() const { return config_; }

 private:
  VehicleConfig config_;
  VehicleState state_;
  VelocityCommand command_;
  double ground_z_ = 0;
  Vec3 gust_;  // the gusts' deviation from the mean wind
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace flyco::hal::sim
