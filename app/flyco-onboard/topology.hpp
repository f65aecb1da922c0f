// SPDX-License-Identifier: Apache-2.0
#pragma once
// Human-readable listings of the thread table, of what the kernel applied, and of each loop's
// timing statistics.
#include <cstdio>
#include <span>
#include <string_view>

#include "flyco/platform/rate_loop.hpp"
#include "flyco/platform/thread_group.hpp"
#include "flyco/platform/thread_spec.hpp"

namespace flyco::onboard {

void print_thread_table(std::span<const platform::ThreadSpec> table, std::FILE* out);
void print_applied(const std::vector<platform::StartedThread>& threads, bool realtime,
                   std::FILE* out);

struct NamedLoop {
  std::string_view name;
  const platform::RateLoop* loop;
};
void print_loop_stats(std::span<const NamedLoop> loops, std::FILE* out);

}  // namespace flyco::onboard
