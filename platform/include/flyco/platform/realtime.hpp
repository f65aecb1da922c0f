// SPDX-License-Identifier: Apache-2.0
#pragma once
// The only place that changes how the OS schedules FlyCo: memory locking, SCHED_FIFO priorities
// and CPU affinity, each applied and then read back from the kernel so that a silently ignored
// setting cannot go unnoticed.
#include <string>
#include <sys/types.h>

#include "flyco/platform/status.hpp"
#include "flyco/platform/thread_spec.hpp"

namespace flyco::platform {

// What the kernel reports for the calling thread.
struct AppliedScheduling {
  pid_t tid = 0;
  SchedPolicy policy = SchedPolicy::kOther;
  int os_policy = 0;  // raw SCHED_* value, for policies FlyCo does not use
  int priority = 0;
  CpuSet cpus;
};

// mlockall(MCL_CURRENT | MCL_FUTURE): no page fault on a real-time path after start-up.
Status lock_memory();
void unlock_memory();

// CPUs this process may run on right now.
CpuSet online_cpus();

// Maps a CPU set written for the Orin NX onto a host with fewer CPUs: CPU i becomes
// CPU (i mod n_cpus). Only used when the operator asks for it (--fold-cpus): the drone runs
// the table as written.
CpuSet fold_cpus(CpuSet wanted, int n_cpus);

// Sets the calling thread's name, policy, priority and affinity, then reads them back and
// fails if any differs. `cpus` is the set to apply (the spec's, possibly folded).
Status apply_scheduling(const ThreadSpec& spec, CpuSet cpus);

// Whether this process may use SCHED_FIFO at all (probed on a short-lived thread, so the
// caller's own scheduling is untouched). For tests and diagnostics.
bool fifo_permitted();

// Only the thread name; used when real-time scheduling is disabled.
void set_thread_name(std::string_view name);

AppliedScheduling read_scheduling();

std::string describe(CpuSet cpus);  // "0-3,6"

}  // namespace flyco::platform
