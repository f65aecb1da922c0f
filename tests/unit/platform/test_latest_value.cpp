// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "flyco/platform/latest_value.hpp"

namespace flyco::platform {
namespace {

// A payload whose fields are tied together, so a torn read is detectable; 44 bytes, so it does
// not fill whole words.
struct Pose {
  std::uint64_t seq;
  double x, y, z;
  std::uint64_t check;  // = seq ^ magic
  float tail;
};
constexpr std::uint64_t kMagic = 0x5a5a'1234'abcd'0f0fULL;

Pose make_pose(std::uint64_t seq) {
  const double v = static_cast<double>(seq);
  return Pose{seq, v, 2 * v, 3 * v, seq ^ kMagic, static_cast<float>(seq % 1000)};
}

void expect_consistent(const Pose& p) {
  const double v = static_cast<double>(p.seq);
  ASSERT_EQ(p.check, p.seq ^ kMagic);
  ASSERT_EQ(p.x, v);
  ASSERT_EQ(p.y, 2 * v);
  ASSERT_EQ(p.z, 3 * v);
  ASSERT_EQ(p.tail, static_cast<float>(p.seq % 1000));
}

TEST(LatestValue, EmptyUntilFirstPublish) {
  LatestValue<Pose> channel;
  Pose p{};
  p.seq = 77;
  EXPECT_FALSE(channel.read(p));
  EXPECT_EQ(p.seq, 77U);
  EXPECT_EQ(channel.version(), 0U);
}

TEST(LatestValue, LatestIsDefaultUntilPublishedThenNewest) {
  LatestValue<Pose> channel;
  EXPECT_EQ(channel.latest().seq, 0U);
  channel.publish(make_pose(5));
  const Pose p = channel.latest();
  EXPECT_EQ(p.seq, 5U);
  expect_consistent(p);
}

TEST(LatestValue, ReadGivesTheNewestValueAndVersion) {
  LatestValue<Pose> channel;
  channel.publish(make_pose(1));
  channel.publish(make_pose(2));
  Pose p{};
  std::uint64_t version = 0;
  ASSERT_TRUE(channel.read(p, version));
  EXPECT_EQ(p.seq, 2U);
  EXPECT_EQ(version, 2U);
  expect_consistent(p);
}

TEST(LatestValue, ConcurrentReadersNeverSeeATornOrOlderValue) {
  LatestValue<Pose> channel;
  constexpr std::uint64_t kWrites = 200'000;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> reads{0};
  std::atomic<int> readers_reading{0};  // readers that have read at least once
  auto read_until_done = [&](bool& counted) {
    std::uint64_t last_seq = 0;
    std::uint64_t last_version = 0;
    while (!done.load(std::memory_order_acquire)) {
      Pose p{};
      std::uint64_t version = 0;
      if (!channel.read(p, version)) continue;
      expect_consistent(p);
      ASSERT_GE(p.seq, last_seq);
      ASSERT_GE(version, last_version);
      ASSERT_EQ(p.seq, version);  // the writer publishes seq = version
      last_seq = p.seq;
      last_version = version;
      reads.fetch_add(1, std::memory_order_relaxed);
      if (!counted) {
        counted = true;
        readers_reading.fetch_add(1, std::memory_order_release);
      }
    }
  };
  auto reader = [&] {
    bool counted = false;
    read_until_done(counted);  // returns early on a failed assertion
    if (!counted) readers_reading.fetch_add(1, std::memory_order_release);  // so the writer does not wait for it
  };
  std::vector<std::thread> readers;
  for (int i = 0; i < 3; ++i) readers.emplace_back(reader);
  // The writer goes on past kWrites until every reader has read during the writes: on a loaded
  // machine the readers were not scheduled before 200 000 writes were over, and read nothing.
  std::uint64_t written = 0;
  for (std::uint64_t s = 1; s <= kWrites || readers_reading.load(std::memory_order_acquire) < 3; ++s) {
    channel.publish(make_pose(s));
    written = s;
    if (s >= kWrites) std::this_thread::yield();
  }
  done = true;
  for (auto& r : readers) r.join();
  Pose final_value{};
  ASSERT_TRUE(channel.read(final_value));
  EXPECT_EQ(final_value.seq, written);
  EXPECT_GE(reads.load(), 3U);
}

}  // namespace
}  // namespace flyco::platform
