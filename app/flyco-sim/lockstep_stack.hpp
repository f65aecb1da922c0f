// SPDX-License-Identifier: Apache-2.0
#pragma once
// The onboard drivers (real Mid-360 driver over UDP, real R SDK gimbal driver over the CAN test
// transport, the simulated flight controller) running on lockstep threads against the
// simulator, with the caller's thread as the simulation driver: the composition flyco-sim runs,
// and the one the HIL tests and the simulator benchmark use. With enable_mapping(), a 10 Hz
// mapping thread builds the map from the driver's packets and the telemetry's poses.
#include <unistd.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include <thread>

#include "flyco/hal/dji_rsdk/rsdk_gimbal.hpp"
#include "flyco/hal/livox/mid360_driver.hpp"
#include "flyco/hal/sim/simulator.hpp"
#include "flyco/mapping/mapping_stage.hpp"
#include "flyco/platform/rate_loop.hpp"
#include "flyco/platform/spsc_ring.hpp"
#include "flyco/platform/sim_clock.hpp"
#include "flyco/platform/thread_group.hpp"
#include "cpu_tally.hpp"
#include "latency_record.hpp"
#include "local_flight.hpp"
#include "sim_perception.hpp"

namespace flyco::sim_app {

using namespace std::chrono_literals;

// Each process its own block of loopback ports, so parallel runs (ctest -j) do not collide.
inline hal::livox::Ports unique_livox_ports() {
  return hal::livox::consecutive_ports(static_cast<std::uint16_t>(40000 + (getpid() % 1500) * 16));
}

// A small test world with the ground, the fire station 25 m east and a pine tree 12 m north,
// built from the meshes in `scene_dir` (hal/sim/scenes/default).
inline platform::Status build_test_world(hal::sim::World& world, const std::string& scene_dir) {
  world.add_ground(200);
  std::uint32_t id = 0;
  const hal::sim::Rgb brick{150, 62, 45};
  if (auto s = world.load_mesh(scene_dir + "/fire_station.obj", "fire_station",
                               hal::sim::ObjectRole::kTarget, {{25, 0, 0}, 0, 1}, id, &brick);
      !s)
    return s;
  if (auto s = world.load_mesh(scene_dir + "/pine_tree.obj", "pine", hal::sim::ObjectRole::kClutter,
                               {{0, 12, 0}, 0, 1}, id);
      !s)
    return s;
  return world.commit();
}

class LockstepStack {
 public:
  // `control(now)` runs at 50 Hz on the control thread. `config` describes the simulated world's
  // devices; its LiDAR ports are replaced by a block unique to this process.
  explicit LockstepStack(const hal::sim::World& world, hal::sim::SimulatorConfig config = {})
      : clock_({.start = 0ns, .charge = platform::ComputeCharge::kFixed, .fixed_charge = 50us}),
        sim_(world, with_unique_ports(config), clock_),
        lidar_(clock_, lidar_config()),
        gimbal_(clock_, sim_.onboard_can(), gimbal_config()),
        threads_({.realtime = false, .fold_cpus = false, .lockstep = &clock_}),
        lidar_offset_(config.lidar_offset),
        lidar_mount_(config.lidar_mount),
        camera_offset_(config.camera_offset) {}

  ~LockstepStack() { stop(); }

  // Before start(): run the mapping stage on its own 10 Hz thread. The LiDAR thread hands it
  // the packets and the telemetry's poses (sampled every 10 ms) through two SPSC rings.
  void enable_mapping(mapping::MappingStageConfig config) {
    config.scans.lidar_in_body.translation() =
        Eigen::Vector3d(lidar_offset_.x, lidar_offset_.y, lidar_offset_.z);
    const std::array<double, 3> mount = hal::sensor_to_body_diagonal(lidar_mount_);
    config.scans.lidar_in_body.linear() = Eigen::Vector3d(mount[0], mount[1], mount[2]).asDiagonal();
    mapping_ = std::make_unique<mapping::MappingStage>(config);
    packet_ring_ = std::make_unique<PacketRing>();
    pose_ring_ = std::make_unique<PoseRing>();
  }

  // After enable_mapping(), before start(): the local planner on a 20 Hz thread on the mapping
  // thread's clearance grid and the newest of `routes`, and the control stage on the control
  // thread after the control callback. The mission hands over with local_flight()->control().
  void enable_local_flight(planning::LocalStageConfig planner, control::ControlStageConfig control,
                           const platform::LatestValue<planning::GlobalPath>& routes) {
    local_ = std::make_unique<LocalFlight>(planner, control, fc(), gimbal_, routes);
  }
  LocalFlight* local_flight() { return local_.get(); }
  const LocalFlight* local_flight() const { return local_.get(); }
  platform::LoopStats local_loop_stats() const { return local_loop_.stats(); }

  // Before start(): one more periodic thread on the lockstep clock (the closed loop's
  // prediction, global planning and mission threads).
  void add_loop(const char* name, platform::Nanos period, platform::Nanos budget, std::function<void(platform::Nanos)> body) {
    extra_.push_back({name, period, budget, std::move(body), std::make_unique<platform::RateLoop>(clock_, period, budget)});
  }
  // Before start(): runs on the local planner's thread before each of its cycles, its compute
  // charged to that cycle (the benchmark's synchronous ablation runs global planning here).
  void set_before_local_cycle(std::function<void(platform::Nanos)> hook) { before_local_ = std::move(hook); }
  // Before start(): the local planner's per-cycle CPU times go to `record` (the report's plot).
  void record_local_latency(LatencyRecord* record) { local_latency_ = record; }
  // Before start(): called on the mapping thread after each cycle (the scan loop's snapshots).
  void set_after_mapping(std::function<void(const mapping::MappingStage&, platform::Nanos)> hook) { after_mapping_ = std::move(hook); }
  // After stop(): an added loop's statistics, by name (zeros for an unknown name).
  platform::LoopStats loop_stats(const std::string& name) const {
    for (const auto& e : extra_)
      if (name == e.name) return e.loop->stats();
    return {};
  }

  platform::Status start(std::function<void(platform::Nanos)> control) {
    control_ = std::move(control);
    if (auto s = sim_.open(); !s) return s;
    std::atomic<bool> up{false};
    std::thread serve([&] {
      while (!up) {
        sim_.serve_sensor_commands();
        std::this_thread::sleep_for(1ms);
      }
    });
    const platform::Status s = lidar_.start();
    up = true;
    serve.join();
    if (!s) return s;
    using platform::CpuSet;
    using platform::SchedPolicy;
    threads_.add({"lidar", SchedPolicy::kOther, 0, CpuSet::of({0}), 10ms, "", 256 * 1024, 5ms},
                 [this](const std::atomic<bool>& stop) {
                   lidar_loop_.run(
                       [this](platform::LoopContext&) {
                         lidar_.service(0ns);
                         hal::LidarPacket p;
                         while (lidar_.read_packet(p)) {
                           packets_.fetch_add(1);
                           if (packet_ring_ && !packet_ring_->try_push(p)) mapping_drops_.fetch_add(1);
                         }
                         if (pose_ring_) {
                           mapping::Pose pose;
                           if (mapping::pose_from_telemetry(fc().telemetry(), pose) && pose.t != last_pose_t_) {
                             last_pose_t_ = pose.t;
                             if (!pose_ring_->try_push(pose)) mapping_drops_.fetch_add(1);
                           }
                         }
                         hal::ImuSample imu;
                         while (lidar_.read_imu(imu)) imu_samples_.fetch_add(1);
                       },
                       stop);
                 });
    threads_.add({"gimbal", SchedPolicy::kOther, 0, CpuSet::of({0}), 20ms, "", 256 * 1024, 5ms},
                 [this](const std::atomic<bool>& stop) {
                   gimbal_loop_.run([this](platform::LoopContext&) { gimbal_.service(0ns); }, stop);
                 });
    threads_.add({"control", SchedPolicy::kOther, 0, CpuSet::of({0}), 20ms, "", 256 * 1024, 5ms},
                 [this](const std::atomic<bool>& stop) {
                   control_loop_.run(
                       [this](platform::LoopContext& ctx) {
                         control_(ctx.now());
                         if (local_) local_->control_cycle(ctx.now());
                       },
                       stop);
                 });
    if (mapping_) {
      threads_.add({"mapping", SchedPolicy::kOther, 0, CpuSet::of({0}), 100ms, "", 256 * 1024, 10ms},
                   [this](const std::atomic<bool>& stop) {
                     mapping_loop_.run(
                         [this](platform::LoopContext&) {
                           // Lockstep charges a fixed compute time to the clock; the real CPU
                           // time of each cycle is kept here as well (the thread's own, so
                           // that other work on the host does not count).
                           mapping_cpu_.time([this] {
                             mapping::Pose pose;
                             while (pose_ring_->try_pop(pose)) mapping_->add_pose(pose);
                             while (packet_ring_->try_pop(packet_)) mapping_->add_packet(packet_);
                             if (local_) local_->after_mapping(*mapping_);
                             if (after_mapping_) after_mapping_(*mapping_, clock_.now());
                           });
                         },
                         stop);
                   });
    }
    if (local_) {
      threads_.add({"local", SchedPolicy::kOther, 0, CpuSet::of({0}), 50ms, "", 512 * 1024, 10ms},
                   [this](const std::atomic<bool>& stop) {
                     local_loop_.run(
                         [this](platform::LoopContext& ctx) {
                           if (before_local_) before_local_(ctx.now());
                           if (local_latency_ != nullptr)
                             local_latency_->time(ctx.now(), [&] { local_->plan_cycle(ctx.now()); });
                           else
                             local_->plan_cycle(ctx.now());
                         },
                         stop);
                   });
    }
    for (auto& e : extra_) {
      threads_.add({e.name, SchedPolicy::kOther, 0, CpuSet::of({0}), e.period, "", 8 * 1024 * 1024, e.budget},
                   [&e](const std::atomic<bool>& stop) {
                     e.loop->run([&e](platform::LoopContext& ctx) { e.body(ctx.now()); }, stop);
                   });
    }
    if (auto t = threads_.start(); !t) return t;
    started_ = true;
    return platform::Status::ok();
  }

  // Drives the simulation until `done()` or `limit` of simulated time.
  platform::Nanos run_until(const std::function<bool()>& done, platform::Nanos limit) {
    while (now_ < limit && !done()) {
      now_ += 2ms;
      sim_.step_to(now_);
      clock_.advance_to(now_);
    }
    return now_;
  }

  void stop() {
    if (!started_) return;
    threads_.request_stop();
    clock_.shutdown();
    threads_.join();
    lidar_.stop();
    started_ = false;
  }

  platform::SimClock& clock() { return clock_; }
  hal::sim::Simulator& sim() { return sim_; }
  hal::livox::Mid360Driver& lidar() { return lidar_; }
  hal::dji_rsdk::RsdkGimbal& gimbal() { return gimbal_; }
  hal::FlightController& fc() { return sim_.flight_controller(); }
  // Where the simulator mounts the gimbal on the body (FLU, m): perception and the local
  // planner need the same lever arm.
  Eigen::Vector3d camera_offset() const { return {camera_offset_.x, camera_offset_.y, camera_offset_.z}; }
  std::uint64_t packets() const { return packets_.load(); }
  std::uint64_t imu_samples() const { return imu_samples_.load(); }
  // After enable_mapping(), before start(): label each scan with perception in the loop.
  void enable_perception(perception::SimSegmenterConfig model, perception::RefinerConfig refiner, perception::Prompt prompt) {
    perception_ = std::make_unique<SimPerception>(sim_, gimbal_, mapping_->poses(),
                                                  perception::CameraMount{camera_offset()},
                                                  std::move(model), refiner, std::move(prompt));
    mapping_->label_scan = [this](mapping::DeskewedScan& scan) { perception_->label(scan, clock_.now()); };
  }
  SimPerception* perception() { return perception_.get(); }
  const SimPerception* perception() const { return perception_.get(); }
  // Before start(): see the map before each window move, on the mapping thread.
  void set_before_recenter(std::function<void(mapping::OccupancyMap&)> hook) { mapping_->before_recenter = std::move(hook); }
  // After stop(): the map itself, e.g. to drain it into the mission octree.
  mapping::OccupancyMap* mutable_map() { return mapping_ ? &mapping_->mutable_map() : nullptr; }

  // After stop(): the mapping stage (null unless enabled) and its loop's statistics.
  const mapping::MappingStage* mapping() const { return mapping_.get(); }
  platform::LoopStats mapping_loop_stats() const { return mapping_loop_.stats(); }
  std::uint64_t mapping_drops() const { return mapping_drops_.load(); }
  std::int64_t mapping_cpu_max_ns() const { return mapping_cpu_.max_ns(); }
  std::int64_t mapping_cpu_sum_ns() const { return mapping_cpu_.sum_ns(); }

 private:
  using PacketRing = platform::SpscRing<hal::LidarPacket, 1024>;  // ~0.5 s of packets
  using PoseRing = platform::SpscRing<mapping::Pose, 128>;
  static hal::sim::SimulatorConfig with_unique_ports(hal::sim::SimulatorConfig c) {
    c.livox.ports = unique_livox_ports();
    return c;
  }
  // Attitude feedback at 50 Hz: perception interpolates the camera's pose at each frame's time
  // from it, and a 10 Hz poll would leave frames up to 100 ms past the newest sample.
  static hal::dji_rsdk::RsdkGimbalConfig gimbal_config() {
    hal::dji_rsdk::RsdkGimbalConfig c;
    c.attitude_poll_period = 20ms;
    return c;
  }
  static hal::livox::Mid360Config lidar_config() {
    hal::livox::Mid360Config c;
    c.lidar_ip = {127, 0, 0, 1};
    c.host_ip = {127, 0, 0, 1};
    c.ports = unique_livox_ports();
    c.host_discovery_port = static_cast<std::uint16_t>(c.ports.lidar_discovery + 9);  // see consecutive_ports
    return c;
  }

  platform::SimClock clock_;
  hal::sim::Simulator sim_;
  hal::livox::Mid360Driver lidar_;
  hal::dji_rsdk::RsdkGimbal gimbal_;
  platform::RateLoop lidar_loop_{clock_, 10ms, 5ms};
  platform::RateLoop gimbal_loop_{clock_, 20ms, 5ms};
  platform::RateLoop control_loop_{clock_, 20ms, 5ms};
  platform::RateLoop mapping_loop_{clock_, 100ms, 10ms};  // 10 Hz, within the 10 ms budget
  platform::RateLoop local_loop_{clock_, 50ms, 10ms};    // 20 Hz
  std::unique_ptr<mapping::MappingStage> mapping_;
  std::unique_ptr<PacketRing> packet_ring_;
  std::unique_ptr<PoseRing> pose_ring_;
  hal::LidarPacket packet_;
  platform::Nanos last_pose_t_{-1};
  std::atomic<std::uint64_t> mapping_drops_{0};
  CpuTally mapping_cpu_;  // written by the mapping thread only
  platform::ThreadGroup threads_;
  hal::Vec3 lidar_offset_;   // where the simulator mounts the Mid-360 on the body
  hal::LidarMount lidar_mount_;  // and which way up
  hal::Vec3 camera_offset_;  // and the gimbal
  std::unique_ptr<SimPerception> perception_;
  std::unique_ptr<LocalFlight> local_;
  LatencyRecord* local_latency_ = nullptr;
  std::function<void(platform::Nanos)> before_local_;
  struct ExtraLoop {
    const char* name;
    platform::Nanos period, budget;
    std::function<void(platform::Nanos)> body;
    std::unique_ptr<platform::RateLoop> loop;
  };
  std::vector<ExtraLoop> extra_;
  std::function<void(const mapping::MappingStage&, platform::Nanos)> after_mapping_;
  std::function<void(platform::Nanos)> control_;
  std::atomic<std::uint64_t> packets_{0}, imu_samples_{0};
  platform::Nanos now_{0};
  bool started_ = false;
};

}  // namespace flyco::sim_app
