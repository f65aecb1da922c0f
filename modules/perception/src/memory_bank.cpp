// SPDX-License-Identifier: Apache-2.0
#include "flyco/perception/memory_bank.hpp"

#include <algorithm>

namespace flyco::perception {

MemoryBank::MemoryBank(std::size_t window) : entries_(std::max<std::size_t>(window, 1)) {
  selected_.reserve(entries_.size());
}

void MemoryBank::push(std::uint64_t frame, const Segmentation& result, const CameraView& view, float s_kf,
                      float s_geo) {
  std::size_t slot;
  if (size_ < entries_.size()) {
    slot = (head_ + size_) % entries_.size();
    ++size_;
  } else {
    slot = head_;
    head_ = (head_ + 1) % entries_.size();
  }
  MemoryEntry& e = entries_[slot];
  e.frame = frame;
  result.mask.copyTo(e.mask);
  result.features.copyTo(e.features);
  e.box = mask_box(e.mask);
  e.score = result.score;
  e.s_kf = s_kf;
  e.s_geo = s_geo;
  e.view = view;
}

std::span<const MemoryEntry* const> MemoryBank::select(std::size_t count, KeyframePolicy policy) {
  selected_.clear();
  for (std::size_t k = size_; k-- > 0;) selected_.push_back(&entries_[(head_ + k) % entries_.size()]);  // newest first
  if (policy == KeyframePolicy::kScored) {
    // Ties go to the newer entry. (std::sort rather than std::stable_sort, which may allocate
    // a buffer every frame.)
    std::sort(selected_.begin(), selected_.end(), [](const MemoryEntry* a, const MemoryEntry* b) {
      const float sa = a->s_kf + a->s_geo, sb = b->s_kf + b->s_geo;
      return sa != sb ? sa > sb : a->frame > b->frame;
    });
  }
  if (selected_.size() > count) selected_.resize(count);
  return selected_;
}

std::size_t MemoryBank::bytes() const {
  std::size_t n = 0;
  for (std::size_t k = 0; k < size_; ++k) {
    const MemoryEntry& e = entries_[(head_ + k) % entries_.size()];
    n += e.mask.total() * e.mask.elemSize() + e.features.total() * e.features.elemSize();
  }
  return n;
}

}  // namespace flyco::perception
