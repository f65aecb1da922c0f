// SPDX-License-Identifier: Apache-2.0
#pragma once
// Single-producer single-consumer FIFO of fixed capacity, stored inline: no allocation ever,
// wait-free on both sides. Use it where every item matters (LiDAR packets to the driver's
// consumer, commands to the controller); a full ring refuses the push and the producer decides
// what to drop.
#include <array>
#include <atomic>
#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

namespace flyco::platform {

inline constexpr std::size_t kCacheLine = 64;

template <class T, std::size_t Capacity>
  requires(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0 &&
           std::is_default_constructible_v<T> && std::is_move_assignable_v<T>)
class SpscRing {
 public:
  static constexpr std::size_t capacity() { return Capacity; }

  // Producer only. False when full.
  bool try_push(const T& item) noexcept(std::is_nothrow_copy_assignable_v<T>) {
    return emplace_with([&](T& slot) { slot = item; });
  }
  bool try_push(T&& item) noexcept(std::is_nothrow_move_assignable_v<T>) {
    return emplace_with([&](T& slot) { slot = std::move(item); });
  }

  // Consumer only. False when empty.
  bool try_pop(T& out) noexcept(std::is_nothrow_move_assignable_v<T>) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head == tail_cache_) return false;
    }
    out = std::move(slots_[head & kMask]);
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Approximate when called concurrently; exact when both sides are quiet.
  std::size_t size() const noexcept {
    return tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_acquire);
  }

 private:
  static constexpr std::size_t kMask = Capacity - 1;

  template <class Fill>
  bool emplace_with(Fill&& fill) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_cache_ == Capacity) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail - head_cache_ == Capacity) return false;
    }
    fill(slots_[tail & kMask]);
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Indices grow without wrapping (64-bit); each side's index and its cached copy of the other
  // side's index share a cache line that the other side never writes.
  alignas(kCacheLine) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_ = 0;  // producer's last view of head_
  alignas(kCacheLine) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;  // consumer's last view of tail_
  alignas(kCacheLine) std::array<T, Capacity> slots_{};
};

}  // namespace flyco::platform
