// SPDX-License-Identifier: Apache-2.0
#pragma once
// The mission thread (10 Hz): fills the mission core's inputs from the stages (telemetry, the
// map's newest scan, the frames, the prediction client's link state, the local planner, the
// scan loop's coverage and route) and carries out the action it returns. It is the only writer
// of the route the local planner follows: the global planner's route while scanning, a point to
// hold while hovering, the way home when returning. Flight-controller calls that may block
// (authority, take-off, landing) are made here, never on the control thread.
#include <atomic>
#include <functional>

#include "flyco/hal/flight_controller.hpp"
#include "flyco/mission/mission_state_machine.hpp"
#include "flyco/perception/segmented_frame_buffer.hpp"
#include "local_flight.hpp"
#include "scan_loop.hpp"

namespace flyco::sim_app {

class MissionRunner {
 public:
  MissionRunner(mission::MissionConfig config, hal::FlightController& fc, ScanLoop& scan, double return_height_m = 6.0)
      : machine_(config), fc_(fc), scan_(scan), return_height_(return_height_m) {}

  // Before the threads start; the local flight reads routes() from then on. The sensors are
  // alive while their counters grow: `lidar_packets`, the packets the LiDAR driver delivered
  // (even a scan with no return counts: above the Mid-360's -7 degree edge nothing is in
  // range); `camera_frames`, the frames perception received (whether or not it found the
  // target in them: a prompt on empty sky is "target never found", not a dead camera).
  void attach(LocalFlight& flight, std::function<std::uint64_t()> lidar_packets, std::function<std::uint64_t()> camera_frames) {
    flight_ = &flight;
    lidar_packets_ = std::move(lidar_packets);
    camera_frames_ = std::move(camera_frames);
  }
  const platform::LatestValue<planning::GlobalPath>& routes() const { return routes_; }

  // The prompt was checked (mission::check_prompt); take off on the next step.
  bool start(platform::Nanos now) { return machine_.start(now); }
  // Mission thread.
  void step(platform::Nanos now);
  // Any thread: where the mission stands.
  mission::MissionState state() const { return state_.load(std::memory_order_acquire); }

  // Any thread once delivering, or after the threads stopped.
  mission::MissionStateMachine& machine() { return machine_; }
  platform::Nanos take_off_time() const { return platform::Nanos(take_off_ns_.load()); }
  platform::Nanos landed_time() const { return platform::Nanos(landed_ns_.load()); }

 private:
  void enter(mission::FlightAction action, const hal::FcTelemetry& t, platform::Nanos now);
  void publish_hold(const hal::FcTelemetry& t);
  void publish_home(const hal::FcTelemetry& t);
  void publish(planning::GlobalPath& path);

  mission::MissionStateMachine machine_;
  hal::FlightController& fc_;
  ScanLoop& scan_;
  LocalFlight* flight_ = nullptr;
  double return_height_;
  // m the way home keeps above the predicted structure's top: the local planner's 0.85 m
  // clearance and the drone's 0.55 m radius, with room for a top the prediction has low.
  static constexpr double kReturnClearance = 2.0;
  // m around the aircraft (horizontally) that must be free of the structure for a landing
  // where it is: its 0.55 m radius plus a metre for the descent's drift.
  static constexpr double kLandingClearance = 1.5;
  // m (horizontally) within which a part of the structure above the aircraft hangs over it, so
  // that the way home flies level out from under it before it climbs (way_out_from_under): just
  // over the local planner's 0.85 m clearance, so that a wall the drone keeps that clearance
  // from does not count, and under the 0.5 m spacing of the prediction's points twice over.
  static constexpr double kOverheadRadius = 1.0;
  platform::LatestValue<planning::GlobalPath> routes_;
  planning::GlobalPath route_, planned_;
  std::function<std::uint64_t()> lidar_packets_, camera_frames_;
  std::uint64_t route_cycle_ = 0, planned_cycle_ = 0, frames_seen_ = 0, packets_seen_ = 0;
  platform::Nanos last_frame_{-1}, last_packets_{-1};
  mission::FlightAction action_ = mission::FlightAction::kStayOnGround;
  std::atomic<mission::MissionState> state_{mission::MissionState::kIdle};
  std::atomic<std::int64_t> take_off_ns_{-1}, landed_ns_{-1};
};

}  // namespace flyco::sim_app
