// SPDX-License-Identifier: Apache-2.0
#include "flyco/platform/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <thread>

namespace flyco::platform {
namespace {

cpu_set_t to_os(CpuSet s) {
  cpu_set_t os;
  CPU_ZERO(&os);
  for (int c = 0; c < 64; ++c)
    if (s.contains(c)) CPU_SET(c, &os);
  return os;
}

CpuSet from_os(const cpu_set_t& os) {
  CpuSet s;
  for (int c = 0; c < 64; ++c)
    if (CPU_ISSET(c, &os)) s.bits |= std::uint64_t{1} << c;
  return s;
}

std::string errno_text(int err) { return std::string(std::strerror(err)); }

}  // namespace

Status lock_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int err = errno;
    return Status::error("mlockall(MCL_CURRENT|MCL_FUTURE) failed: " + errno_text(err) +
                         " (needs root or CAP_IPC_LOCK and a large enough RLIMIT_MEMLOCK)");
  }
  return Status::ok();
}

void unlock_memory() { munlockall(); }

CpuSet online_cpus() {
  cpu_set_t os;
  CPU_ZERO(&os);
  if (sched_getaffinity(0, sizeof(os), &os) != 0) return CpuSet{};
  return from_os(os);
}

CpuSet fold_cpus(CpuSet wanted, int n_cpus) {
  if (n_cpus <= 0) return wanted;
  CpuSet folded;
  for (int c = 0; c < 64; ++c)
    if (wanted.contains(c)) folded.bits |= std::uint64_t{1} << (c % n_cpus);
  return folded;
}

bool fifo_permitted() {
  bool ok = false;
  std::thread probe([&] {
    sched_param param{};
    param.sched_priority = 1;
    ok = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
  });
  probe.join();
  return ok;
}

void set_thread_name(std::string_view name) {
  char buf[kMaxThreadName + 1] = {};
  name.copy(buf, kMaxThreadName);
  pthread_setname_np(pthread_self(), buf);
}

Status apply_scheduling(const ThreadSpec& spec, CpuSet cpus) {
  const std::string who = "thread '" + std::string(spec.name) + "'";
  set_thread_name(spec.name);

  const cpu_set_t os_cpus = to_os(cpus);
  if (int err = pthread_setaffinity_np(pthread_self(), sizeof(os_cpus), &os_cpus); err != 0) {
    return Status::error(who + ": cannot set CPU affinity to {" + describe(cpus) + "}: " +
                         errno_text(err) + " (online CPUs: {" + describe(online_cpus()) + "})");
  }
  const int policy = spec.policy == SchedPolicy::kFifo ? SCHED_FIFO : SCHED_OTHER;
  sched_param param{};
  param.sched_priority = spec.priority;
  if (int err = pthread_setschedparam(pthread_self(), policy, &param); err != 0) {
    return Status::error(who + ": cannot set " + std::string(to_string(spec.policy)) +
                         " priority " + std::to_string(spec.priority) + ": " + errno_text(err) +
                         " (needs root or CAP_SYS_NICE; start with --no-realtime to run without)");
  }

  const AppliedScheduling got = read_scheduling();
  if (got.os_policy != policy || got.priority != spec.priority || got.cpus != cpus) {
    return Status::error(who + ": kernel reports policy " + std::to_string(got.os_policy) +
                         " priority " + std::to_string(got.priority) + " CPUs {" +
                         describe(got.cpus) + "}, expected policy " + std::to_string(policy) +
                         " priority " + std::to_string(spec.priority) + " CPUs {" +
                         describe(cpus) + "}");
  }
  return Status::ok();
}

AppliedScheduling read_scheduling() {
  AppliedScheduling out;
  out.tid = gettid();
  sched_param param{};
  pthread_getschedparam(pthread_self(), &out.os_policy, &param);
  out.priority = param.sched_priority;
  out.policy = out.os_policy == SCHED_FIFO ? SchedPolicy::kFifo : SchedPolicy::kOther;
  cpu_set_t os;
  CPU_ZERO(&os);
  if (pthread_getaffinity_np(pthread_self(), sizeof(os), &os) == 0) out.cpus = from_os(os);
  return out;
}

std::string describe(CpuSet cpus) {
  std::string out;
  for (int c = 0; c < 64; ++c) {
    if (!cpus.contains(c)) continue;
    int last = c;
    while (last + 1 < 64 && cpus.contains(last + 1)) ++last;
    if (!out.empty()) out += ',';
    out += std::to_string(c);
    if (last > c) out += '-' + std::to_string(last);
    c = last;
  }
  return out;
}

}  // namespace flyco::platform
