// SPDX-License-Identifier: Apache-2.0
#pragma once
// Latest-value channel: one writer publishes, any number of readers take the newest value.
// Neither side blocks, allocates or locks. Built as a sequence lock whose payload is stored in
// atomic 64-bit words, so that a reader racing the writer is well defined in the C++ memory model
// (and clean under ThreadSanitizer) instead of a "benign" data race; relaxed atomic word accesses
// compile to plain loads and stores on x86-64 and AArch64.
//
// Use it for state where only the newest sample matters (pose, loop statistics, the current
// trajectory's header). A reader retries while a write is in progress, so a writer that
// publishes back to back without pause can delay readers; at FlyCo's rates (<= 1 kHz) a read
// retries at most once or twice.
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace flyco::platform {

template <class T>
  requires std::is_trivially_copyable_v<T> && std::is_default_constructible_v<T>
class LatestValue {
 public:
  // Single writer only.
  void publish(const T& value) noexcept {
    std::array<std::uint64_t, kWords> words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint64_t seq = seq_.load(std::memory_order_relaxed);
    seq_.store(seq + 1, std::memory_order_relaxed);  // odd: write in progress
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(words[i], std::memory_order_relaxed);
    seq_.store(seq + 2, std::memory_order_release);
  }

  // Copies the newest value into `out`; false (and `out` untouched) if nothing was published.
  bool read(T& out) const noexcept {
    std::uint64_t unused = 0;
    return read(out, unused);
  }

  // As read(), also giving the number of publications so far, so a reader can tell a new value
  // from one it has seen.
  bool read(T& out, std::uint64_t& version) const noexcept {
    std::array<std::uint64_t, kWords> words;
    std::uint64_t before = 0;
    std::uint64_t after = 0;
    do {
      before = seq_.load(std::memory_order_acquire);
      if (before & 1U) continue;  // writer mid-way
      for (std::size_t i = 0; i < kWords; ++i) words[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      after = seq_.load(std::memory_order_relaxed);
    } while ((before & 1U) || before != after);
    version = before / 2;
    if (before == 0) return false;
    std::memcpy(static_cast<void*>(&out), words.data(), sizeof(T));
    return true;
  }

  // The newest value, or a default-constructed T if nothing was published yet: what an
  // accessor like "latest telemetry" or "counters so far" returns.
  T latest() const noexcept {
    T value{};
    read(value);
    return value;
  }

  std::uint64_t version() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;
  alignas(64) std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace flyco::platform
