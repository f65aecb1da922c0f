// SPDX-License-Identifier: Apache-2.0
// The triple buffer under a writer and a reader racing on two threads: the reader only ever
// sees whole objects (every element from the same publication), never an older one after a
// newer, and the newest once the writer stops. ThreadSanitizer runs this as well.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "flyco/platform/triple_buffer.hpp"

namespace flyco::platform {
namespace {

struct Big {
  explicit Big(std::size_t n) : values(n, 0) {}
  std::vector<std::uint64_t> values;
};

TEST(TripleBuffer, NothingBeforeTheFirstPublication) {
  TripleBuffer<Big> buffer(std::size_t(4));
  EXPECT_EQ(buffer.acquire(), nullptr);
  EXPECT_FALSE(buffer.fresh());
  buffer.back().values.assign(4, 7);
  buffer.publish();
  EXPECT_TRUE(buffer.fresh());
  const Big* got = buffer.acquire();
  ASSERT_NE(got, nullptr);
  EXPECT_EQ(got->values[3], 7U);
  EXPECT_EQ(buffer.acquire(), got) << "nothing new: the same object";
}

TEST(TripleBuffer, AReaderRacingTheWriterSeesWholeObjectsInOrder) {
  constexpr std::uint64_t kPublications = 20000;
  TripleBuffer<Big> buffer(std::size_t(512));
  std::thread writer([&] {
    for (std::uint64_t seq = 1; seq <= kPublications; ++seq) {
      Big& b = buffer.back();
      for (auto& v : b.values) v = seq;  // the whole object from this publication
      buffer.publish();
    }
  });
  std::uint64_t last = 0;
  bool torn = false, backwards = false;
  while (last < kPublications) {
    const Big* b = buffer.acquire();
    if (b == nullptr) continue;
    const std::uint64_t seq = b->values.front();
    for (auto v : b->values) torn = torn || v != seq;
    backwards = backwards || seq < last;
    last = seq;
  }
  writer.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_EQ(last, kPublications) << "the newest is seen once the writer stops";
}

}  // namespace
}  // namespace flyco::platform
