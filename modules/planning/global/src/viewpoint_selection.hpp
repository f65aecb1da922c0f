// SPDX-License-Identifier: Apache-2.0
#pragma once
// Private to viewpoint_generation.cpp: choosing the viewpoint set from the candidate pool (the
// gravitation-like pruning of Eq. 10, a greedy completion, and dropping redundant viewpoints).
//
// Visibility is evaluated lazily. The range, frustum and incidence tests are cheap and give each
// candidate an upper bound on what it sees (`admitted`); the occlusion rays, which cost nine
// tenths of the time, are cast only for candidates the selection actually reaches. The order of
// the walk and the pull weights use the upper bounds (the paper's vc with occlusion left out);
// every coverage decision uses exact visibility.
#include <cstdint>
#include <vector>

#include "flyco/planning/camera_model.hpp"
#include "flyco/planning/point_kd_tree.hpp"
#include "flyco/planning/viewpoint_generation.hpp"

namespace flyco::planning::detail {

struct Candidate {
  Viewpoint vp;
  std::vector<std::uint32_t> admitted;  // open-target indices passing range, frustum and incidence
  std::vector<std::uint32_t> seen;      // of those, in line of sight (valid when exact)
  bool exact = false;
};

// What a viewpoint sees of the open targets.
class Visibility {
 public:
  Visibility(const CoverageProblem& problem, const PointKdTree& open_tree, const std::vector<std::uint32_t>& open)
      : problem_(problem), tree_(open_tree), open_(open) {}

  void admitted(const Viewpoint& vp, std::vector<std::uint32_t>& out) const;
  // Fills c.seen from c.admitted with occlusion rays, once.
  void make_exact(Candidate& c) const;
  // Whether anything admitted is in line of sight: rays only until the first clear one.
  bool sees_any(const Candidate& c) const;
  Candidate evaluate(const Viewpoint& vp, bool exact) const;

 private:
  const CoverageProblem& problem_;
  const PointKdTree& tree_;
  const std::vector<std::uint32_t>& open_;
};

struct Selection {
  std::vector<Candidate> chosen;     // exact
  std::vector<std::uint8_t> reused;  // per chosen
  std::size_t coverable = 0;         // open targets the chosen viewpoints see (each seeing min_new_targets or more)
  std::size_t covered = 0;
};

// `reused` must be exact; `pool` is consumed.
Selection select_viewpoints(std::vector<Candidate> reused, std::vector<Candidate> pool, std::size_t open_count,
                            const Visibility& visibility, const CoverageProblem& problem, const ViewpointOptions& options);

}  // namespace flyco::planning::detail
