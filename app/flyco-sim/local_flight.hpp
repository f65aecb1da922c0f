// SPDX-License-Identifier: Apache-2.0
#pragma once
// The local flight chain as the onboard stack composes it: the mapping thread exports its
// clearance grid after each scan (through a triple buffer), the 20 Hz local planning thread
// plans on the newest grid and the newest global route, and the control thread's 50 Hz stage
// tracks the result through the FlightController and Gimbal. LockstepStack wires one in with
// enable_local_flight(); the mission hands control over with control().set_active(true).
#include <atomic>
#include <functional>
#include <memory>

#include "flyco/control/control_stage.hpp"
#include "flyco/hal/flight_controller.hpp"
#include "flyco/hal/gimbal.hpp"
#include "flyco/mapping/clearance_export.hpp"
#include "flyco/mapping/mapping_stage.hpp"
#include "flyco/planning/clearance_grid_map.hpp"
#include "flyco/planning/local_planning_stage.hpp"
#include "flyco/platform/triple_buffer.hpp"
#include "cpu_tally.hpp"

namespace flyco::sim_app {

class LocalFlight {
 public:
  LocalFlight(planning::LocalStageConfig planner, control::ControlStageConfig control, hal::FlightController& fc,
              hal::Gimbal& gimbal, const platform::LatestValue<planning::GlobalPath>& routes)
      : fc_(fc), gimbal_(gimbal), routes_(routes), planner_(planner), control_(control, fc, &gimbal, planner_.output()) {}

  // Mapping thread, after the packets of a cycle: a new scan's map goes out as a grid around
  // the drone.
  void after_mapping(const mapping::MappingStage& mapping) {
    if (mapping.counters().scans == exported_scans_) return;
    exported_scans_ = mapping.counters().scans;
    const hal::FcTelemetry t = fc_.telemetry();
    if (!t.valid || !t.position.finite()) return;
    export_cpu_.time([&] {
      topics::ClearanceGrid& grid = grids_.back();
      const Eigen::Vector3f drone(float(t.position.x), float(t.position.y), float(t.position.z));
      mapping::export_clearance(mapping.map(), mapping.field(), drone, grid);
      if (after_export_) after_export_(grid, drone);
      grid.scan = exported_scans_;
      grid.t_sample_ns = t.t_sample.count();
      grids_.publish();
    });
  }

  // Before the threads start: called on the mapping thread on each exported grid before it
  // goes out, with where the drone is (the scan mission adds obstacles where the map has not
  // looked: mapping::UnseenObstacles).
  void set_after_export(std::function<void(topics::ClearanceGrid&, const Eigen::Vector3f& drone)> hook) { after_export_ = std::move(hook); }

  // Local planning thread, at 20 Hz.
  void plan_cycle(platform::Nanos now) {
    // Until the mission hands control over (after take-off) the flight controller flies alone:
    // a plan from its climb would leave a reference the controller must then catch up with.
    // The first plan starts from where the aircraft is when control begins.
    if (!control_.active()) return;
    map_.use(grids_.acquire());
    routes_.read(route_);
    const hal::FcTelemetry t = fc_.telemetry();
    const hal::GimbalAttitude g = gimbal_.attitude();
    planning::LocalState measured;
    measured.position = {t.position.x, t.position.y, t.position.z};
    measured.velocity = {t.velocity.x, t.velocity.y, t.velocity.z};
    const double yaw = hal::yaw_of(t.attitude);
    measured.pitch = g.valid ? g.pitch : 0.0;
    measured.yaw = yaw + (g.valid ? g.yaw : 0.0);
    (void)planner_.run_cycle(measured, route_, map_, now);
  }

  // Control thread, every cycle.
  void control_cycle(platform::Nanos now) { control_.step(now); }

  control::ControlStage& control() { return control_; }
  // After the threads stopped.
  const planning::LocalPlanningStage& planner() const { return planner_; }
  std::int64_t export_cpu_max_ns() const { return export_cpu_.max_ns(); }
  std::int64_t export_cpu_sum_ns() const { return export_cpu_.sum_ns(); }

 private:
  hal::FlightController& fc_;
  hal::Gimbal& gimbal_;
  const platform::LatestValue<planning::GlobalPath>& routes_;
  platform::TripleBuffer<topics::ClearanceGrid> grids_{topics::ClearanceGridConfig{}};
  std::function<void(topics::ClearanceGrid&, const Eigen::Vector3f&)> after_export_;
  planning::ClearanceGridMap map_;
  planning::GlobalPath route_;
  planning::LocalPlanningStage planner_;
  control::ControlStage control_;
  std::uint64_t exported_scans_ = 0;  // mapping thread
  CpuTally export_cpu_;  // the grid's export and unseen obstacles, on the mapping thread
};

}  // namespace flyco::sim_app
