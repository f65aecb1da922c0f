// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulated Mid-360's network side: it answers discovery and parameter commands like the
// real sensor and emits point and IMU packets in the real wire format to the host addresses the
// driver configured, so the real driver is exercised end to end over UDP. Faults can be injected
// (skipped counters = loss, flipped bytes = corruption, truncation, garbage, silence).
//
// Not thread-safe: one thread (the simulator's, or a test's) calls everything.
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "flyco/hal/livox/protocol.hpp"
#include "flyco/hal/udp_socket.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::hal::sim {

struct LivoxEmulatorConfig {
  std::array<std::uint8_t, 4> ip{127, 0, 0, 1};  // the sensor's address (it binds here)
  livox::Ports ports;                            // lidar_* ports are bound here
  std::array<char, 17> serial{"FLYCOSIM0000001"};
};

struct LivoxEmulatorStats {
  std::uint64_t point_packets = 0;
  std::uint64_t imu_packets = 0;
  std::uint64_t commands = 0;
  std::uint64_t bad_commands = 0;
};

class LivoxEmulator {
 public:
  explicit LivoxEmulator(LivoxEmulatorConfig config) : config_(config) {}

  platform::Status open();
  void close();

  // Answers every pending command. Non-blocking.
  void service_commands();

  bool sampling() const { return sampling_; }
  livox::DataType point_format() const { return format_; }

  // Sends one point packet with up to 96 points; `t_first_ns` is the first point's sensor time,
  // `span_ns` the time to the last point. No-op (false) unless the driver switched sampling on.
  bool send_points(std::span<const LidarPoint> points, std::uint64_t t_first_ns, std::uint64_t span_ns);
  bool send_imu(const livox::ImuRecord& imu, std::uint64_t t_ns);

  // Fault injection, each applying to the next point packets.
  void skip_counters(std::uint16_t n) { udp_cnt_ = static_cast<std::uint16_t>(udp_cnt_ + n); }
  void corrupt_next(int n) { corrupt_ = n; }
  void truncate_next(int n) { truncate_ = n; }
  void send_garbage(std::span<const std::uint8_t> bytes);  // raw datagram to the point port

  const LivoxEmulatorStats& stats() const { return stats_; }

 private:
  void answer(const livox::CommandFrame& request, const Ipv4Endpoint& from, UdpSocket& via);
  void apply_param(const livox::KeyValue& kv);
  bool emit(std::span<std::uint8_t> packet);

  LivoxEmulatorConfig config_;
  UdpSocket discovery_socket_, command_socket_, point_socket_, imu_socket_;
  Ipv4Endpoint point_host_, imu_host_;
  bool sampling_ = false;
  livox::DataType format_ = livox::DataType::kCartesianHigh;
  bool imu_enabled_ = true;
  std::uint16_t udp_cnt_ = 0;
  int corrupt_ = 0;
  int truncate_ = 0;
  LivoxEmulatorStats stats_;
  std::array<std::uint8_t, livox::kMaxCommandFrame> rx_{};
  std::array<std::uint8_t, livox::kMaxCommandFrame> tx_{};
  std::array<std::uint8_t, livox::kMaxPacketSize> packet_{};
};

}  // namespace flyco::hal::sim
