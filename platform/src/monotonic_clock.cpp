// SPDX-License-Identifier: Apache-2.0
#include <cerrno>
#include <ctime>

#include "flyco/platform/clock.hpp"

namespace flyco::platform {

Nanos MonotonicClock::now() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return Nanos{static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec};
}

bool MonotonicClock::sleep_until(Nanos deadline) noexcept {
  if (stopped_.load(std::memory_order_acquire)) return false;
  const auto ns = deadline.count();
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  // Absolute sleeps do not accumulate drift, and a signal only makes us sleep again.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  return !stopped_.load(std::memory_order_acquire);
}

}  // namespace flyco::platform
