// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <thread>

#include "flyco/platform/spsc_ring.hpp"

namespace flyco::platform {
namespace {

TEST(SpscRing, FifoOrderAndCapacity) {
  SpscRing<int, 8> ring;
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(ring.try_push(i));
  EXPECT_FALSE(ring.try_push(99)) << "a full ring refuses, it never overwrites";
  EXPECT_EQ(ring.size(), 8U);
  int v = -1;
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(ring.try_pop(v));
  EXPECT_EQ(v, 7);
}

TEST(SpscRing, WrapsAroundManyTimes) {
  SpscRing<std::uint64_t, 4> ring;
  std::uint64_t out = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    ASSERT_TRUE(ring.try_push(i));
    ASSERT_TRUE(ring.try_push(i + 1'000'000));
    ASSERT_TRUE(ring.try_pop(out));
    EXPECT_EQ(out, i);
    ASSERT_TRUE(ring.try_pop(out));
    EXPECT_EQ(out, i + 1'000'000);
  }
}

struct Packet {
  std::uint64_t seq = 0;
  std::uint64_t payload[7] = {};
};

TEST(SpscRing, ConcurrentProducerAndConsumerLoseNothing) {
  SpscRing<Packet, 256> ring;
  constexpr std::uint64_t kCount = 500'000;
  std::thread producer([&] {
    for (std::uint64_t s = 0; s < kCount;) {
      Packet p;
      p.seq = s;
      for (auto& w : p.payload) w = s * 31;
      if (ring.try_push(p)) {
        ++s;
      } else {
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0;
  Packet p;
  while (expected < kCount) {
    if (!ring.try_pop(p)) {
      std::this_thread::yield();
      continue;
    }
    ASSERT_EQ(p.seq, expected);
    for (auto w : p.payload) ASSERT_EQ(w, expected * 31);
    ++expected;
  }
  producer.join();
  EXPECT_EQ(ring.size(), 0U);
}

}  // namespace
}  // namespace flyco::platform
