// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hysteresis for the planner mesh's closure of narrow openings (close_narrow_openings).
//
// The closure is all or nothing per opening: a window a cell wider in one prediction (one
// frame's mask carving a little more of the facade, a few LiDAR points fewer at its edge) lets
// the 2 m cube in, and the rooms behind become surface to scan for that one prediction. The
// global planner then replans its route round them and back a second later (fire station: 3 %
// of predictions carried 30-45 % more surface than those either side). Cells the closure
// filled stay filled for the next `hold` predictions, so an opening must stay open that long
// before the planner is sent into it. Kept in world coordinates: each request has its own
// normalisation and grid.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "flyco/prediction/normalisation.hpp"
#include "flyco/prediction/voxel_grid.hpp"

namespace flyco::prediction {

class ClosureMemory {
 public:
  // `cell` (m): the memory's resolution; `hold`: predictions a filled cell stays filled.
  ClosureMemory(double cell, int hold) : cell_(cell), hold_(hold) {}

  // Fills the empty cells of `solid` that recent predictions' closures filled; returns how many.
  std::size_t apply(VoxelGrid& solid, const Normalisation& n) const;
  // After a prediction: ages what is held and remembers the cells its own closure filled
  // (`filled`: one flag per cell of `solid`).
  void remember(const VoxelGrid& solid, const std::vector<std::uint8_t>& filled, const Normalisation& n);
  std::size_t size() const { return held_.size(); }

 private:
  double cell_;
  int hold_;
  std::unordered_map<std::uint64_t, int> held_;  // world key -> predictions left
};

}  // namespace flyco::prediction
