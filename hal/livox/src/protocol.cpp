// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/livox/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "flyco/hal/byte_io.hpp"
#include "flyco/hal/checksums.hpp"

namespace flyco::hal::livox {

const char* describe(ParseError e) {
  switch (e) {
    case ParseError::kNone: return "ok";
    case ParseError::kTruncated: return "truncated";
    case ParseError::kBadSof: return "bad start-of-frame byte";
    case ParseError::kBadVersion: return "unsupported version";
    case ParseError::kBadLength: return "length field does not match the datagram";
    case ParseError::kHeaderCrc: return "header CRC-16 mismatch";
    case ParseError::kDataCrc: return "data CRC-32 mismatch";
    case ParseError::kBadPointCount: return "point count does not fit the packet";
    case ParseError::kUnknownDataType: return "unknown data type";
  }
  return "?";
}

std::size_t encode_command(std::span<std::uint8_t> out, std::uint32_t seq, CommandId id,
                           CommandType type, Sender sender, std::span<const std::uint8_t> data) {
  const std::size_t total = kCommandHeaderSize + data.size();
  if (total > kMaxCommandFrame || out.size() < total) return 0;
  std::uint8_t* p = out.data();
  p[0] = kCommandSof;
  p[1] = 0;  // version
  store_le<std::uint16_t>(p + 2, static_cast<std::uint16_t>(total));
  store_le<std::uint32_t>(p + 4, seq);
  store_le<std::uint16_t>(p + 8, static_cast<std::uint16_t>(id));
  p[10] = static_cast<std::uint8_t>(type);
  p[11] = static_cast<std::uint8_t>(sender);
  for (int i = 12; i < 18; ++i) p[i] = 0;
  store_le<std::uint16_t>(p + 18, crc16_livox({p, 18}));
  // The data CRC of an empty body is 0, not the CRC of zero bytes (protocol doc section 2).
  store_le<std::uint32_t>(p + 20, data.empty() ? 0U : crc32_livox(data));
  for (std::size_t i = 0; i < data.size(); ++i) p[kCommandHeaderSize + i] = data[i];
  return total;
}

ParseError decode_command(std::span<const std::uint8_t> in, CommandFrame& out) {
  if (in.size() < kCommandHeaderSize) return ParseError::kTruncated;
  const std::uint8_t* p = in.data();
  if (p[0] != kCommandSof) return ParseError::kBadSof;
  if (p[1] != 0) return ParseError::kBadVersion;
  const auto length = load_le<std::uint16_t>(p + 2);
  if (length < kCommandHeaderSize || length > kMaxCommandFrame) return ParseError::kBadLength;
  if (length > in.size()) return ParseError::kTruncated;
  if (length != in.size()) return ParseError::kBadLength;
  if (load_le<std::uint16_t>(p + 18) != crc16_livox({p, 18})) return ParseError::kHeaderCrc;
  const auto data = in.subspan(kCommandHeaderSize);
  const std::uint32_t want = data.empty() ? 0U : crc32_livox(data);
  if (load_le<std::uint32_t>(p + 20) != want) return ParseError::kDataCrc;
  out.seq = load_le<std::uint32_t>(p + 4);
  out.cmd_id = static_cast<CommandId>(load_le<std::uint16_t>(p + 8));
  out.type = static_cast<CommandType>(p[10]);
  out.sender = static_cast<Sender>(p[11]);
  out.data = data;
  return ParseError::kNone;
}

ParamSetBuilder& ParamSetBuilder::add(std::uint16_t k, std::span<const std::uint8_t> value) {
  if (!ok_ || size_ + 4 + value.size() > buf_.size()) {
    ok_ = false;
    return *this;
  }
  ByteWriter w{std::span<std::uint8_t>(buf_).subspan(size_)};
  w.put(k).put(static_cast<std::uint16_t>(value.size())).bytes(value);
  size_ += w.size();
  ++key_count_;
  store_le<std::uint16_t>(buf_.data(), key_count_);
  return *this;
}

ParamSetBuilder& ParamSetBuilder::add_u8(std::uint16_t k, std::uint8_t value) {
  const std::uint8_t v[1] = {value};
  return add(k, v);
}

ParamSetBuilder& ParamSetBuilder::add_host_config(std::uint16_t k, std::array<std::uint8_t, 4> host_ip,
                                                  std::uint16_t host_port, std::uint16_t lidar_port) {
  std::uint8_t v[8];
  for (int i = 0; i < 4; ++i) v[i] = host_ip[static_cast<std::size_t>(i)];
  store_le<std::uint16_t>(v + 4, host_port);
  store_le<std::uint16_t>(v + 6, lidar_port);
  return add(k, v);
}

std::span<const std::uint8_t> ParamSetBuilder::data() const { return {buf_.data(), size_}; }

bool decode_discovery_reply(std::span<const std::uint8_t> data, DiscoveryReply& out) {
  if (data.size() < 24) return false;
  out.ret = data[0];
  out.device_type = data[1];
  for (std::size_t i = 0; i < 16; ++i) out.serial[i] = static_cast<char>(data[2 + i]);
  out.serial[16] = '\0';
  for (std::size_t i = 0; i < 4; ++i) out.ip[i] = data[18 + i];
  out.command_port = load_le<std::uint16_t>(data.data() + 22);
  return true;
}

std::size_t encode_discovery_reply(std::span<std::uint8_t> out, const DiscoveryReply& r) {
  if (out.size() < 24) return 0;
  out[0] = r.ret;
  out[1] = r.device_type;
  for (std::size_t i = 0; i < 16; ++i) out[2 + i] = static_cast<std::uint8_t>(r.serial[i]);
  for (std::size_t i = 0; i < 4; ++i) out[18 + i] = r.ip[i];
  store_le<std::uint16_t>(out.data() + 22, r.command_port);
  return 24;
}

std::size_t point_record_size(DataType t) {
  switch (t) {
    case DataType::kImu: return 24;
    case DataType::kCartesianHigh: return 14;
    case DataType::kCartesianLow: return 8;
    case DataType::kSpherical: return 10;
  }
  return 0;
}

ParseError decode_packet(std::span<const std::uint8_t> in, PacketHeader& h,
                         std::span<const std::uint8_t>& payload) {
  if (in.size() < kPacketHeaderSize) return ParseError::kTruncated;
  const std::uint8_t* p = in.data();
  h.version = p[0];
  if (h.version != 0) return ParseError::kBadVersion;
  h.length = load_le<std::uint16_t>(p + 1);
  if (h.length < kPacketHeaderSize) return ParseError::kBadLength;
  if (h.length > in.size()) return ParseError::kTruncated;
  if (h.length != in.size()) return ParseError::kBadLength;
  h.time_interval = load_le<std::uint16_t>(p + 3);
  h.dot_num = load_le<std::uint16_t>(p + 5);
  h.udp_cnt = load_le<std::uint16_t>(p + 7);
  h.frame_cnt = p[9];
  h.data_type = static_cast<DataType>(p[10]);
  h.time_type = static_cast<TimeType>(p[11]);
  h.crc32 = load_le<std::uint32_t>(p + 24);
  h.timestamp_ns = load_le<std::uint64_t>(p + 28);
  const std::size_t record = point_record_size(h.data_type);
  if (record == 0) return ParseError::kUnknownDataType;
  // The CRC covers the time stamp and the data (bytes 28 .. length-1).
  if (crc32_livox(in.subspan(28)) != h.crc32) return ParseError::kDataCrc;
  const std::size_t body = in.size() - kPacketHeaderSize;
  // IMU packets carry one record; the count field is not documented for them (accept >= 1).
  const std::size_t expected_points = h.data_type == DataType::kImu ? 1 : h.dot_num;
  if (h.dot_num == 0 || expected_points * record != body) return ParseError::kBadPointCount;
  if (h.data_type != DataType::kImu && h.dot_num > kPointsPerPacket) return ParseError::kBadPointCount;
  payload = in.subspan(kPacketHeaderSize);
  return ParseError::kNone;
}

std::size_t decode_points(const PacketHeader& h, std::span<const std::uint8_t> payload,
                          std::span<LidarPoint> out) {
  const std::size_t record = point_record_size(h.data_type);
  if (record == 0 || h.data_type == DataType::kImu) return 0;
  const std::size_t n = std::min<std::size_t>({h.dot_num, payload.size() / record, out.size()});
  // Points are equally spaced over the packet's time interval (livox_ros_driver2 does the same).
  const double step_ns = h.dot_num > 1 ? h.time_interval * 100.0 / double(h.dot_num - 1) : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* r = payload.data() + i * record;
    LidarPoint& pt = out[i];
    switch (h.data_type) {
      case DataType::kCartesianHigh:
        pt.x = float(load_le<std::int32_t>(r)) * 1e-3F;
        pt.y = float(load_le<std::int32_t>(r + 4)) * 1e-3F;
        pt.z = float(load_le<std::int32_t>(r + 8)) * 1e-3F;
        pt.reflectivity = r[12];
        pt.tag = r[13];
        break;
      case DataType::kCartesianLow:
        pt.x = float(load_le<std::int16_t>(r)) * 1e-2F;
        pt.y = float(load_le<std::int16_t>(r + 2)) * 1e-2F;
        pt.z = float(load_le<std::int16_t>(r + 4)) * 1e-2F;
        pt.reflectivity = r[6];
        pt.tag = r[7];
        break;
      case DataType::kSpherical: {
        const double depth = load_le<std::uint32_t>(r) * 1e-3;
        const double theta = load_le<std::uint16_t>(r + 4) * 0.01 * M_PI / 180.0;  // zenith
        const double phi = load_le<std::uint16_t>(r + 6) * 0.01 * M_PI / 180.0;    // azimuth
        pt.x = float(depth * std::sin(theta) * std::cos(phi));
        pt.y = float(depth * std::sin(theta) * std::sin(phi));
        pt.z = float(depth * std::cos(theta));
        pt.reflectivity = r[8];
        pt.tag = r[9];
        break;
      }
      case DataType::kImu: break;
    }
    pt.t_offset_ns = static_cast<std::uint32_t>(std::lround(step_ns * double(i)));
  }
  return n;
}

ImuRecord decode_imu(std::span<const std::uint8_t> payload) {
  ImuRecord r;
  if (payload.size() < 24) return r;
  for (int i = 0; i < 3; ++i) r.gyro[i] = load_le<float>(payload.data() + 4 * i);
  for (int i = 0; i < 3; ++i) r.accel[i] = load_le<float>(payload.data() + 12 + 4 * i);
  return r;
}

namespace {

// Fills the header fields and the CRC once the body is in place.
std::size_t finish_packet(std::span<std::uint8_t> out, const PacketHeader& h, std::size_t total) {
  std::uint8_t* p = out.data();
  p[0] = 0;
  store_le<std::uint16_t>(p + 1, static_cast<std::uint16_t>(total));
  store_le<std::uint16_t>(p + 3, h.time_interval);
  store_le<std::uint16_t>(p + 5, h.dot_num);
  store_le<std::uint16_t>(p + 7, h.udp_cnt);
  p[9] = h.frame_cnt;
  p[10] = static_cast<std::uint8_t>(h.data_type);
  p[11] = static_cast<std::uint8_t>(h.time_type);
  for (int i = 12; i < 24; ++i) p[i] = 0;
  store_le<std::uint64_t>(p + 28, h.timestamp_ns);
  store_le<std::uint32_t>(p + 24, crc32_livox(out.subspan(28, total - 28)));
  return total;
}

template <class T>
T saturate(double v) {
  constexpr double lo = double(std::numeric_limits<T>::min());
  constexpr double hi = double(std::numeric_limits<T>::max());
  return static_cast<T>(std::lround(std::clamp(v, lo, hi)));
}

}  // namespace

std::size_t encode_point_packet(std::span<std::uint8_t> out, PacketHeader h,
                                std::span<const LidarPoint> points) {
  const std::size_t record = point_record_size(h.data_type);
  if (record == 0 || h.data_type == DataType::kImu || points.empty() ||
      points.size() > kPointsPerPacket)
    return 0;
  const std::size_t total = kPacketHeaderSize + points.size() * record;
  if (out.size() < total) return 0;
  h.dot_num = static_cast<std::uint16_t>(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::uint8_t* r = out.data() + kPacketHeaderSize + i * record;
    const LidarPoint& pt = points[i];
    switch (h.data_type) {
      case DataType::kCartesianHigh:
        store_le(r, saturate<std::int32_t>(pt.x * 1e3));
        store_le(r + 4, saturate<std::int32_t>(pt.y * 1e3));
        store_le(r + 8, saturate<std::int32_t>(pt.z * 1e3));
        r[12] = pt.reflectivity;
        r[13] = pt.tag;
        break;
      case DataType::kCartesianLow:
        store_le(r, saturate<std::int16_t>(pt.x * 1e2));
        store_le(r + 2, saturate<std::int16_t>(pt.y * 1e2));
        store_le(r + 4, saturate<std::int16_t>(pt.z * 1e2));
        r[6] = pt.reflectivity;
        r[7] = pt.tag;
        break;
      case DataType::kSpherical: {
        const double x = pt.x, y = pt.y, z = pt.z;
        const double depth = std::sqrt(x * x + y * y + z * z);
        const double theta = depth > 0 ? std::acos(std::clamp(z / depth, -1.0, 1.0)) : 0.0;
        double phi = std::atan2(y, x);
        if (phi < 0) phi += 2 * M_PI;
        store_le(r, saturate<std::uint32_t>(depth * 1e3));
        store_le(r + 4, saturate<std::uint16_t>(theta * 180.0 / M_PI * 100.0));
        store_le(r + 6, saturate<std::uint16_t>(phi * 180.0 / M_PI * 100.0));
        r[8] = pt.reflectivity;
        r[9] = pt.tag;
        break;
      }
      case DataType::kImu: break;
    }
  }
  return finish_packet(out, h, total);
}

std::size_t encode_imu_packet(std::span<std::uint8_t> out, PacketHeader h, const ImuRecord& imu) {
  const std::size_t total = kPacketHeaderSize + 24;
  if (out.size() < total) return 0;
  h.data_type = DataType::kImu;
  h.dot_num = 1;
  std::uint8_t* r = out.data() + kPacketHeaderSize;
  for (int i = 0; i < 3; ++i) store_le(r + 4 * i, imu.gyro[i]);
  for (int i = 0; i < 3; ++i) store_le(r + 12 + 4 * i, imu.accel[i]);
  return finish_packet(out, h, total);
}

}  // namespace flyco::hal::livox
