// SPDX-License-Identifier: Apache-2.0
#include "flyco/platform/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>
#include <vector>

namespace flyco::platform {
namespace {

TEST(WorkerPool, RunsEveryItemOnceAcrossBatches) {
  WorkerPool pool(2);
  EXPECT_EQ(pool.workers(), 2U);
  for (int batch = 0; batch < 50; ++batch) {
    std::vector<std::atomic<int>> hits(37);
    pool.run(hits.size(), [&](std::size_t i) { hits[i].fetch_add(1); });
    for (auto& h : hits) EXPECT_EQ(h.load(), 1);
  }
  pool.run(0, [](std::size_t) { FAIL() << "no items, no calls"; });
}

TEST(WorkerPool, UsesTheWorkersAndTheCaller) {
  WorkerPool pool(2);
  std::mutex m;
  std::set<std::thread::id> threads;
  std::atomic<int> started{0};
  // Each item waits until three have started, so three threads must take part.
  pool.run(3, [&](std::size_t) {
    {
      std::lock_guard lock(m);
      threads.insert(std::this_thread::get_id());
    }
    started.fetch_add(1);
    while (started.load() < 3) std::this_thread::yield();
  });
  EXPECT_EQ(threads.size(), 3U);
}

TEST(WorkerPool, WithoutWorkersTheCallerDoesEverything) {
  WorkerPool pool(0);
  std::set<std::thread::id> threads;
  pool.run(5, [&](std::size_t) { threads.insert(std::this_thread::get_id()); });
  ASSERT_EQ(threads.size(), 1U);
  EXPECT_EQ(*threads.begin(), std::this_thread::get_id());
}

}  // namespace
}  // namespace flyco::platform
