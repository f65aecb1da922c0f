// SPDX-License-Identifier: Apache-2.0
#pragma once
// Little-endian field access for wire formats (Livox SDK2, DJI R SDK). Bounds are the caller's
// job: parsers check a frame's length once, then read fields at fixed offsets.
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

namespace flyco::hal {

template <class T>
  requires std::is_arithmetic_v<T>
T load_le(const std::uint8_t* p) {
  std::uint8_t b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = p[i];  // both targets are little-endian
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

template <class T>
  requires std::is_arithmetic_v<T>
void store_le(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "wire formats are little-endian and so are x86-64 and AArch64 Linux");

// Appends fields to a fixed buffer; remembers when it ran out of room instead of overflowing.
class ByteWriter {
 public:
  explicit ByteWriter(std::span<std::uint8_t> out) : out_(out) {}
  template <class T>
  ByteWriter& put(T v) {
    if (!reserve(sizeof(T))) return *this;
    store_le(out_.data() + pos_, v);
    pos_ += sizeof(T);
    return *this;
  }
  ByteWriter& bytes(std::span<const std::uint8_t> b) {
    if (!reserve(b.size())) return *this;
    if (!b.empty()) std::memcpy(out_.data() + pos_, b.data(), b.size());
    pos_ += b.size();
    return *this;
  }
  std::size_t size() const { return pos_; }
  bool ok() const { return ok_; }

 private:
  bool reserve(std::size_t n) {
    if (!ok_ || pos_ + n > out_.size()) ok_ = false;
    return ok_;
  }
  std::span<std::uint8_t> out_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace flyco::hal
