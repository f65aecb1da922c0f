// SPDX-License-Identifier: Apache-2.0
#include "health_monitor.hpp"

#include <cassert>
#include <cmath>

namespace flyco::onboard {

HealthMonitor::HealthMonitor(const HealthParams& params, const platform::Logger& logger)
    : params_(params), logger_(logger) {}

void HealthMonitor::watch(std::string_view name, const platform::RateLoop& loop) {
  assert(n_loops_ < kMaxLoops);
  loops_[n_loops_++] = Watched{name, &loop, {}};
}

void HealthMonitor::step(platform::Nanos now) {
  if (next_report_ == platform::Nanos{0}) {
    next_report_ = now + platform::Nanos{std::llround(params_.report_period_s * 1e9)};
    return;
  }
  if (now >= next_report_) {
    report(now);
    next_report_ += platform::Nanos{std::llround(params_.report_period_s * 1e9)};
  }
}

void HealthMonitor::report(platform::Nanos) {
  std::uint64_t total_cycles = 0;
  for (std::size_t i = 0; i < n_loops_; ++i) {
    Watched& w = loops_[i];
    const platform::LoopStats s = w.loop->stats();
    total_cycles += s.cycles;
    const std::uint64_t new_overruns = s.overruns - w.at_last_report.overruns;
    const std::uint64_t new_over_budget = s.over_budget - w.at_last_report.over_budget;
    if (new_overruns >= static_cast<std::uint64_t>(params_.overrun_warn_count) ||
        new_over_budget > 0) {
      ++warnings_;
      FLYCO_LOG_WARN("health", "loop %.*s: %llu overruns, %llu over budget since last report "
                     "(exec max %.3f ms, budget %.3f ms)",
                     static_cast<int>(w.name.size()), w.name.data(),
                     static_cast<unsigned long long>(new_overruns),
                     static_cast<unsigned long long>(new_over_budget), double(s.exec_max_ns) / 1e6,
                     double(w.loop->budget().count()) / 1e6);
    }
    w.at_last_report = s;
  }
  const std::uint64_t dropped = logger_.dropped();
  if (dropped != log_dropped_reported_) {
    ++warnings_;
    FLYCO_LOG_WARN("health", "log dropped %llu records since last report",
                   static_cast<unsigned long long>(dropped - log_dropped_reported_));
    log_dropped_reported_ = dropped;
  }
  FLYCO_LOG_INFO("health", "loops watched: %zu, cycles: %llu, warnings so far: %llu", n_loops_,
                 static_cast<unsigned long long>(total_cycles),
                 static_cast<unsigned long long>(warnings_));
}

}  // namespace flyco::onboard
