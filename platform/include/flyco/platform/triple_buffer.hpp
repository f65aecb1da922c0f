// SPDX-License-Identifier: Apache-2.0
#pragma once
// Triple buffer: one writer hands large objects (a clearance grid of a megabyte) to one reader
// without copying, locking or allocating. Three objects are built up front. The writer fills
// back() and publish()es it; the reader's acquire() returns the newest published object and
// keeps it, untouched by the writer, until its next acquire(). Neither side ever waits: the
// writer always has a free object to fill, and a reader that finds nothing new keeps the one it
// has. Use LatestValue for small trivially copyable state; this is for what is too big to copy.
#include <array>
#include <atomic>
#include <cstdint>
#include <utility>

namespace flyco::platform {

template <class T>
class TripleBuffer {
 public:
  // Each of the three objects is built from `args`.
  template <class... Args>
  explicit TripleBuffer(const Args&... args) : objects_{T(args...), T(args...), T(args...)} {}

  // Writer: the object to fill next (not seen by the reader until publish()).
  T& back() noexcept { return objects_[back_]; }
  // Writer: make back() the newest object; back() is another object afterwards.
  void publish() noexcept {
    const std::uint8_t previous = middle_.exchange(std::uint8_t(back_ | kFresh), std::memory_order_acq_rel);
    back_ = previous & kIndex;
  }

  // Reader: the newest published object, or nullptr before the first publish(). Stays valid and
  // unchanged until the reader's next acquire().
  const T* acquire() noexcept {
    if (middle_.load(std::memory_order_relaxed) & kFresh) {
      const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = previous & kIndex;
      have_front_ = true;
    }
    return have_front_ ? &objects_[front_] : nullptr;
  }
  // Reader: whether a newer object than the one acquired is waiting.
  bool fresh() const noexcept { return (middle_.load(std::memory_order_relaxed) & kFresh) != 0; }

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  std::array<T, 3> objects_;
  std::uint8_t back_ = 0;                // writer's
  alignas(64) std::atomic<std::uint8_t> middle_{1};  // shared: index | fresh
  alignas(64) std::uint8_t front_ = 2;   // reader's
  bool have_front_ = false;              // reader's
};

}  // namespace flyco::platform
