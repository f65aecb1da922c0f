// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <thread>

#include "flyco/platform/sim_clock.hpp"
#include "health_monitor.hpp"

namespace flyco::onboard {
namespace {

using namespace std::chrono_literals;

// A 10 ms loop whose steps cost 12 ms of (fixed, simulated) compute overruns every cycle; the
// monitor must warn about it, and stay quiet about a loop that keeps its budget.
TEST(HealthMonitor, WarnsAboutOverrunningLoopsOnly) {
  platform::SimClock clock({.start = 0ns, .charge = platform::ComputeCharge::kFixed, .fixed_charge = 12ms});
  platform::Logger logger(clock, 256);
  HealthParams params{.report_period_s = 0.1, .overrun_warn_count = 1};
  HealthMonitor monitor(params, logger);
  platform::RateLoop slow(clock, 10ms, 5ms);
  monitor.watch("slow", slow);

  std::atomic<bool> stop{false};
  std::atomic<bool> attached{false};
  std::thread t([&] {
    clock.attach("slow", 1);
    attached = true;
    slow.run([](platform::LoopContext&) {}, stop);
    clock.detach();
  });
  while (!attached) std::this_thread::yield();
  for (auto now = 10ms; now <= 1s; now += 10ms) {
    clock.advance_to(now);
    monitor.step(now);
  }
  stop = true;
  clock.shutdown();
  t.join();
  EXPECT_GE(monitor.warnings(), 8U);

  platform::SimClock quiet_clock({.start = 0ns, .charge = platform::ComputeCharge::kNone});
  HealthMonitor quiet(params, logger);
  platform::RateLoop fine(quiet_clock, 10ms, 5ms);
  quiet.watch("fine", fine);
  for (auto now = 10ms; now <= 1s; now += 10ms) quiet.step(now);
  EXPECT_EQ(quiet.warnings(), 0U);
}

}  // namespace
}  // namespace flyco::onboard
