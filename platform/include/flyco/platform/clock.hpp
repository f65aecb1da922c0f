// SPDX-License-Identifier: Apache-2.0
#pragma once
// Time for the whole onboard stack. Nothing outside platform/ reads an OS clock directly: on the
// drone the stack runs on MonotonicClock, in simulation on SimClock (sim_clock.hpp), and the
// same code behaves the same on both (DESIGN.md section 3).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <ctime>

namespace flyco::platform {

// All times are durations since the clock's epoch (boot for the monotonic clock, the start of
// the run for the simulated one), in nanoseconds.
using Nanos = std::chrono::nanoseconds;

// For arithmetic in seconds (trajectory time, control steps).
inline double to_seconds(Nanos d) noexcept { return double(d.count()) * 1e-9; }

class Clock {
 public:
  virtual ~Clock() = default;

  // Current time. Wait-free; callable from any thread.
  virtual Nanos now() const noexcept = 0;

  // Blocks the calling thread until now() >= deadline. Returns false without waiting for the
  // deadline once shutdown() was called, so loops can end.
  virtual bool sleep_until(Nanos deadline) noexcept = 0;

  // Charges `measured` of real compute (the time a stage actually spent on this CPU) to this
  // clock. On the drone the time has already passed, so this returns at once; the simulated clock
  // makes the caller wait the scaled compute time in simulated time, so a stage's outputs appear
  // as late as they would on the Jetson. Returns false once shut down.
  virtual bool charge_compute(Nanos measured) noexcept = 0;

  virtual bool is_simulated() const noexcept = 0;

  // Releases every sleeper; later sleeps return false at once. Idempotent.
  virtual void shutdown() noexcept = 0;
};

// CLOCK_MONOTONIC, slept on with absolute-deadline clock_nanosleep (no drift between periods).
// A sleeper notices shutdown() at its deadline at the latest, so stop takes at most one period.
class MonotonicClock final : public Clock {
 public:
  Nanos now() const noexcept override;
  bool sleep_until(Nanos deadline) noexcept override;
  bool charge_compute(Nanos) noexcept override { return !stopped_.load(std::memory_order_acquire); }
  bool is_simulated() const noexcept override { return false; }
  void shutdown() noexcept override { stopped_.store(true, std::memory_order_release); }

 private:
  std::atomic<bool> stopped_{false};
};

// Real elapsed time for measuring compute, independent of which Clock the stack runs on.
inline Nanos cpu_stopwatch_now() noexcept {
  return std::chrono::duration_cast<Nanos>(std::chrono::steady_clock::now().time_since_epoch());
}

// CPU time the calling thread has used: unlike the stopwatch, it does not count the time the
// thread waited for a core, so a figure taken on a loaded host is what the work costs.
inline Nanos thread_cpu_now() noexcept {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return Nanos(std::int64_t(t.tv_sec) * 1'000'000'000 + t.tv_nsec);
}

}  // namespace flyco::platform
