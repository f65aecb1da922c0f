// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/livox/mid360_driver.hpp"

#include <cstring>

namespace flyco::hal::livox {
namespace {

constexpr double kStandardGravity = 9.80665;  // m/s^2 per g (the IMU reports g)
// The point stream at the Mid-360's full 200,000 points/s: 2083 datagrams/s of kMaxPacketSize.
constexpr int kFullRateBytesPerMs = int(200'000 / kPointsPerPacket * kMaxPacketSize / 1000);

}  // namespace

Mid360Driver::Mid360Driver(platform::Clock& clock, Mid360Config config)
    : clock_(clock),
      config_(config),
      packets_(std::make_unique<platform::SpscRing<LidarPacket, 256>>()),
      imu_(std::make_unique<platform::SpscRing<ImuSample, 512>>()) {}

Mid360Driver::~Mid360Driver() { stop(); }

platform::Status Mid360Driver::exchange(CommandId id, std::span<const std::uint8_t> data,
                                        std::array<std::uint8_t, kMaxCommandFrame>& reply_buf,
                                        CommandFrame& reply, UdpSocket& via, Ipv4Endpoint to) {
  std::array<std::uint8_t, kMaxCommandFrame> frame{};
  const std::uint32_t seq = next_seq_++;
  const std::size_t n = encode_command(frame, seq, id, CommandType::kRequest, Sender::kHost, data);
  if (n == 0) return platform::Status::error("livox: command too large to encode");
  for (int attempt = 0; attempt < config_.command_attempts; ++attempt) {
    if (!via.send_to(to, {frame.data(), n}))
      return platform::Status::error("livox: cannot send command to " + to.to_string());
    const platform::Nanos give_up = clock_.now() + config_.command_timeout;
    for (platform::Nanos now = clock_.now(); now < give_up; now = clock_.now()) {
      const UdpSocket* one[] = {&via};
      if (wait_readable(one, give_up - now) == 0) break;
      const long got = via.receive(reply_buf);
      if (got <= 0 || static_cast<std::size_t>(got) > reply_buf.size()) continue;
      if (decode_command({reply_buf.data(), static_cast<std::size_t>(got)}, reply) != ParseError::kNone)
        continue;
      // Only the answer to this request counts; the SDK keeps only seq's low 16 bits.
      if (reply.type == CommandType::kAck && reply.cmd_id == id && (reply.seq & 0xFFFF) == (seq & 0xFFFF))
        return platform::Status::ok();
    }
  }
  return platform::Status::error("livox: no answer from " + to.to_string() + " to command 0x" +
                                 [&] {
                                   char b[8];
                                   std::snprintf(b, sizeof b, "%04x", static_cast<unsigned>(id));
                                   return std::string(b);
                                 }() +
                                 " after " + std::to_string(config_.command_attempts) + " attempts");
}

platform::Status Mid360Driver::start() {
  const auto& p = config_.ports;
  const std::array<std::uint8_t, 4> any{0, 0, 0, 0};
  if (auto s = discovery_socket_.open({any, config_.host_discovery_port}, 0, true); !s) return s;
  if (auto s = command_socket_.open({any, p.host_command}); !s) return s;
  if (auto s = point_socket_.open({any, p.host_point}, config_.receive_buffer_bytes); !s) return s;
  if (const int granted = point_socket_.receive_buffer_bytes(); granted < config_.receive_buffer_bytes)
    FLYCO_LOG_WARN("livox",
                   "point socket got %d of the %d bytes of receive buffer asked for: a stall of the "
                   "driver thread longer than about %d ms drops points (raise net.core.rmem_max or "
                   "run with CAP_NET_ADMIN)",
                   granted, config_.receive_buffer_bytes, granted / kFullRateBytesPerMs);
  if (auto s = imu_socket_.open({any, p.host_imu}, 1 << 18); !s) return s;

  std::array<std::uint8_t, kMaxCommandFrame> reply_buf{};
  CommandFrame reply;
  if (auto s = exchange(CommandId::kDiscovery, {}, reply_buf, reply, discovery_socket_,
                        {config_.lidar_ip, p.lidar_discovery});
      !s)
    return platform::Status::error(s.message() + " (discovery: is the Mid-360 powered and on this subnet?)");
  DiscoveryReply found;
  if (!decode_discovery_reply(reply.data, found) || found.ret != 0)
    return platform::Status::error("livox: malformed or failed discovery reply");
  if (found.device_type != kDeviceTypeMid360)
    return platform::Status::error("livox: device type " + std::to_string(found.device_type) +
                                   " is not a Mid-360 (9)");
  serial_ = found.serial;

  ParamSetBuilder params;
  params.add_host_config(key::kPointHostConfig, config_.host_ip, p.host_point, p.lidar_point)
      .add_host_config(key::kImuHostConfig, config_.host_ip, p.host_imu, p.lidar_imu)
      .add_host_config(key::kPushHostConfig, config_.host_ip, p.host_push, p.lidar_push)
      .add_u8(key::kPclDataType, static_cast<std::uint8_t>(config_.point_format))
      .add_u8(key::kPatternMode, 0)  // non-repetitive: the only pattern the Mid-360 supports
      .add_u8(key::kImuDataEnable, config_.enable_imu ? 1 : 0)
      .add_u8(key::kWorkTargetMode, static_cast<std::uint8_t>(WorkMode::kSampling));
  if (auto s = exchange(CommandId::kParamSet, params.data(), reply_buf, reply, command_socket_,
                        {config_.lidar_ip, p.lidar_command});
      !s)
    return s;
  if (reply.data.empty() || reply.data[0] != 0) {
    const unsigned code = reply.data.empty() ? 0xFFU : reply.data[0];
    const unsigned bad_key = reply.data.size() >= 3 ? unsigned(reply.data[1] | (reply.data[2] << 8)) : 0U;
    return platform::Status::error("livox: configuration refused, return code " + std::to_string(code) +
                                   " at key " + std::to_string(bad_key));
  }
  FLYCO_LOG_INFO("livox", "Mid-360 %s configured, sampling", serial_.data());
  return platform::Status::ok();
}

void Mid360Driver::stop() {
  if (command_socket_.is_open()) {
    ParamSetBuilder idle;
    idle.add_u8(key::kWorkTargetMode, static_cast<std::uint8_t>(WorkMode::kIdle));
    std::array<std::uint8_t, kMaxCommandFrame> frame{};
    const std::size_t n = encode_command(frame, next_seq_++, CommandId::kParamSet,
                                         CommandType::kRequest, Sender::kHost, idle.data());
    command_socket_.send_to({config_.lidar_ip, config_.ports.lidar_command}, {frame.data(), n});
  }
  command_socket_.close();
  discovery_socket_.close();
  point_socket_.close();
  imu_socket_.close();
}

void Mid360Driver::reject(ParseError why, platform::Nanos now) {
  if (why == ParseError::kDataCrc) {
    ++counters_.crc_errors;
  } else if (why == ParseError::kUnknownDataType) {
    ++counters_.unknown;
  } else {
    ++counters_.malformed;
  }
  std::uint64_t suppressed = 0;
  if (reject_log_.allow(now, suppressed)) {
    FLYCO_LOG_WARN("livox", "dropped a datagram: %s (%llu more dropped since the last report)",
                   describe(why), static_cast<unsigned long long>(suppressed));
  }
  publish_counters();
}

void Mid360Driver::handle_datagram(std::span<const std::uint8_t> bytes, platform::Nanos arrival) {
  PacketHeader h;
  std::span<const std::uint8_t> payload;
  if (const ParseError e = decode_packet(bytes, h, payload); e != ParseError::kNone) {
    reject(e, arrival);
    return;
  }
  const std::uint64_t last_sample_ns = h.timestamp_ns + std::uint64_t{h.time_interval} * 100U;
  time_map_.observe(last_sample_ns, arrival);
  if (h.data_type == DataType::kImu) {
    const ImuRecord r = decode_imu(payload);
    ImuSample s;
    s.sensor_time_ns = h.timestamp_ns;
    s.t_sample = time_map_.to_stack(h.timestamp_ns);
    s.gyro = {r.gyro[0], r.gyro[1], r.gyro[2]};
    s.accel = {r.accel[0] * kStandardGravity, r.accel[1] * kStandardGravity,
               r.accel[2] * kStandardGravity};
    ++imu_counters_.samples;
    if (!imu_->try_push(s)) ++imu_counters_.ring_full;
    publish_counters();
    return;
  }
  tracker_.observe(h.udp_cnt, h.frame_cnt);
  decoded_.count = static_cast<std::uint16_t>(decode_points(h, payload, decoded_.points));
  decoded_.sensor_time_ns = h.timestamp_ns;
  decoded_.t_sample = time_map_.to_stack(h.timestamp_ns);
  decoded_.t_pub = arrival;
  decoded_.sequence = packet_sequence_++;
  ++counters_.packets;
  counters_.points += decoded_.count;
  counters_.lost = tracker_.lost();
  counters_.reordered = tracker_.reordered();
  counters_.duplicated = tracker_.duplicated();
  if (!packets_->try_push(decoded_)) ++counters_.ring_full;
  publish_counters();
}

void Mid360Driver::publish_counters() {
  published_counters_.publish(counters_);
  published_imu_counters_.publish(imu_counters_);
}

bool Mid360Driver::service(platform::Nanos timeout) {
  if (!point_socket_.is_open()) return false;
  const UdpSocket* sockets[] = {&point_socket_, &imu_socket_};
  if (wait_readable(sockets, timeout) != 0) {
    for (UdpSocket* s : {&point_socket_, &imu_socket_}) {
      for (;;) {
        const long n = s->receive(rx_buf_);
        if (n == 0) break;
        if (n < 0) return false;
        const platform::Nanos now = clock_.now();
        if (static_cast<std::size_t>(n) > rx_buf_.size()) {
          reject(ParseError::kBadLength, now);  // oversized datagram, cut by the kernel
          continue;
        }
        handle_datagram({rx_buf_.data(), static_cast<std::size_t>(n)}, now);
      }
    }
  }
  return true;
}

bool Mid360Driver::read_packet(LidarPacket& out) { return packets_->try_pop(out); }
bool Mid360Driver::read_imu(ImuSample& out) { return imu_->try_pop(out); }

LidarCounters Mid360Driver::counters() const {
  return published_counters_.latest();
}

ImuCounters Mid360Driver::imu_counters() const {
  return published_imu_counters_.latest();
}

}  // namespace flyco::hal::livox
