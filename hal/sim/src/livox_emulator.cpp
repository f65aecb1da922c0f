// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/sim/livox_emulator.hpp"

#include "flyco/hal/byte_io.hpp"

namespace flyco::hal::sim {

using namespace livox;

platform::Status LivoxEmulator::open() {
  const auto& p = config_.ports;
  if (auto s = discovery_socket_.open({config_.ip, p.lidar_discovery}, 0, true); !s) return s;
  if (auto s = command_socket_.open({config_.ip, p.lidar_command}); !s) return s;
  if (auto s = point_socket_.open({config_.ip, p.lidar_point}); !s) return s;
  if (auto s = imu_socket_.open({config_.ip, p.lidar_imu}); !s) return s;
  return platform::Status::ok();
}

void LivoxEmulator::close() {
  discovery_socket_.close();
  command_socket_.close();
  point_socket_.close();
  imu_socket_.close();
  sampling_ = false;
}

void LivoxEmulator::service_commands() {
  for (UdpSocket* s : {&discovery_socket_, &command_socket_}) {
    for (;;) {
      Ipv4Endpoint from;
      const long n = s->receive(rx_, &from);
      if (n <= 0) break;
      CommandFrame request;
      if (static_cast<std::size_t>(n) > rx_.size() ||
          decode_command({rx_.data(), static_cast<std::size_t>(n)}, request) != ParseError::kNone ||
          request.type != CommandType::kRequest) {
        ++stats_.bad_commands;
        continue;
      }
      ++stats_.commands;
      answer(request, from, *s);
    }
  }
}

void LivoxEmulator::apply_param(const KeyValue& kv) {
  auto host = [&](Ipv4Endpoint& e) {
    if (kv.value.size() != 8) return;
    for (std::size_t i = 0; i < 4; ++i) e.ip[i] = kv.value[i];
    e.port = load_le<std::uint16_t>(kv.value.data() + 4);
  };
  switch (kv.key) {
    case key::kPointHostConfig: host(point_host_); break;
    case key::kImuHostConfig: host(imu_host_); break;
    case key::kPclDataType:
      if (kv.value.size() == 1) format_ = static_cast<DataType>(kv.value[0]);
      break;
    case key::kImuDataEnable:
      if (kv.value.size() == 1) imu_enabled_ = kv.value[0] != 0;
      break;
    case key::kWorkTargetMode:
      if (kv.value.size() == 1) sampling_ = kv.value[0] == static_cast<std::uint8_t>(WorkMode::kSampling);
      break;
    default: break;
  }
}

void LivoxEmulator::answer(const CommandFrame& request, const Ipv4Endpoint& from, UdpSocket& via) {
  std::array<std::uint8_t, 64> data{};
  std::size_t len = 0;
  switch (request.cmd_id) {
    case CommandId::kDiscovery: {
      DiscoveryReply r;
      r.device_type = kDeviceTypeMid360;
      r.serial = config_.serial;
      r.ip = config_.ip;
      r.command_port = config_.ports.lidar_command;
      len = encode_discovery_reply(data, r);
      break;
    }
    case CommandId::kParamSet: {
      const bool ok = for_each_key_value(request.data, [&](const KeyValue& kv) { apply_param(kv); });
      data[0] = ok ? 0x00 : 0x23;  // 0x23: bad length
      len = 3;                     // ret, u16 error key
      break;
    }
    default:
      data[0] = 0x01;  // failure: a command this emulator does not implement
      len = 1;
      break;
  }
  const std::size_t n = encode_command(tx_, request.seq, request.cmd_id, CommandType::kAck,
                                       Sender::kLidar, {data.data(), len});
  via.send_to(from, {tx_.data(), n});
}

bool LivoxEmulator::emit(std::span<std::uint8_t> packet) {
  std::size_t size = packet.size();
  if (corrupt_ > 0) {
    --corrupt_;
    packet[size / 2] ^= 0x5A;  // the CRC no longer matches
  }
  if (truncate_ > 0) {
    --truncate_;
    size = size / 3;
  }
  return point_socket_.send_to(point_host_, packet.first(size));
}

bool LivoxEmulator::send_points(std::span<const LidarPoint> points, std::uint64_t t_first_ns,
                                std::uint64_t span_ns) {
  if (!sampling_ || point_host_.port == 0) return false;
  PacketHeader h;
  h.data_type = format_;
  h.time_type = TimeType::kNoSync;
  h.udp_cnt = udp_cnt_++;
  h.time_interval = static_cast<std::uint16_t>(std::min<std::uint64_t>(span_ns / 100, 0xFFFF));
  h.timestamp_ns = t_first_ns;
  const std::size_t n = encode_point_packet(packet_, h, points);
  if (n == 0) return false;
  ++stats_.point_packets;
  return emit({packet_.data(), n});
}

bool LivoxEmulator::send_imu(const ImuRecord& imu, std::uint64_t t_ns) {
  if (!sampling_ || !imu_enabled_ || imu_host_.port == 0) return false;
  PacketHeader h;
  h.timestamp_ns = t_ns;
  const std::size_t n = encode_imu_packet(packet_, h, imu);
  if (n == 0) return false;
  ++stats_.imu_packets;
  return imu_socket_.send_to(imu_host_, {packet_.data(), n});
}

void LivoxEmulator::send_garbage(std::span<const std::uint8_t> bytes) {
  point_socket_.send_to(point_host_, bytes);
}

}  // namespace flyco::hal::sim
