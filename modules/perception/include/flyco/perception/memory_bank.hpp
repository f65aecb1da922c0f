// SPDX-License-Identifier: Apache-2.0
#pragma once
// The streaming memory bank (paper, "Streaming-efficient Adaptation for SAM2"): the last W_m
// segmentation results in a ring, so memory stays bounded however long the flight; and the
// choice of the W_s keyframes the model attends to for the next frame: vanilla SAM2's most
// recent W_s, or the paper's top W_s by s_kf + s_geo (Eq. 4).
//
// Entries are overwritten in place; their masks keep their buffers (copyTo into a matrix of
// the same size does not allocate), so after the first W_m frames the bank allocates nothing.
#include <array>
#include <vector>

#include "flyco/perception/segmenter.hpp"

namespace flyco::perception {

enum class KeyframePolicy : std::uint8_t { kMostRecent, kScored };

class MemoryBank {
 public:
  explicit MemoryBank(std::size_t window = 30);  // W_m (paper: Implementation Details)

  // Stores a result, evicting the oldest when the window is full.
  void push(std::uint64_t frame, const Segmentation& result, const CameraView& view, float s_kf, float s_geo);
  // Up to `count` entries (W_s), best first for kScored, newest first for kMostRecent.
  std::span<const MemoryEntry* const> select(std::size_t count, KeyframePolicy policy);

  std::size_t size() const { return size_; }
  std::size_t window() const { return entries_.size(); }
  const MemoryEntry& newest() const { return entries_[(head_ + size_ - 1) % entries_.size()]; }
  void clear() { size_ = 0; }
  // Bytes held by the entries' buffers: flat once the window has filled (the paper's point).
  std::size_t bytes() const;

 private:
  std::vector<MemoryEntry> entries_;
  std::size_t head_ = 0, size_ = 0;
  std::vector<const MemoryEntry*> selected_;
};

}  // namespace flyco::perception
