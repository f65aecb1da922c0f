// SPDX-License-Identifier: Apache-2.0
#pragma once
// Per-cycle compute times of a planning loop for the mission report's latency plot: the CPU
// time of each cycle by the thread's own clock (platform::thread_cpu_now), so lockstep waits
// and the other threads on a small machine do not count, against simulated time. It is the
// whole cycle's work only while the loop runs on its own thread (flyco-sim's global planner has
// no worker pool). Written by the loop's thread only, read after the threads stopped; capacity
// reserved up front so recording never allocates.
#include <cstddef>
#include <vector>

#include "flyco/platform/clock.hpp"

namespace flyco::sim_app {

class LatencyRecord {
 public:
  struct Sample {
    float t_s;
    float cpu_ms;
  };
  explicit LatencyRecord(std::size_t capacity) { samples_.reserve(capacity); }

  // Loop thread: wraps one cycle.
  template <class Body>
  void time(platform::Nanos now, Body&& body) {
    const platform::Nanos cpu0 = platform::thread_cpu_now();
    body();
    if (samples_.size() < samples_.capacity())
      samples_.push_back({float(platform::to_seconds(now)), float(1e3 * platform::to_seconds(platform::thread_cpu_now() - cpu0))});
  }
  const std::vector<Sample>& samples() const { return samples_; }

 private:
  std::vector<Sample> samples_;
};

}  // namespace flyco::sim_app
