// SPDX-License-Identifier: Apache-2.0
#pragma once
// Bounded many-producer single-consumer queue, lock-free, with its storage allocated once at
// construction. Each slot carries a sequence number that tells producers and the consumer whose
// turn it is (the per-cell sequence scheme described by D. Vyukov for bounded MPMC queues). A
// full queue refuses the push instead of waiting: the log uses it, and a real-time thread must
// never wait for the log writer.
#include <atomic>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace flyco::platform {

template <class T>
class BoundedMpscQueue {
 public:
  explicit BoundedMpscQueue(std::size_t capacity_pow2)
      : mask_(capacity_pow2 - 1), cells_(std::make_unique<Cell[]>(capacity_pow2)) {
    assert(capacity_pow2 >= 2 && (capacity_pow2 & mask_) == 0);
    for (std::size_t i = 0; i < capacity_pow2; ++i)
      cells_[i].seq.store(i, std::memory_order_relaxed);
  }

  std::size_t capacity() const noexcept { return mask_ + 1; }

  // Any thread. `fill(T&)` writes the item in place; false when the queue is full.
  template <class Fill>
  bool try_push_with(Fill&& fill) noexcept {
    std::size_t pos = enqueue_.load(std::memory_order_relaxed);
    for (;;) {
      Cell& cell = cells_[pos & mask_];
      const std::size_t seq = cell.seq.load(std::memory_order_acquire);
      const auto diff = static_cast<std::intptr_t>(seq) - static_cast<std::intptr_t>(pos);
      if (diff == 0) {
        if (enqueue_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
          fill(cell.item);
          cell.seq.store(pos + 1, std::memory_order_release);
          return true;
        }
      } else if (diff < 0) {
        return false;  // full: the consumer has not freed this slot yet
      } else {
        pos = enqueue_.load(std::memory_order_relaxed);
      }
    }
  }

  // The single consumer. `take(const T&)` reads the item in place; false when empty.
  template <class Take>
  bool try_pop_with(Take&& take) noexcept {
    Cell& cell = cells_[dequeue_ & mask_];
    const std::size_t seq = cell.seq.load(std::memory_order_acquire);
    if (seq != dequeue_ + 1) return false;
    take(static_cast<const T&>(cell.item));
    cell.seq.store(dequeue_ + mask_ + 1, std::memory_order_release);
    ++dequeue_;
    return true;
  }

 private:
  struct Cell {
    std::atomic<std::size_t> seq{0};
    T item{};
  };
  const std::size_t mask_;
  std::unique_ptr<Cell[]> cells_;
  alignas(64) std::atomic<std::size_t> enqueue_{0};
  alignas(64) std::size_t dequeue_ = 0;  // consumer only
};

}  // namespace flyco::platform
