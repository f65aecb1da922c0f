// SPDX-License-Identifier: Apache-2.0
#pragma once
// Livox Mid-360 driver over UDP, speaking the SDK2 protocol directly (no vendor SDK): discovery,
// configuration (host addresses for point, IMU and push data; point format; sampling on),
// decoding of point and IMU packets, loss/reorder/duplicate accounting from the packet counter,
// and sensor-to-stack time mapping. Malformed, truncated, corrupted or unknown datagrams are
// counted and dropped, with one rate-limited log line per reason.
#include <array>
#include <atomic>
#include <memory>

#include "flyco/hal/imu.hpp"
#include "flyco/hal/lidar.hpp"
#include "flyco/hal/livox/packet_tracking.hpp"
#include "flyco/hal/livox/protocol.hpp"
#include "flyco/hal/udp_socket.hpp"
#include "flyco/platform/latest_value.hpp"
#include "flyco/platform/log.hpp"
#include "flyco/platform/spsc_ring.hpp"

namespace flyco::hal::livox {

struct Mid360Config {
  std::array<std::uint8_t, 4> lidar_ip{192, 168, 1, 12};
  std::array<std::uint8_t, 4> host_ip{192, 168, 1, 5};
  Ports ports;
  std::uint16_t host_discovery_port = 56001;  // where discovery answers arrive (SDK2's choice)
  DataType point_format = DataType::kCartesianHigh;
  bool enable_imu = true;
  platform::Nanos command_timeout = std::chrono::milliseconds(200);  // per attempt
  int command_attempts = 5;
  int receive_buffer_bytes = 4 << 20;  // ~1.4 s of point data at full rate
};

struct ImuCounters {
  std::uint64_t samples = 0;
  std::uint64_t ring_full = 0;
};

class Mid360Driver final : public Lidar, public Imu {
 public:
  Mid360Driver(platform::Clock& clock, Mid360Config config);
  ~Mid360Driver() override;

  // Binds the host ports, discovers the sensor at config.lidar_ip, configures it and switches
  // it to sampling. Blocks up to command_timeout x command_attempts per command.
  platform::Status start() override;
  // Asks the sensor to go idle (best effort) and closes the sockets.
  void stop() override;
  bool service(platform::Nanos timeout) override;
  bool read_packet(LidarPacket& out) override;
  bool read_imu(ImuSample& out) override;
  LidarCounters counters() const override;
  ImuCounters imu_counters() const;

  // The serial number the sensor reported during discovery.
  const std::array<char, 17>& serial() const { return serial_; }

  // Decodes one datagram as if it had arrived on the point or IMU port and publishes the
  // counters (the fuzzer and tests call it directly; service() calls it for every datagram).
  void handle_datagram(std::span<const std::uint8_t> bytes, platform::Nanos arrival);

 private:
  platform::Status exchange(CommandId id, std::span<const std::uint8_t> data,
                            std::array<std::uint8_t, kMaxCommandFrame>& reply_buf,
                            CommandFrame& reply, UdpSocket& via, Ipv4Endpoint to);
  void reject(ParseError why, platform::Nanos now);
  void publish_counters();

  platform::Clock& clock_;
  Mid360Config config_;
  UdpSocket command_socket_, discovery_socket_, point_socket_, imu_socket_;
  std::uint32_t next_seq_ = 1;
  std::array<char, 17> serial_{};

  // Driver thread state.
  UdpCounterTracker tracker_;
  SensorTimeMapper time_map_;
  LidarCounters counters_;
  ImuCounters imu_counters_;
  std::uint32_t packet_sequence_ = 0;
  platform::LogThrottle reject_log_{std::chrono::seconds(1)};
  std::array<std::uint8_t, 2048> rx_buf_{};
  LidarPacket decoded_;

  // Hand-over to consumers and observers.
  std::unique_ptr<platform::SpscRing<LidarPacket, 256>> packets_;
  std::unique_ptr<platform::SpscRing<ImuSample, 512>> imu_;
  platform::LatestValue<LidarCounters> published_counters_;
  platform::LatestValue<ImuCounters> published_imu_counters_;
};

}  // namespace flyco::hal::livox
