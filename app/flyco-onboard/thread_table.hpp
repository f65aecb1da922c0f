// SPDX-License-Identifier: Apache-2.0
#pragma once
// Every thread flyco-onboard runs, in one table: reading it tells the whole runtime.
//
// CPU plan for the Orin NX 16 GB (8x Cortex-A78AE): CPU 0 takes interrupts and housekeeping
// (log writer, later the recorder); the flight stages will get CPUs 1-7 as later issues add them
// (FC link and control, LiDAR driver, local planner, mapping, perception, global planner, ground
// link, in that order of priority; DESIGN.md section 3). Until then the runtime has only its
// health monitor, and the table says so rather than listing threads that do not exist.
#include <array>
#include <chrono>

#include "flyco/platform/thread_spec.hpp"

namespace flyco::onboard {

using namespace std::chrono_literals;
using platform::CpuSet;
using platform::SchedPolicy;
using platform::ThreadSpec;

inline constexpr std::size_t kKiB = 1024;

enum ThreadIndex : std::size_t { kHealthThread, kLogWriterThread, kThreadCount };

inline constexpr std::array<ThreadSpec, kThreadCount> kThreadTable{{
    // name        policy              prio  CPUs              period  trigger
    //   stack      budget
    {"health", SchedPolicy::kFifo, 10, CpuSet::of({7}), 100ms, "", 64 * kKiB, 2ms},
    {"log-writer", SchedPolicy::kOther, 0, CpuSet::of({0}), 0ms,
     "log records (drains every 20 ms)", 64 * kKiB, 10ms},
}};

static_assert(platform::validate_thread_table(kThreadTable) == nullptr,
              "kThreadTable is invalid: run the thread_table unit test for the reason");

}  // namespace flyco::onboard
