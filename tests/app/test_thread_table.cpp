// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "thread_table.hpp"
#include "topology.hpp"

namespace flyco::onboard {
namespace {

using platform::validate_thread_table;

TEST(ThreadTable, OnboardTableIsValid) {
  const char* why = validate_thread_table(kThreadTable);
  EXPECT_EQ(why, nullptr) << why;
}

TEST(ThreadTable, EveryCpuExistsOnTheOrinNx) {
  for (const auto& t : kThreadTable) EXPECT_LE(t.cpus.highest(), 7) << t.name;
}

constexpr ThreadSpec kGood{"ok", SchedPolicy::kFifo, 50, CpuSet::of({1}), 10ms, "", 64 * kKiB, 2ms};

template <class Mutate>
const char* check_mutated(Mutate mutate) {
  std::array<ThreadSpec, 2> table{kGood, kGood};
  table[1].name = "ok2";
  mutate(table[1]);
  return validate_thread_table(table);
}

TEST(ThreadTable, ValidatorCatchesEveryBadRow) {
  EXPECT_EQ(check_mutated([](ThreadSpec&) {}), nullptr);
  EXPECT_STREQ(check_mutated([](ThreadSpec& t) { t.name = "a-name-longer-than-15"; }),
               "thread name empty or over 15 chars");
  EXPECT_STREQ(check_mutated([](ThreadSpec& t) { t.priority = 0; }), "SCHED_FIFO priority outside 1..99");
  EXPECT_STREQ(check_mutated([](ThreadSpec& t) { t.policy = SchedPolicy::kOther; }),
               "SCHED_OTHER thread with priority");
  EXPECT_STREQ(check_mutated([](ThreadSpec& t) { t.cpus = CpuSet{}; }), "thread with empty CPU set");
  EXPECT_STREQ(check_mutated([](ThreadSpec& t) { t.stack_bytes = 4096; }), "stack below 16 KiB");
  EXPECT_STREQ(check_mutated([](ThreadSpec& t) { t.period = 0ms; }),
               "thread with neither period nor trigger");
  EXPECT_STREQ(check_mutated([](ThreadSpec& t) { t.budget = 0ms; }), "thread without time budget");
  EXPECT_STREQ(check_mutated([](ThreadSpec& t) { t.budget = 20ms; }), "budget longer than period");
  EXPECT_STREQ(check_mutated([](ThreadSpec& t) { t.name = "ok"; }), "duplicate thread name");
}

TEST(ThreadTable, TopologyListingShowsEveryColumn) {
  std::FILE* f = std::tmpfile();
  print_thread_table(kThreadTable, f);
  std::rewind(f);
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, f)) out += buf;
  std::fclose(f);
  for (const char* expected : {"thread", "policy", "prio", "cpus", "budget", "rate", "health", "FIFO",
                               "10.0 Hz", "log-writer", "OTHER", "trigger: log records"}) {
    EXPECT_NE(out.find(expected), std::string::npos) << expected << "\n" << out;
  }
}

}  // namespace
}  // namespace flyco::onboard
