// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "flyco/platform/latest_value.hpp"
#include "flyco/platform/sim_clock.hpp"

namespace flyco::platform {
namespace {

using namespace std::chrono_literals;

TEST(SimClock, AdvanceWithoutParticipantsJumpsToTheHorizon) {
  SimClock clock;
  EXPECT_EQ(clock.now(), 0ns);
  clock.advance_to(250ms);
  EXPECT_EQ(clock.now(), 250ms);
  clock.advance_to(100ms);  // never backwards
  EXPECT_EQ(clock.now(), 250ms);
}

TEST(SimClock, ParticipantWakesAtExactlyItsDeadlines) {
  SimClock clock;
  std::vector<Nanos> wakes;
  std::atomic<bool> attached{false};
  std::thread t([&] {
    clock.attach("periodic", 1);
    attached = true;
    for (Nanos next = 10ms; clock.sleep_until(next); next += 10ms) wakes.push_back(clock.now());
    clock.detach();
  });
  while (!attached) std::this_thread::yield();
  clock.advance_to(1s);
  EXPECT_EQ(clock.now(), 1s);
  clock.shutdown();
  t.join();
  ASSERT_EQ(wakes.size(), 100U);
  for (std::size_t i = 0; i < wakes.size(); ++i) EXPECT_EQ(wakes[i], Nanos{10ms * (i + 1)});
}

TEST(SimClock, TimeNeverPassesTheHorizon) {
  SimClock clock;
  std::atomic<bool> woke{false};
  std::atomic<bool> attached{false};
  std::thread t([&] {
    clock.attach("late", 1);
    attached = true;
    if (clock.sleep_until(2s)) woke = true;
    clock.detach();
  });
  while (!attached) std::this_thread::yield();
  clock.advance_to(1s);
  EXPECT_EQ(clock.now(), 1s);
  EXPECT_FALSE(woke);
  clock.advance_to(2s);
  t.join();  // it woke at 2 s and left
  EXPECT_TRUE(woke);
  EXPECT_EQ(clock.now(), 2s);
}

TEST(SimClock, ShutdownReleasesSleepersAndTheDriver) {
  SimClock clock;
  std::atomic<int> attached{0};
  std::atomic<bool> busy_may_end{false};
  bool result = true;
  std::thread sleeper([&] {
    clock.attach("sleeper", 1);
    ++attached;
    result = clock.sleep_until(1h);
    clock.detach();
  });
  // A participant that is still running holds time still, so the driver waits...
  std::thread busy([&] {
    clock.attach("busy", 1);
    ++attached;
    while (!busy_may_end) std::this_thread::sleep_for(1ms);
    clock.detach();
  });
  while (attached < 2) std::this_thread::yield();
  std::atomic<bool> driver_returned{false};
  std::thread driver([&] {
    clock.advance_to(2h);
    driver_returned = true;
  });
  std::this_thread::sleep_for(20ms);
  EXPECT_FALSE(driver_returned);
  // ...until shutdown releases everyone.
  clock.shutdown();
  sleeper.join();
  driver.join();
  busy_may_end = true;
  busy.join();
  EXPECT_FALSE(result);
  EXPECT_TRUE(driver_returned);
  EXPECT_LT(clock.now(), 1h);
  EXPECT_FALSE(clock.sleep_until(0ns));
}

// Two participants due at the same instant run one at a time, higher priority first, every time.
TEST(SimClock, SameDeadlineRunsByPriorityThenAttachOrder) {
  for (int repeat = 0; repeat < 20; ++repeat) {
    SimClock clock;
    std::vector<int> order;  // only one participant runs at a time, so no lock is needed
    std::atomic<int> attached{0};
    auto body = [&](int id, int priority) {
      clock.attach("p" + std::to_string(id), priority);
      ++attached;
      for (Nanos next = 5ms; clock.sleep_until(next); next += 5ms) order.push_back(id);
      clock.detach();
    };
    std::thread low(body, 1, 10);
    std::thread high(body, 2, 50);
    while (attached < 2) std::this_thread::yield();
    clock.advance_to(20ms);
    clock.shutdown();
    low.join();
    high.join();
    ASSERT_EQ(order, (std::vector<int>{2, 1, 2, 1, 2, 1, 2, 1})) << "repeat " << repeat;
  }
}

// Charged compute delays a stage's output in simulated time, and with fixed charges a pipeline
// of two threads produces exactly the same trace every run.
std::vector<std::pair<std::int64_t, std::uint64_t>> run_pipeline() {
  SimClock clock({.start = 0ns, .charge = ComputeCharge::kFixed, .fixed_charge = 3ms});
  LatestValue<std::int64_t> produced_at;
  std::vector<std::pair<std::int64_t, std::uint64_t>> seen;  // (now, version read)
  std::atomic<int> attached{0};
  std::thread producer([&] {
    clock.attach("producer", 20);
    ++attached;
    for (Nanos next = 7ms; clock.sleep_until(next); next += 7ms) {
      if (!clock.charge_compute(0ns)) break;  // 3 ms of compute before publishing
      produced_at.publish(clock.now().count());
    }
    clock.detach();
  });
  std::thread consumer([&] {
    clock.attach("consumer", 10);
    ++attached;
    for (Nanos next = 10ms; clock.sleep_until(next); next += 10ms) {
      std::int64_t value = -1;
      std::uint64_t version = 0;
      produced_at.read(value, version);
      seen.emplace_back(clock.now().count(), version);
      if (value >= 0) {
        EXPECT_LE(value, clock.now().count());
      }
    }
    clock.detach();
  });
  while (attached < 2) std::this_thread::yield();
  clock.advance_to(200ms);
  clock.shutdown();
  producer.join();
  consumer.join();
  return seen;
}

TEST(SimClock, ChargedComputeDelaysOutputsAndRunsAreDeterministic) {
  const auto first = run_pipeline();
  ASSERT_EQ(first.size(), 20U);
  // The producer, released at 7 ms, publishes after its 3 ms of compute, at 10 ms. The consumer
  // is due at 10 ms as well; the producer has the higher priority and runs first, so the
  // consumer sees version 1, stamped 10 ms.
  EXPECT_EQ(first[0], std::make_pair(std::int64_t{10'000'000}, std::uint64_t{1}));
  for (int i = 0; i < 5; ++i) EXPECT_EQ(run_pipeline(), first) << "run " << i;
}

TEST(SimClock, MeasuredChargeIsScaled) {
  SimClock clock({.start = 0ns, .charge = ComputeCharge::kMeasured, .compute_scale = 2.0});
  std::atomic<bool> attached{false};
  Nanos after{0};
  std::thread t([&] {
    clock.attach("worker", 1);
    attached = true;
    if (clock.sleep_until(1ms) && clock.charge_compute(4ms)) after = clock.now();
    clock.detach();
  });
  while (!attached) std::this_thread::yield();
  clock.advance_to(1s);
  t.join();
  EXPECT_EQ(after, 9ms);  // 1 ms + 2 x 4 ms
}

TEST(SimClock, RunsMuchFasterThanRealTime) {
  SimClock clock({.start = 0ns, .charge = ComputeCharge::kNone});
  std::atomic<bool> attached{false};
  std::uint64_t cycles = 0;
  std::thread t([&] {
    clock.attach("fast", 1);
    attached = true;
    for (Nanos next = 1ms; clock.sleep_until(next); next += 1ms) ++cycles;
    clock.detach();
  });
  while (!attached) std::this_thread::yield();
  const auto wall_start = std::chrono::steady_clock::now();
  clock.advance_to(60s);
  const auto wall = std::chrono::steady_clock::now() - wall_start;
  clock.shutdown();
  t.join();
  EXPECT_EQ(cycles, 60'000U);
  EXPECT_LT(wall, 30s) << "a minute of simulated 1 kHz loop must not take half a minute";
}

}  // namespace
}  // namespace flyco::platform
