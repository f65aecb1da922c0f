// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/livox/packet_tracking.hpp"

#include <algorithm>

namespace flyco::hal::livox {

UdpCounterTracker::Event UdpCounterTracker::observe(std::uint16_t cnt, std::uint8_t frame_cnt) {
  if (!started_) {
    started_ = true;
    highest_ = cnt;
    frame_ = frame_cnt;
    window_ = 1;
    return Event::kFirst;
  }
  if (cnt == 0 && frame_cnt != frame_) {
    // A new frame restarts the counter: not a loss.
    ++restarts_;
    highest_ = 0;
    frame_ = frame_cnt;
    window_ = 1;
    return Event::kRestart;
  }
  frame_ = frame_cnt;
  const auto ahead = static_cast<std::int16_t>(static_cast<std::uint16_t>(cnt - highest_));
  if (ahead > 0) {
    const int gap = ahead - 1;
    lost_ += static_cast<std::uint64_t>(gap);
    window_ = (ahead >= kWindow ? 0 : window_ << ahead) | 1U;
    highest_ = cnt;
    return gap == 0 ? Event::kInOrder : Event::kGap;
  }
  if (ahead == 0) {
    ++duplicated_;
    return Event::kDuplicate;
  }
  const int age = -ahead;
  if (age >= kWindow) {
    // Far behind: the sensor restarted its counter without a new frame. Resynchronise.
    ++restarts_;
    highest_ = cnt;
    window_ = 1;
    return Event::kRestart;
  }
  const std::uint64_t bit = std::uint64_t{1} << age;
  if (window_ & bit) {
    ++duplicated_;
    return Event::kDuplicate;
  }
  window_ |= bit;
  ++reordered_;
  if (lost_ > 0) --lost_;  // it was counted missing when the gap appeared
  return Event::kLate;
}

void SensorTimeMapper::observe(std::uint64_t sensor_ns, platform::Nanos arrival) {
  const std::int64_t offset = arrival.count() - static_cast<std::int64_t>(sensor_ns);
  if (!valid_) {
    valid_ = true;
    previous_min_ = offset;
    current_min_ = offset;
    current_has_min_ = true;
    window_start_ = arrival;
  } else {
    current_min_ = current_has_min_ ? std::min(current_min_, offset) : offset;
    current_has_min_ = true;
  }
  if (arrival - window_start_ >= window_) {
    // The finished window's floor replaces the older one, so the offset may rise again when
    // the clocks drift apart.
    previous_min_ = current_min_;
    current_has_min_ = false;
    window_start_ = arrival;
  }
  offset_ns_ = current_has_min_ ? std::min(previous_min_, current_min_) : previous_min_;
}

}  // namespace flyco::hal::livox
