// SPDX-License-Identifier: Apache-2.0
#pragma once
// A hash map from non-zero 64-bit keys to small values with a capacity fixed at construction:
// open addressing with linear probing over a power-of-two table at least twice the capacity,
// no erase. Insertion past the capacity fails instead of growing, so a real-time loop that
// inserts never allocates. (Written here: Debian 12's Boost 1.74 predates
// boost::unordered_flat_map, and std::unordered_map allocates a node per element.)
#include <algorithm>
#include <bit>
#include <cstdint>
#include <utility>
#include <vector>

namespace flyco::platform {

template <class Value>
class FixedHashMap {
 public:
  explicit FixedHashMap(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 4)) {
    slots_.resize(std::bit_ceil(capacity_ * 2));
    mask_ = slots_.size() - 1;
  }

  // The value for `key` (non-zero), or nullptr.
  Value* find(std::uint64_t key) { return const_cast<Value*>(std::as_const(*this).find(key)); }
  const Value* find(std::uint64_t key) const {
    for (std::size_t i = spread(key) & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.key == key) return &s.value;
      if (s.key == 0) return nullptr;
    }
  }
  // The value for `key`, default-constructed if new; nullptr when new and the map is full.
  // `inserted` tells which.
  Value* insert(std::uint64_t key, bool& inserted) {
    inserted = false;
    for (std::size_t i = spread(key) & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.key == key) return &s.value;
      if (s.key == 0) {
        if (size_ >= capacity_) return nullptr;
        s.key = key;
        s.value = Value{};
        ++size_;
        inserted = true;
        return &s.value;
      }
    }
  }
  // visit(key, value) for every element, in table order.
  template <class Visit>
  void for_each(Visit&& visit) {
    for (Slot& s : slots_)
      if (s.key != 0) visit(s.key, s.value);
  }
  template <class Visit>
  void for_each(Visit&& visit) const {
    for (const Slot& s : slots_)
      if (s.key != 0) visit(s.key, s.value);
  }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }

 private:
  struct Slot {
    std::uint64_t key = 0;
    Value value{};
  };
  // SplitMix64's finaliser: neighbouring voxels' keys differ in few bits, and linear probing
  // needs them spread over the table.
  static std::uint64_t spread(std::uint64_t k) {
    k ^= k >> 30;
    k *= 0xbf58476d1ce4e5b9ULL;
    k ^= k >> 27;
    k *= 0x94d049bb133111ebULL;
    return k ^ (k >> 31);
  }
  std::size_t capacity_;
  std::vector<Slot> slots_;
  std::size_t mask_ = 0, size_ = 0;
};

}  // namespace flyco::platform
