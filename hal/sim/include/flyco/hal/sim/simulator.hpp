// SPDX-License-Identifier: Apache-2.0
#pragma once
// The lockstep simulator: one World, the vehicle, the simulated Mid-360 (speaking the real UDP
// wire format through LivoxEmulator), the R SDK gimbal on a CAN test transport, and the gimbal
// camera. Its owner (flyco-sim or a HIL test) calls step_to(t) and then advances the SimClock to
// t, so the onboard stack sees sensor data for [t_prev, t) before it runs past t.
#include <memory>

#include "flyco/hal/sim/camera_sim.hpp"
#include "flyco/hal/sim/lidar_sim.hpp"
#include "flyco/hal/sim/livox_emulator.hpp"
#include "flyco/hal/sim/rsdk_gimbal_sim.hpp"
#include "flyco/hal/sim/sim_flight_controller.hpp"
#include "flyco/hal/sim/vehicle_sim.hpp"
#include "flyco/hal/sim/world.hpp"
#include "flyco/hal/socketcan/linux_can_bus.hpp"

namespace flyco::hal::sim {

// Where an inverted Mid-360 hangs: under the body, between the landing legs.
inline constexpr Vec3 kUnderBodyLidarOffset{0.0, 0.0, 0.15};

struct SimulatorConfig {
  LidarSimConfig lidar;
  VehicleConfig vehicle;
  SimGimbalConfig gimbal;
  CameraSimConfig camera;
  LivoxEmulatorConfig livox;
  platform::Nanos physics_step = std::chrono::milliseconds(2);
  platform::Nanos imu_period = std::chrono::milliseconds(5);  // 200 Hz
  // Body frame origin: the aircraft's reference point at the height of its landing gear's feet,
  // so the vehicle's z is its height above the ground.
  Vec3 lidar_offset{0.0, 0.0, 0.45};   // m: the Mid-360 sits on top (for kUpright)
  LidarMount lidar_mount = LidarMount::kUpright;
  Vec3 camera_offset{0.15, 0.0, 0.25};  // m: the gimbal hangs under the nose
  Vec3 start;
  double start_yaw = 0;
};

struct SimulatorStats {
  std::uint64_t physics_steps = 0;
  std::uint64_t lidar_packets = 0;
  std::uint64_t imu_packets = 0;
};

class Simulator {
 public:
  Simulator(const World& world, SimulatorConfig config, platform::Clock& clock);

  platform::Status open();
  // Answers the LiDAR's control commands (the driver's bring-up happens before time runs).
  void serve_sensor_commands() { livox_.service_commands(); }

  // Advances physics and every sensor to simulated time t.
  void step_to(platform::Nanos t);

  // What the onboard stack connects to.
  CanBus& onboard_can() { return *can_.first; }
  SimFlightController& flight_controller() { return fc_; }

  const VehicleState& vehicle() const { return vehicle_.state(); }
  SimGimbalState gimbal() const { return gimbal_.state(); }
  const SimulatorStats& stats() const { return stats_; }
  const World& world() const { return world_; }

  // Camera pose (optical frame -> world) from the vehicle and gimbal state, and a render.
  SensorPose camera_pose() const;
  void render(const RenderRequest& what, RenderedImage& out) { camera_.render(world_, camera_pose(), what, out); }
  CameraIntrinsics camera_intrinsics() const { return camera_.intrinsics(); }

  // Fault scripting.
  void set_lidar_silent(bool silent) { lidar_silent_ = silent; }
  void send_malformed_lidar_burst(int count);
  socketcan::SocketpairCanBus& gimbal_side_can() { return *can_.second; }

 private:
  SensorPose lidar_pose() const;

  const World& world_;
  SimulatorConfig config_;
  VehicleSim vehicle_;
  LidarSim lidar_;
  LivoxEmulator livox_;
  std::pair<std::unique_ptr<socketcan::SocketpairCanBus>, std::unique_ptr<socketcan::SocketpairCanBus>> can_;
  SimRsdkGimbal gimbal_;
  CameraSim camera_;
  SimFlightController fc_;
  SimulatorStats stats_;
  platform::Nanos now_{0};
  platform::Nanos next_imu_{0};
  bool lidar_silent_ = false;
};

}  // namespace flyco::hal::sim
