// SPDX-License-Identifier: Apache-2.0
#pragma once
// The sum and the largest of a piece of work's CPU times, taken with the thread's own clock
// (platform::thread_cpu_now): written by one thread, read by another after it stopped.
#include <atomic>
#include <cstdint>

#include "flyco/platform/clock.hpp"

namespace flyco::sim_app {

class CpuTally {
 public:
  void add(std::int64_t ns) {
    sum_.fetch_add(ns, std::memory_order_relaxed);
    if (ns > max_.load(std::memory_order_relaxed)) max_.store(ns, std::memory_order_relaxed);
  }
  // Runs `work` and adds its CPU time.
  template <class Work>
  void time(Work&& work) {
    const platform::Nanos t0 = platform::thread_cpu_now();
    work();
    add((platform::thread_cpu_now() - t0).count());
  }
  std::int64_t sum_ns() const { return sum_.load(std::memory_order_relaxed); }
  std::int64_t max_ns() const { return max_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::int64_t> sum_{0}, max_{0};
};

}  // namespace flyco::sim_app
