// SPDX-License-Identifier: Apache-2.0
#include "topology.hpp"

#include <sched.h>

#include <string>

namespace flyco::onboard {
namespace {

std::string rate_text(const platform::ThreadSpec& t) {
  if (!t.periodic()) return "trigger: " + std::string(t.trigger);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f Hz (%.1f ms)", 1e9 / double(t.period.count()),
                double(t.period.count()) / 1e6);
  return buf;
}

std::string os_policy_name(int policy) {
  switch (policy) {
    case SCHED_FIFO: return "FIFO";
    case SCHED_OTHER: return "OTHER";
    case SCHED_RR: return "RR";
    default: return "policy " + std::to_string(policy);
  }
}

double ms(std::int64_t ns) { return double(ns) / 1e6; }

std::string budget_text(const platform::ThreadSpec& t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f ms", ms(t.budget.count()));
  return buf;
}

}  // namespace

void print_thread_table(std::span<const platform::ThreadSpec> table, std::FILE* out) {
  std::fprintf(out, "%-12s %-6s %4s %-6s %-10s %-10s %s\n", "thread", "policy", "prio", "cpus",
               "stack", "budget", "rate");
  for (const auto& t : table) {
    std::fprintf(out, "%-12.*s %-6s %4d %-6s %-10s %-10s %s\n", static_cast<int>(t.name.size()),
                 t.name.data(), std::string(to_string(t.policy)).c_str(), t.priority,
                 platform::describe(t.cpus).c_str(),
                 (std::to_string(t.stack_bytes / 1024) + " KiB").c_str(),
                 budget_text(t).c_str(),
                 rate_text(t).c_str());
  }
}

void print_applied(const std::vector<platform::StartedThread>& threads, bool realtime,
                   std::FILE* out) {
  std::fprintf(out, "applied scheduling (read back from the kernel)%s:\n",
               realtime ? "" : " [--no-realtime: not applied]");
  for (const auto& t : threads) {
    std::fprintf(out, "  %-12.*s tid %-7d %-6s prio %-3d cpus {%s} (requested {%s})\n",
                 static_cast<int>(t.spec.name.size()), t.spec.name.data(), t.applied.tid,
                 os_policy_name(t.applied.os_policy).c_str(),
                 t.applied.priority, platform::describe(t.applied.cpus).c_str(),
                 platform::describe(t.requested_cpus).c_str());
  }
}

void print_loop_stats(std::span<const NamedLoop> loops, std::FILE* out) {
  std::fprintf(out, "loop timing:\n  %-12s %8s %10s %10s %10s %10s %9s %9s %9s\n", "loop",
               "cycles", "exec mean", "exec max", "budget", "jitter max", "overruns", "missed",
               "over bud.");
  for (const auto& l : loops) {
    const platform::LoopStats s = l.loop->stats();
    std::fprintf(out, "  %-12.*s %8llu %7.3f ms %7.3f ms %7.3f ms %7.3f ms %9llu %9llu %9llu\n",
                 static_cast<int>(l.name.size()), l.name.data(),
                 static_cast<unsigned long long>(s.cycles), s.exec_mean_ns() / 1e6,
                 ms(s.exec_max_ns), ms(l.loop->budget().count()), ms(s.jitter_max_ns),
                 static_cast<unsigned long long>(s.overruns),
                 static_cast<unsigned long long>(s.missed_releases),
                 static_cast<unsigned long long>(s.over_budget));
  }
}

}  // namespace flyco::onboard
