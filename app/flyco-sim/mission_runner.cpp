// SPDX-License-Identifier: Apache-2.0
#include "mission_runner.hpp"

#include <algorithm>
#include <cmath>

#include "flyco/platform/log.hpp"
#include "return_height.hpp"

namespace flyco::sim_app {

using mission::FlightAction;
using mission::MissionState;
using platform::Nanos;

void MissionRunner::publish(planning::GlobalPath& path) {
  path.cycle = ++route_cycle_;  // a new route for the local planner's progress count
  routes_.publish(path);
}

// One point where the aircraft is, camera as it is: the local planner flies there and stays.
void MissionRunner::publish_hold(const hal::FcTelemetry& t) {
  route_.count = 1;
  route_.truncated = false;
  auto& p = route_.points[0];
  p = {float(t.position.x), float(t.position.y), float(t.position.z), 0.0F, float(hal::yaw_of(t.attitude)), -1};
  publish(route_);
}

// Up to the return height where it is (higher over a taller structure), then across to above
// the take-off point. Under part of the structure (a tank on legs), level out from under it
// toward home first, and climb there.
void MissionRunner::publish_home(const hal::FcTelemetry& t) {
  const auto predicted = scan_.prediction();
  const std::span<const Eigen::Vector3f> structure =
      predicted != nullptr ? std::span<const Eigen::Vector3f>(predicted->surface.points) : std::span<const Eigen::Vector3f>();
  const double over = return_height(return_height_, structure, kReturnClearance);
  const float z = float(std::max(t.position.z, over));
  const float heading = float(std::atan2(-t.position.y, -t.position.x));
  const Eigen::Vector3d drone(t.position.x, t.position.y, t.position.z);
  const Eigen::Vector3d climb_at = way_out_from_under(drone, Eigen::Vector2d::Zero(), structure, kOverheadRadius, kReturnClearance).value_or(drone);
  route_.count = 0;
  route_.truncated = false;
  if ((climb_at - drone).head<2>().norm() > 0.1)
    route_.points[route_.count++] = {float(climb_at.x()), float(climb_at.y()), float(t.position.z), 0.0F, heading, -1};
  route_.points[route_.count++] = {float(climb_at.x()), float(climb_at.y()), z, 0.0F, heading, -1};
  route_.points[route_.count++] = {0.0F, 0.0F, z, 0.0F, heading, -1};
  publish(route_);
}

void MissionRunner::enter(FlightAction action, const hal::FcTelemetry& t, Nanos now) {
  switch (action) {
    case FlightAction::kTakeOff:
      if (platform::Status s = fc_.request_authority(); !s.is_ok()) {
        FLYCO_LOG_ERROR("mission", "no flight-control authority: %s", s.message().c_str());
        machine_.take_off_refused(now);
        return;
      }
      if (platform::Status s = fc_.take_off(); !s.is_ok()) {
        FLYCO_LOG_ERROR("mission", "take-off refused: %s", s.message().c_str());
        machine_.take_off_refused(now);
        return;
      }
      take_off_ns_.store(now.count());
      break;
    case FlightAction::kFollowRoute:
      if (flight_ != nullptr) flight_->control().set_active(true);
      planned_cycle_ = 0;  // hand over the newest plan at once
      break;
    case FlightAction::kHover:
      // Waiting for a safe trajectory, the planner keeps trying the route (the local stage
      // brakes and hovers while it has none); any other hover holds the point it is at.
      if (!(machine_.state() == MissionState::kHolding && machine_.hold_reason() == mission::Reason::kPlannerFailed)) publish_hold(t);
      break;
    case FlightAction::kReturnHome: publish_home(t); break;
    case FlightAction::kLand:
      if (flight_ != nullptr) flight_->control().set_active(false);
      if (platform::Status s = fc_.land(); !s.is_ok()) FLYCO_LOG_ERROR("mission", "landing refused: %s", s.message().c_str());
      break;
    case FlightAction::kStayOnGround:
      if (landed_ns_.load() < 0 && take_off_ns_.load() >= 0) landed_ns_.store(now.count());
      break;
  }
}

void MissionRunner::step(Nanos now) {
  const hal::FcTelemetry t = fc_.telemetry();
  const ScanFigures f = scan_.figures();
  if (const std::uint64_t n = camera_frames_ ? camera_frames_() : 0; n != frames_seen_) {
    frames_seen_ = n;
    last_frame_ = now;
  }
  if (const std::uint64_t n = lidar_packets_ ? lidar_packets_() : 0; n != packets_seen_) {
    packets_seen_ = n;
    last_packets_ = now;
  }
  mission::MissionInputs in;
  in.now = now;
  in.telemetry_valid = t.valid;
  in.flight_state = t.state;
  in.position = {t.position.x, t.position.y, t.position.z};
  in.battery_fraction = t.battery_fraction;
  in.last_scan = last_packets_;
  in.last_frame = last_frame_;
  in.target_in_map = f.target_voxels > 0;
  in.link_up = !f.on_fallback;
  // Braking on a route it was given is a planner failure. Before the first route there is
  // nothing to plan; an empty route is the global planner's "nothing left to see", which the
  // hover answers and the mission's nothing-reachable rule ends (the house row's upper bound,
  // seed 1, once returned as a planner failure from it).
  if (flight_ != nullptr) {
    const planning::LocalStageStats ls = flight_->planner().published_stats().latest();
    in.trajectory_ok = !(ls.braking && route_cycle_ > 0 && !ls.route_empty);
    in.viewpoints_given_up = ls.unreachable.total;
  }
  // Only the way home asks (a landing instead of it would need somewhere to come down).
  if (machine_.state() == MissionState::kReturning) {
    const auto predicted = scan_.prediction();
    in.over_structure = predicted != nullptr && over_structure(in.position, predicted->surface.points, kLandingClearance);
  }
  in.predicted_coverage = f.predicted_coverage;
  in.predictions = f.predictions;
  in.prediction_change_m = f.prediction_change_m;
  in.viewpoints_left = f.viewpoints_left;
  const std::uint64_t events_before = machine_.event_count();
  const FlightAction action = machine_.step(in);
  for (std::uint64_t i = std::max(events_before, machine_.first_event()); i < machine_.event_count(); ++i) {
    const mission::MissionEvent& e = machine_.event(i);
    FLYCO_LOG_INFO("mission", "%s -> %s (%s); newest scan %.2f s old, frame %.2f s old, battery %.0f %%, coverage %.1f %%",
                   mission::to_string(e.from), mission::to_string(e.to), mission::to_string(e.reason),
                   1e-9 * double((now - in.last_scan).count()), 1e-9 * double((now - in.last_frame).count()),
                   100 * in.battery_fraction, 100 * in.predicted_coverage);
  }
  if (action != action_) {
    action_ = action;
    enter(action, t, now);
  }
  // While scanning, the newest global route goes to the local planner as it is planned.
  if (action_ == FlightAction::kFollowRoute) {
    scan_.routes().read(planned_);
    if (planned_.cycle != 0 && planned_.cycle != planned_cycle_) {
      planned_cycle_ = planned_.cycle;
      publish(planned_);
    }
  }
  state_.store(machine_.state(), std::memory_order_release);
}

}  // namespace flyco::sim_app
