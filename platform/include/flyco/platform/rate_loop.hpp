// SPDX-License-Identifier: Apache-2.0
#pragma once
// A periodic loop on any Clock that keeps the statistics DESIGN.md asks of every loop:
// execution time (max, mean), overruns (a step that ran past the next release: the loop skips
// the missed releases instead of bursting to catch up, like F Prime's rate-group cycle slips),
// budget exceedances, and wake-up jitter (how late the thread woke after its release).
//
// Times are measured on the loop's clock: on the drone that is real time; in simulation it is
// simulated time, which includes the compute time charged to the clock, so the statistics show
// what the Jetson would see.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <string_view>

#include "flyco/platform/clock.hpp"
#include "flyco/platform/latest_value.hpp"

namespace flyco::platform {

struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;         // steps that ended after the next release
  std::uint64_t missed_releases = 0;  // releases skipped because of overruns
  std::uint64_t over_budget = 0;      // steps longer than the budget
  std::int64_t exec_max_ns = 0;
  std::int64_t exec_sum_ns = 0;
  std::int64_t jitter_max_ns = 0;  // wake-up lateness after the release
  std::int64_t jitter_sum_ns = 0;

  double exec_mean_ns() const { return cycles ? double(exec_sum_ns) / double(cycles) : 0.0; }
  double jitter_mean_ns() const { return cycles ? double(jitter_sum_ns) / double(cycles) : 0.0; }
};

// Handed to each step. A stage calls charge_compute() right before it publishes, so that in
// simulation its outputs appear after its (scaled) compute time; whatever is not charged by the
// end of the step is charged by the loop.
class LoopContext {
 public:
  LoopContext(Clock& clock, Nanos release) : clock_(clock), release_(release) {}
  Nanos release() const { return release_; }
  Nanos now() const { return clock_.now(); }
  bool charge_compute() noexcept {
    const Nanos measured = cpu_stopwatch_now() - mark_;
    const bool alive = clock_.charge_compute(measured);
    mark_ = cpu_stopwatch_now();
    return alive;
  }
  void start_measuring() noexcept { mark_ = cpu_stopwatch_now(); }

 private:
  Clock& clock_;
  Nanos release_;
  Nanos mark_{0};
};

class RateLoop {
 public:
  RateLoop(Clock& clock, Nanos period, Nanos budget)
      : clock_(clock), period_(period), budget_(budget) {}

  // Runs `step(LoopContext&)` once per period, releases at first_release + k * period, until
  // `stop` is set or the clock shuts down. Call from the loop's own thread.
  template <class Step>
  void run(Step&& step, const std::atomic<bool>& stop, Nanos first_release) {
    Nanos release = first_release;
    LoopStats s;
    while (!stop.load(std::memory_order_acquire)) {
      if (!clock_.sleep_until(release)) break;
      const Nanos woke = clock_.now();
      LoopContext ctx(clock_, release);
      ctx.start_measuring();
      step(ctx);
      if (!ctx.charge_compute()) break;
      const Nanos end = clock_.now();
      record(s, woke - release, end - woke);
      release += period_;
      if (end > release) {
        ++s.overruns;
        const std::int64_t behind = (end - release).count();
        const std::int64_t skip = (behind + period_.count() - 1) / period_.count();
        s.missed_releases += static_cast<std::uint64_t>(skip);
        release += period_ * skip;
      }
      stats_.publish(s);
    }
  }

  // Starts at the clock's next period boundary after now.
  template <class Step>
  void run(Step&& step, const std::atomic<bool>& stop) {
    run(std::forward<Step>(step), stop, clock_.now() + period_);
  }

  // Any thread, lock-free.
  LoopStats stats() const { return stats_.latest(); }
  Nanos period() const { return period_; }
  Nanos budget() const { return budget_; }

 private:
  void record(LoopStats& s, Nanos jitter, Nanos exec) const {
    ++s.cycles;
    s.exec_max_ns = std::max(s.exec_max_ns, exec.count());
    s.exec_sum_ns += exec.count();
    s.jitter_max_ns = std::max(s.jitter_max_ns, jitter.count());
    s.jitter_sum_ns += jitter.count();
    if (exec > budget_) ++s.over_budget;
  }

  Clock& clock_;
  const Nanos period_;
  const Nanos budget_;
  LatestValue<LoopStats> stats_;
};

}  // namespace flyco::platform
