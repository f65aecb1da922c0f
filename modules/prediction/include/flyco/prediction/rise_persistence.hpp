// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hysteresis for the masks' rise of the prior above the observed top (masked_top.hpp).
//
// One request's frames can show target above the roof that is not there (masked_top.hpp's
// guards against a wall seen from below do not catch every case). Replaying the fire station's
// seed 3 (589 requests), 15 of the flight's 26 estimate flips were single requests whose masks
// raised the prior 14-21 m, with no rise in the request before or after; each sent the route
// after a roof that is not there. A rise that is real (a water tower's tank over the legs an
// inverted LiDAR saw) shows in every request that holds frames of it. So the prior rises only
// as far as the masks showed in each of the last `requests` consecutive requests.
#include <cstdint>
#include <vector>

namespace flyco::prediction {

class RisePersistence {
 public:
  // `requests`: how many consecutive requests must show a rise; 1 admits any rise at once.
  explicit RisePersistence(int requests);

  // This request's masked top and observed top (world heights, m). Returns the height the
  // prior may rise to: the lowest masked top of the last `requests` requests, this one
  // included, and the observed top when any of them is missing (a gap in the request ids).
  // The same id again (a request judged twice) replaces its masked top.
  double admit(std::uint64_t request_id, double observed_top_m, double masked_top_m);

 private:
  struct Entry {
    std::uint64_t request_id = 0;
    double masked_top_m = 0;
    bool valid = false;
  };
  std::vector<Entry> ring_;  // the last `requests` requests, sized once at construction
  std::size_t next_ = 0;
};

}  // namespace flyco::prediction
