// SPDX-License-Identifier: Apache-2.0
#pragma once
// Watches every rate loop's statistics and the log's drop counter from its own low-priority
// real-time thread, and logs a warning when a loop overruns or exceeds its budget. Reads the
// loops through their lock-free statistics channels, so it never delays them.
#include <array>
#include <cstdint>
#include <string_view>

#include "flyco/platform/log.hpp"
#include "flyco/platform/rate_loop.hpp"
#include "onboard_params.hpp"

namespace flyco::onboard {

class HealthMonitor {
 public:
  static constexpr std::size_t kMaxLoops = 16;

  HealthMonitor(const HealthParams& params, const platform::Logger& logger);

  // Start-up only.
  void watch(std::string_view name, const platform::RateLoop& loop);

  // One cycle of the monitor's own loop. No allocation.
  void step(platform::Nanos now);

  std::uint64_t warnings() const { return warnings_; }

 private:
  struct Watched {
    std::string_view name;
    const platform::RateLoop* loop = nullptr;
    platform::LoopStats at_last_report;
  };

  void report(platform::Nanos now);

  const HealthParams& params_;
  const platform::Logger& logger_;
  std::array<Watched, kMaxLoops> loops_{};
  std::size_t n_loops_ = 0;
  platform::Nanos next_report_{0};
  std::uint64_t warnings_ = 0;
  std::uint64_t log_dropped_reported_ = 0;
};

}  // namespace flyco::onboard
