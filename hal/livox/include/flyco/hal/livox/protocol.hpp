// SPDX-License-Identifier: Apache-2.0
#pragma once
// Livox SDK2 wire format for the Mid-360, written from the documented layout
// (../shared/reference/hal-protocols.md section 1; Livox's Mid-360 Ethernet protocol v1.4):
// the 24-byte control frame on the command port and the 36-byte-header point and IMU packets.
// Pure functions, no allocation: the driver and the simulated sensor share them, and the fuzzer
// (tests/fuzz/fuzz_livox.cpp) runs the decoders on arbitrary bytes.
#include <array>
#include <cstdint>
#include <span>

#include "flyco/hal/lidar.hpp"

namespace flyco::hal::livox {

// Default ports (SDK2 define.h): the LiDAR's, and the host's that FlyCo binds.
struct Ports {
  std::uint16_t lidar_discovery = 56000;
  std::uint16_t lidar_command = 56100;
  std::uint16_t lidar_push = 56200;
  std::uint16_t lidar_point = 56300;
  std::uint16_t lidar_imu = 56400;
  std::uint16_t host_command = 56101;
  std::uint16_t host_push = 56201;
  std::uint16_t host_point = 56301;
  std::uint16_t host_imu = 56401;
};

// All ports in one block of ten from `base`, for simulated sensors on loopback (several runs on
// one machine each take their own block). The host's discovery port is base + 9.
constexpr Ports consecutive_ports(std::uint16_t base) {
  Ports p;
  p.lidar_discovery = base;
  p.lidar_command = static_cast<std::uint16_t>(base + 1);
  p.lidar_push = static_cast<std::uint16_t>(base + 2);
  p.lidar_point = static_cast<std::uint16_t>(base + 3);
  p.lidar_imu = static_cast<std::uint16_t>(base + 4);
  p.host_command = static_cast<std::uint16_t>(base + 5);
  p.host_push = static_cast<std::uint16_t>(base + 6);
  p.host_point = static_cast<std::uint16_t>(base + 7);
  p.host_imu = static_cast<std::uint16_t>(base + 8);
  return p;
}

inline constexpr std::size_t kCommandHeaderSize = 24;
inline constexpr std::size_t kMaxCommandFrame = 1400;
inline constexpr std::size_t kPacketHeaderSize = 36;
inline constexpr std::size_t kPointsPerPacket = 96;
inline constexpr std::size_t kMaxPacketSize = kPacketHeaderSize + kPointsPerPacket * 14;  // 1380
inline constexpr std::uint8_t kCommandSof = 0xAA;
inline constexpr std::uint8_t kDeviceTypeMid360 = 9;

enum class CommandId : std::uint16_t {
  kDiscovery = 0x0000,
  kParamSet = 0x0100,
  kParamQuery = 0x0101,
  kStatePush = 0x0102,
  kReboot = 0x0200,
};
enum class CommandType : std::uint8_t { kRequest = 0x00, kAck = 0x01 };
enum class Sender : std::uint8_t { kHost = 0x00, kLidar = 0x01 };

enum class DataType : std::uint8_t { kImu = 0, kCartesianHigh = 1, kCartesianLow = 2, kSpherical = 3 };
enum class TimeType : std::uint8_t { kNoSync = 0, kPtp = 1, kGps = 2 };

// Parameter keys FlyCo sets (protocol doc section 4).
namespace key {
inline constexpr std::uint16_t kPclDataType = 0x0000;
inline constexpr std::uint16_t kPatternMode = 0x0001;
inline constexpr std::uint16_t kPushHostConfig = 0x0005;
inline constexpr std::uint16_t kPointHostConfig = 0x0006;
inline constexpr std::uint16_t kImuHostConfig = 0x0007;
inline constexpr std::uint16_t kWorkTargetMode = 0x001A;
inline constexpr std::uint16_t kImuDataEnable = 0x001C;
}  // namespace key

enum class WorkMode : std::uint8_t { kSampling = 0x01, kIdle = 0x02, kReady = 0x09 };

enum class ParseError : std::uint8_t {
  kNone,
  kTruncated,        // fewer bytes than the header or the length field says
  kBadSof,
  kBadVersion,
  kBadLength,        // length field below the header size, above the maximum, or != datagram
  kHeaderCrc,
  kDataCrc,
  kBadPointCount,    // dot_num does not fit the data type and length
  kUnknownDataType,
};
const char* describe(ParseError e);

// ---- control frames --------------------------------------------------------------------

struct CommandFrame {
  std::uint32_t seq = 0;
  CommandId cmd_id = CommandId::kDiscovery;
  CommandType type = CommandType::kRequest;
  Sender sender = Sender::kHost;
  std::span<const std::uint8_t> data;  // view into the decoded buffer
};

// Writes a whole frame (header, both CRCs, data) into `out`; returns its size, or 0 if `out` is
// too small or the frame would exceed kMaxCommandFrame.
std::size_t encode_command(std::span<std::uint8_t> out, std::uint32_t seq, CommandId id,
                           CommandType type, Sender sender, std::span<const std::uint8_t> data);

// Checks sof, version, length (must equal the datagram's size), header CRC-16 and data CRC-32.
ParseError decode_command(std::span<const std::uint8_t> in, CommandFrame& out);

// Builds the key/value list of a parameter-set request (cmd 0x0100).
class ParamSetBuilder {
 public:
  ParamSetBuilder& add(std::uint16_t key, std::span<const std::uint8_t> value);
  ParamSetBuilder& add_u8(std::uint16_t key, std::uint8_t value);
  // Host IP, host (destination) port, LiDAR (source) port: keys 0x0005 / 0x0006 / 0x0007.
  ParamSetBuilder& add_host_config(std::uint16_t key, std::array<std::uint8_t, 4> host_ip,
                                   std::uint16_t host_port, std::uint16_t lidar_port);
  std::span<const std::uint8_t> data() const;
  bool ok() const { return ok_; }
  std::uint16_t key_count() const { return key_count_; }

 private:
  std::array<std::uint8_t, kMaxCommandFrame - kCommandHeaderSize> buf_{};
  std::size_t size_ = 4;  // u16 key_num, u16 reserved
  std::uint16_t key_count_ = 0;
  bool ok_ = true;
};

// One key/value of a parameter-set request, as a LiDAR (or the simulated one) reads it.
struct KeyValue {
  std::uint16_t key = 0;
  std::span<const std::uint8_t> value;
};
// Calls `visit(const KeyValue&)` for each entry; false if the list is malformed.
template <class Visit>
bool for_each_key_value(std::span<const std::uint8_t> data, Visit&& visit);

struct DiscoveryReply {
  std::uint8_t ret = 0;
  std::uint8_t device_type = 0;
  std::array<char, 17> serial{};  // NUL-terminated
  std::array<std::uint8_t, 4> ip{};
  std::uint16_t command_port = 0;
};
bool decode_discovery_reply(std::span<const std::uint8_t> data, DiscoveryReply& out);
std::size_t encode_discovery_reply(std::span<std::uint8_t> out, const DiscoveryReply& reply);

// ---- point and IMU packets --------------------------------------------------------------

struct PacketHeader {
  std::uint8_t version = 0;
  std::uint16_t length = 0;
  std::uint16_t time_interval = 0;  // 0.1 us, last point minus first point
  std::uint16_t dot_num = 0;
  std::uint16_t udp_cnt = 0;
  std::uint8_t frame_cnt = 0;
  DataType data_type = DataType::kCartesianHigh;
  TimeType time_type = TimeType::kNoSync;
  std::uint32_t crc32 = 0;
  std::uint64_t timestamp_ns = 0;  // first point
};

std::size_t point_record_size(DataType t);  // 0 for an unknown type

// Validates framing, length (must equal the datagram's size), data type, point count and CRC.
// On success `payload` views the point or IMU records.
ParseError decode_packet(std::span<const std::uint8_t> in, PacketHeader& header,
                         std::span<const std::uint8_t>& payload);

// Decodes a validated point packet's records into `out` (metres, per-point time offsets);
// returns the number of points.
std::size_t decode_points(const PacketHeader& header, std::span<const std::uint8_t> payload,
                          std::span<LidarPoint> out);

struct ImuRecord {
  float gyro[3] = {0, 0, 0};   // rad/s
  float accel[3] = {0, 0, 0};  // g
};
ImuRecord decode_imu(std::span<const std::uint8_t> payload);

// Encoders used by the simulated sensor and the tests. `points` in metres, sensor frame.
std::size_t encode_point_packet(std::span<std::uint8_t> out, PacketHeader header,
                                std::span<const LidarPoint> points);
std::size_t encode_imu_packet(std::span<std::uint8_t> out, PacketHeader header,
                              const ImuRecord& imu);

// ---- template definitions ---------------------------------------------------------------

template <class Visit>
bool for_each_key_value(std::span<const std::uint8_t> data, Visit&& visit) {
  if (data.size() < 4) return false;
  const std::uint16_t count = static_cast<std::uint16_t>(data[0] | (data[1] << 8));
  std::size_t pos = 4;
  for (std::uint16_t i = 0; i < count; ++i) {
    if (pos + 4 > data.size()) return false;
    const auto k = static_cast<std::uint16_t>(data[pos] | (data[pos + 1] << 8));
    const auto len = static_cast<std::uint16_t>(data[pos + 2] | (data[pos + 3] << 8));
    pos += 4;
    if (pos + len > data.size()) return false;
    visit(KeyValue{k, data.subspan(pos, len)});
    pos += len;
  }
  return pos == data.size();
}

}  // namespace flyco::hal::livox
