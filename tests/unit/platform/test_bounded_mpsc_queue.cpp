// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "flyco/platform/bounded_mpsc_queue.hpp"

namespace flyco::platform {
namespace {

struct Item {
  int producer = 0;
  std::uint64_t seq = 0;
};

TEST(BoundedMpscQueue, RefusesWhenFull) {
  BoundedMpscQueue<Item> q(4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push_with([&](Item& it) { it.seq = i; }));
  EXPECT_FALSE(q.try_push_with([](Item&) {}));
  std::uint64_t first = 99;
  EXPECT_TRUE(q.try_pop_with([&](const Item& it) { first = it.seq; }));
  EXPECT_EQ(first, 0U);
  EXPECT_TRUE(q.try_push_with([](Item&) {}));
}

TEST(BoundedMpscQueue, ManyProducersKeepTheirOwnOrder) {
  BoundedMpscQueue<Item> q(1024);
  constexpr int kProducers = 4;
  constexpr std::uint64_t kEach = 100'000;
  std::vector<std::thread> producers;
  for (int p = 0; p < kProducers; ++p) {
    producers.emplace_back([&q, p] {
      for (std::uint64_t s = 0; s < kEach;) {
        if (q.try_push_with([&](Item& it) { it = Item{p, s}; })) {
          ++s;
        } else {
          std::this_thread::yield();
        }
      }
    });
  }
  std::vector<std::uint64_t> next(kProducers, 0);
  std::uint64_t total = 0;
  while (total < kProducers * kEach) {
    const bool got = q.try_pop_with([&](const Item& it) {
      ASSERT_EQ(it.seq, next[it.producer]) << "producer " << it.producer;
      ++next[it.producer];
    });
    if (got) {
      ++total;
    } else {
      std::this_thread::yield();
    }
  }
  for (auto& t : producers) t.join();
  for (auto n : next) EXPECT_EQ(n, kEach);
}

}  // namespace
}  // namespace flyco::platform
