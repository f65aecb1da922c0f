// SPDX-License-Identifier: Apache-2.0
#pragma once
// Growing writer and bounds-checked reader for the prediction wire format (private to the
// codec). The reader remembers the first failure with the field and offset, so a parser can
// read a whole section and check once.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace flyco::prediction::wire {

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  template <class T>
    requires std::is_arithmetic_v<T>
  void put(T v) {
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));  // both targets are little-endian
  }
  void bytes(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  // Zigzag + LEB128: small signed deltas in one or two bytes.
  void varint_signed(std::int64_t v) {
    std::uint64_t z = (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
    while (z >= 0x80) {
      out_.push_back(static_cast<std::uint8_t>(z | 0x80));
      z >>= 7;
    }
    out_.push_back(static_cast<std::uint8_t>(z));
  }
  std::size_t size() const { return out_.size(); }

 private:
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  Reader(std::span<const std::uint8_t> in, const char* message) : in_(in), message_(message) {}

  template <class T>
    requires std::is_arithmetic_v<T>
  bool get(T& v, const char* field) {
    if (!need(sizeof(T), field)) return false;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) return fail(field, "is not a finite number");
    }
    return true;
  }
  // A float that may be NaN on purpose (an unknown value); infinities are still refused.
  bool get_nan_allowed(float& v, const char* field) {
    if (!need(sizeof(v), field)) return false;
    std::memcpy(&v, in_.data() + pos_, sizeof(v));
    pos_ += sizeof(v);
    if (std::isinf(v)) return fail(field, "is infinite");
    return true;
  }
  bool bytes(std::size_t n, std::span<const std::uint8_t>& out, const char* field) {
    if (!need(n, field)) return false;
    out = in_.subspan(pos_, n);
    pos_ += n;
    return true;
  }
  bool varint_signed(std::int64_t& v, const char* field) {
    std::uint64_t z = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      std::uint8_t b = 0;
      if (!need(1, field)) return false;
      b = in_[pos_++];
      z |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if ((b & 0x80) == 0) {
        v = static_cast<std::int64_t>(z >> 1) ^ -static_cast<std::int64_t>(z & 1);
        return true;
      }
    }
    return fail(field, "varint longer than 10 bytes");
  }
  // A count that must not exceed `limit`.
  template <class T>
  bool count(T& v, std::size_t limit, const char* field) {
    if (!get(v, field)) return false;
    if (v > limit) return fail(field, ("count " + std::to_string(v) + " exceeds the limit " + std::to_string(limit)).c_str());
    return true;
  }
  bool fail(const char* field, const char* what) {
    if (error_.empty()) {
      error_ = std::string(message_) + ": field '" + field + "' at byte " + std::to_string(pos_) + ": " + what;
    }
    return false;
  }
  bool at_end() const { return pos_ == in_.size(); }
  std::size_t remaining() const { return in_.size() - pos_; }
  std::size_t position() const { return pos_; }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

 private:
  bool need(std::size_t n, const char* field) {
    if (!error_.empty()) return false;
    if (n > in_.size() - pos_) {
      return fail(field, ("needs " + std::to_string(n) + " bytes, " + std::to_string(in_.size() - pos_) + " left (truncated)").c_str());
    }
    return true;
  }
  std::span<const std::uint8_t> in_;
  const char* message_;
  std::size_t pos_ = 0;
  std::string error_;
};

}  // namespace flyco::prediction::wire
