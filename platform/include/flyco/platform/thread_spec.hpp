// SPDX-License-Identifier: Apache-2.0
#pragma once
// One row of an app's static thread table (DESIGN.md section 3; F Prime's topology and
// ArduPilot's scheduler table are the models). The table is constexpr and checked at compile
// time with validate_thread_table(), so a bad row never reaches the drone.
#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string_view>

#include "flyco/platform/clock.hpp"

namespace flyco::platform {

enum class SchedPolicy : std::uint8_t {
  kFifo,   // SCHED_FIFO, fixed priority 1..99: every real-time stage
  kOther,  // SCHED_OTHER: housekeeping that must never delay flight code
};

constexpr std::string_view to_string(SchedPolicy p) {
  return p == SchedPolicy::kFifo ? "FIFO" : "OTHER";
}

// A set of CPUs as a bit mask (bit i = CPU i). 64 CPUs is plenty for the Orin NX (8) and any
// development host we test on.
struct CpuSet {
  std::uint64_t bits = 0;

  static constexpr CpuSet of(std::initializer_list<int> cpus) {
    CpuSet s;
    for (int c : cpus) s.bits |= std::uint64_t{1} << c;
    return s;
  }
  constexpr bool contains(int cpu) const { return (bits >> cpu) & 1U; }
  constexpr bool empty() const { return bits == 0; }
  constexpr int highest() const {
    for (int c = 63; c >= 0; --c)
      if (contains(c)) return c;
    return -1;
  }
  constexpr bool operator==(const CpuSet&) const = default;
};

struct ThreadSpec {
  std::string_view name;       // also the OS thread name, so at most 15 characters
  SchedPolicy policy = SchedPolicy::kOther;
  int priority = 0;            // SCHED_FIFO priority 1..99 (higher runs first); 0 for OTHER
  CpuSet cpus;                 // CPUs of the Orin NX the thread may run on
  Nanos period{0};             // > 0: periodic at this period; 0: woken by `trigger`
  std::string_view trigger;    // what wakes a triggered thread, for the topology listing
  std::size_t stack_bytes = 0; // thread stack, locked in memory with the rest
  Nanos budget{0};             // longest acceptable execution per activation

  constexpr bool periodic() const { return period > Nanos{0}; }
};

inline constexpr std::size_t kMinThreadStack = 16 * 1024;  // PTHREAD_STACK_MIN on Linux
inline constexpr std::size_t kMaxThreadName = 15;          // pthread_setname_np limit

// Returns nullptr when the table is sound, otherwise what is wrong with it. Used in
// static_assert so the message shows at compile time.
template <std::size_t N>
constexpr const char* validate_thread_table(const std::array<ThreadSpec, N>& table) {
  for (std::size_t i = 0; i < N; ++i) {
    const ThreadSpec& t = table[i];
    if (t.name.empty() || t.name.size() > kMaxThreadName) return "thread name empty or over 15 chars";
    if (t.policy == SchedPolicy::kFifo && (t.priority < 1 || t.priority > 99))
      return "SCHED_FIFO priority outside 1..99";
    if (t.policy == SchedPolicy::kOther && t.priority != 0) return "SCHED_OTHER thread with priority";
    if (t.cpus.empty()) return "thread with empty CPU set";
    if (t.stack_bytes < kMinThreadStack) return "stack below 16 KiB";
    if (!t.periodic() && t.trigger.empty()) return "thread with neither period nor trigger";
    if (t.budget <= Nanos{0}) return "thread without time budget";
    if (t.periodic() && t.budget > t.period) return "budget longer than period";
    for (std::size_t j = 0; j < i; ++j)
      if (table[j].name == t.name) return "duplicate thread name";
  }
  return nullptr;
}

}  // namespace flyco::platform
