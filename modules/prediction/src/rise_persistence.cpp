// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/rise_persistence.hpp"

#include <algorithm>

namespace flyco::prediction {

RisePersistence::RisePersistence(int requests) : ring_(std::size_t(std::max(requests, 1))) {}

double RisePersistence::admit(std::uint64_t request_id, double observed_top_m, double masked_top_m) {
  // The same request judged again (the onboard fallback retrying one) replaces its entry
  // rather than pushing out an older request's.
  const std::size_t newest = (next_ + ring_.size() - 1) % ring_.size();
  if (ring_[newest].valid && ring_[newest].request_id == request_id) {
    ring_[newest].masked_top_m = masked_top_m;
  } else {
    ring_[next_] = {request_id, masked_top_m, true};
    next_ = (next_ + 1) % ring_.size();
  }
  double top = masked_top_m;
  // Each of the last ring_.size() ids must be there; a request the predictor did not see (the
  // onboard fallback between link losses) gives no support.
  for (std::uint64_t back = 1; back < ring_.size(); ++back) {
    const auto held = std::find_if(ring_.begin(), ring_.end(), [&](const Entry& e) {
      return e.valid && request_id >= back && e.request_id == request_id - back;
    });
    if (held == ring_.end()) return observed_top_m;
    top = std::min(top, held->masked_top_m);
  }
  return std::max(top, observed_top_m);
}

}  // namespace flyco::prediction
