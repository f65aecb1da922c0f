// SPDX-License-Identifier: Apache-2.0
#pragma once
// Loss, reordering and duplicate detection from the Livox packet counter (udp_cnt, 16 bits, +1
// per packet), and the mapping of sensor time stamps onto the stack clock.
#include <cstdint>

#include "flyco/platform/clock.hpp"

namespace flyco::hal::livox {

// Remembers which of the last 64 counter values arrived, so a late packet can be told from a
// duplicate and a gap counted as loss is taken back when its packet turns up late.
class UdpCounterTracker {
 public:
  enum class Event : std::uint8_t { kFirst, kInOrder, kGap, kLate, kDuplicate, kRestart };

  // `frame_cnt` disambiguates a counter reset at the start of a frame (the protocol resets
  // udp_cnt to 0 there) from a wrap-around.
  Event observe(std::uint16_t udp_cnt, std::uint8_t frame_cnt);

  std::uint64_t lost() const { return lost_; }
  std::uint64_t reordered() const { return reordered_; }
  std::uint64_t duplicated() const { return duplicated_; }
  std::uint64_t restarts() const { return restarts_; }

 private:
  static constexpr int kWindow = 64;
  bool started_ = false;
  std::uint16_t highest_ = 0;
  std::uint8_t frame_ = 0;
  std::uint64_t window_ = 0;  // bit i: counter (highest_ - i) arrived
  std::uint64_t lost_ = 0, reordered_ = 0, duplicated_ = 0, restarts_ = 0;
};

// Maps sensor time (ns, since sensor power-on or PTP/GPS epoch) onto the stack clock. The
// offset is the smallest (arrival - sensor stamp) over the current and the previous window,
// the floor of the transport delay; old windows are forgotten so drift is followed.
class SensorTimeMapper {
 public:
  explicit SensorTimeMapper(platform::Nanos window = std::chrono::seconds(2)) : window_(window) {}
  // `sensor_ns` is the stamp of the packet's last sample, `arrival` when it was received.
  void observe(std::uint64_t sensor_ns, platform::Nanos arrival);
  platform::Nanos to_stack(std::uint64_t sensor_ns) const {
    return platform::Nanos{static_cast<std::int64_t>(sensor_ns) + offset_ns_};
  }
  bool valid() const { return valid_; }

 private:
  platform::Nanos window_;
  platform::Nanos window_start_{0};
  std::int64_t offset_ns_ = 0;
  std::int64_t previous_min_ = 0;
  std::int64_t current_min_ = 0;
  bool valid_ = false;
  bool current_has_min_ = false;
};

}  // namespace flyco::hal::livox
