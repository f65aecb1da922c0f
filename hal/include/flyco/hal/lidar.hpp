// SPDX-License-Identifier: Apache-2.0
#pragma once
// A spinning or non-repetitive LiDAR (Livox Mid-360 on FlyCo). The driver decodes packets on the
// LiDAR driver thread and hands them to consumers through a lock-free ring.
#include <array>
#include <cstdint>
#include <string_view>

#include "flyco/platform/clock.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::hal {

struct LidarPoint {
  float x = 0, y = 0, z = 0;  // m, sensor frame (x forward, y left, z up)
  std::uint32_t t_offset_ns = 0;  // after the packet's t_sample
  std::uint8_t reflectivity = 0;  // 0..255
  std::uint8_t tag = 0;           // sensor confidence bits (Livox: 0 = normal)
};

// One packet's worth of points, as the sensor sent them.
struct LidarPacket {
  static constexpr std::size_t kMaxPoints = 96;  // Mid-360: 96 points per packet
  platform::Nanos t_sample{0};   // stack clock time of the first point
  std::uint64_t sensor_time_ns = 0;  // the sensor's own time stamp of the first point
  platform::Nanos t_pub{0};      // stack clock time the driver decoded it
  std::uint32_t sequence = 0;    // driver's running packet number (gaps = loss)
  std::uint16_t count = 0;
  std::array<LidarPoint, kMaxPoints> points{};
};

// How the LiDAR sits on the body. The Mid-360 sees 360 degrees around and from -7 to +52 degrees
// about its own horizon. Upright on top of the aircraft it is blind below -7 degrees (a roof
// under the drone is seen only from eight times its height difference away); inverted (rolled
// 180 degrees about its forward axis, under the body) it sees from -52 to +7 degrees: everything
// below but a 38 degree cone, and little above.
enum class LidarMount : std::uint8_t { kUpright, kInverted };

struct ElevationBand {
  double min_deg = 0, max_deg = 0;  // about the body's horizon
};

constexpr ElevationBand kMid360Band{-7.0, 52.0};  // about the sensor's own horizon

// Where the mounted Mid-360 sees, about the body's horizon (the small tilt of a multirotor
// ignored, as the simulator does).
constexpr ElevationBand body_elevation_band(LidarMount mount) {
  return mount == LidarMount::kInverted ? ElevationBand{-kMid360Band.max_deg, -kMid360Band.min_deg} : kMid360Band;
}

// "upright" or "inverted" (scene files, command lines); false for any other name.
constexpr bool lidar_mount_from_name(std::string_view name, LidarMount& out) {
  if (name == "upright") out = LidarMount::kUpright;
  else if (name == "inverted") out = LidarMount::kInverted;
  else return false;
  return true;
}

// The sensor-to-body rotation's diagonal (both mounts are rotations about x by 0 or 180 degrees).
constexpr std::array<double, 3> sensor_to_body_diagonal(LidarMount mount) {
  return mount == LidarMount::kInverted ? std::array<double, 3>{1, -1, -1} : std::array<double, 3>{1, 1, 1};
}

struct LidarCounters {
  std::uint64_t packets = 0;      // accepted point packets
  std::uint64_t points = 0;
  std::uint64_t lost = 0;         // packets missing according to the sensor's counter
  std::uint64_t reordered = 0;    // arrived after a later one
  std::uint64_t duplicated = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t malformed = 0;    // truncated, bad length, bad version, bad point count
  std::uint64_t unknown = 0;      // valid framing but a data type we do not decode
  std::uint64_t ring_full = 0;    // decoded but dropped because the consumer fell behind
};

class Lidar {
 public:
  virtual ~Lidar() = default;

  // Boot thread, before the driver thread starts. May block (discovery, configuration) up to a
  // back end's stated timeout; returns why it failed.
  virtual platform::Status start() = 0;
  // Boot thread, after the driver thread stopped.
  virtual void stop() = 0;

  // LiDAR driver thread: waits up to `timeout` for data and decodes everything pending.
  // Returns false once the device is unusable (socket closed); never throws.
  virtual bool service(platform::Nanos timeout) = 0;

  // Consumer thread (one): the next decoded packet, or false if none. Never blocks, O(1).
  virtual bool read_packet(LidarPacket& out) = 0;

  // Any thread, lock-free.
  virtual LidarCounters counters() const = 0;
};

}  // namespace flyco::hal
