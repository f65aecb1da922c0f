// SPDX-License-Identifier: Apache-2.0
// The planner's mesh is closed over openings no viewpoint fits through: a room behind a window
// fills, a hall behind a door wider than the cube stays open, and a courtyard open to the sky
// stays open even when the box is drawn tight around the walls.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "flyco/prediction/closure_memory.hpp"
#include "flyco/prediction/solid_mesher.hpp"

namespace flyco::prediction {
namespace {

// A 1-cell-thick shell of a 20 x 20 x 12 room, 3 free cells of margin around it unless
// `margin` says otherwise; `open(i, j, k)` cuts holes in the walls (grid indices).
VoxelGrid room(int margin, const std::function<bool(int, int, int)>& open) {
  VoxelGrid g;
  const int n = 20, h = 12;
  g.reset(Eigen::Vector3f::Zero(), 0.25F, n + 2 * margin, n + 2 * margin, h + margin);
  for (int k = 0; k < h; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const bool wall = i == 0 || j == 0 || i == n - 1 || j == n - 1 || k == 0 || k == h - 1;
        if (wall && !open(i + margin, j + margin, k)) g.at(i + margin, j + margin, k) = 1;
      }
  return g;
}

std::size_t solid_cells(const VoxelGrid& g) { return std::size_t(std::count(g.value.begin(), g.value.end(), std::uint8_t(1))); }

bool free_at(const VoxelGrid& g, int i, int j, int k) { return g.at(i, j, k) == 0; }

TEST(NarrowOpenings, ARoomBehindAWindowFillsAndAHallBehindAWideDoorStaysOpen) {
  std::vector<std::uint8_t> outside, near;
  std::vector<std::size_t> stack;
  const int m = 3, reach = 2;  // the cube: 5 cells
  // A 3 x 3 window in the wall at i = m: narrower than the cube.
  VoxelGrid window = room(m, [&](int i, int j, int k) { return i == m && j >= 8 + m && j < 11 + m && k >= 4 && k < 7; });
  const std::size_t before = solid_cells(window);
  EXPECT_EQ(close_narrow_openings(window, reach, outside, near, stack), 18U * 18U * 10U + 9U);  // the room and its window
  EXPECT_EQ(solid_cells(window), before + 18U * 18U * 10U + 9U);
  EXPECT_TRUE(free_at(window, 1, 10, 5)) << "the space outside the window stays free";
  // An 8 x 8 door: wider than the cube, so the hall behind it is reached and stays open, but
  // for the cube's corners: cells of it the cube cannot touch (within a cell of two walls) fill.
  VoxelGrid door = room(m, [&](int i, int j, int k) { return i == m && j >= 6 + m && j < 14 + m && k >= 1 && k < 9; });
  close_narrow_openings(door, reach, outside, near, stack);
  EXPECT_TRUE(free_at(door, m + 10, m + 10, 5)) << "the middle of the hall";
  EXPECT_TRUE(free_at(door, m + 1, m + 10, 5)) << "inside the door";
  EXPECT_TRUE(free_at(door, m + 17, m + 10, 6)) << "the far wall's middle is touched";
}

TEST(NarrowOpenings, ACourtyardOpenToTheSkyStaysOpenInATightBox) {
  std::vector<std::uint8_t> outside, near;
  std::vector<std::size_t> stack;
  // No margin at all and the roof left out: the walls touch the box's sides and its top.
  VoxelGrid court = room(0, [](int, int, int k) { return k == 11; });
  const std::size_t before = solid_cells(court);
  close_narrow_openings(court, 2, outside, near, stack);
  EXPECT_TRUE(free_at(court, 10, 10, 5));
  EXPECT_TRUE(free_at(court, 10, 10, 1));
  // Only the courtyard's concave edges along the floor and the walls can fill, never its middle.
  EXPECT_LT(solid_cells(court) - before, 18U * 18U * 10U / 4);
}

TEST(NarrowOpenings, NoReachOrNoGridChangesNothing) {
  std::vector<std::uint8_t> outside, near;
  std::vector<std::size_t> stack;
  VoxelGrid window = room(3, [](int, int, int) { return false; });
  const std::size_t before = solid_cells(window);
  EXPECT_EQ(close_narrow_openings(window, 0, outside, near, stack), 0U);
  EXPECT_EQ(solid_cells(window), before);
  VoxelGrid empty;
  EXPECT_EQ(close_narrow_openings(empty, 2, outside, near, stack), 0U);
}

// One prediction's closure with the memory, as the predictor runs it: what the closure filled
// is remembered, then what recent ones filled is filled too. Returns the cells held.
std::size_t close_with_memory(VoxelGrid& g, ClosureMemory& memory, const Normalisation& n) {
  std::vector<std::uint8_t> outside, near, filled = g.value;
  std::vector<std::size_t> stack;
  close_narrow_openings(g, 2, outside, near, stack);
  for (std::size_t i = 0; i < g.value.size(); ++i) filled[i] = g.value[i] != 0 && filled[i] == 0;
  const std::size_t held = memory.apply(g, n);
  memory.remember(g, filled, n);
  return held;
}

TEST(ClosureMemory, AWindowThatWidensForOnePredictionStaysClosedForTheNextFew) {
  const int m = 3;
  auto narrow = [&] { return room(m, [&](int i, int j, int k) { return i == m && j >= 8 + m && j < 11 + m && k >= 4 && k < 7; }); };
  // The same window two cells wider each way: wider than the 5-cell cube.
  auto wide = [&] { return room(m, [&](int i, int j, int k) { return i == m && j >= 6 + m && j < 13 + m && k >= 2 && k < 9; }); };
  const Normalisation n{Eigen::Vector3d(4, -2, 1), 2.0};  // grid units are 2 m: the memory works in metres
  ClosureMemory memory(0.25, 3);
  VoxelGrid g = narrow();
  EXPECT_EQ(close_with_memory(g, memory, n), 0U);
  EXPECT_FALSE(free_at(g, m + 10, m + 10, 6)) << "the room behind the narrow window is filled";
  // Three predictions see the window wide: the closure leaves the room open, the memory fills it.
  for (int prediction = 0; prediction < 3; ++prediction) {
    g = wide();
    EXPECT_GT(close_with_memory(g, memory, n), 1000U) << "prediction " << prediction;
    EXPECT_FALSE(free_at(g, m + 10, m + 10, 6)) << "prediction " << prediction;
  }
  // Open for longer than the hold: the planner may go in.
  g = wide();
  EXPECT_EQ(close_with_memory(g, memory, n), 0U);
  EXPECT_TRUE(free_at(g, m + 10, m + 10, 6));
  EXPECT_EQ(memory.size(), 0U);
}

TEST(ClosureMemory, HoldsInTheWorldWhateverTheNextGrid) {
  // The next request's grid is offset by 3 cells and twice as coarse (its own normalisation):
  // the memory fills the cells whose centres lie in the room it remembers.
  const int m = 3;
  VoxelGrid g = room(m, [&](int i, int j, int k) { return i == m && j >= 8 + m && j < 11 + m && k >= 4 && k < 7; });
  ClosureMemory memory(0.25, 3);
  const Normalisation n{Eigen::Vector3d::Zero(), 1.0};
  close_with_memory(g, memory, n);
  VoxelGrid coarse;
  coarse.reset(Eigen::Vector3f(-0.75F, -0.75F, 0.0F), 0.5F, 16, 16, 8);
  EXPECT_GT(memory.apply(coarse, n), 100U);
  // The room's middle, (m + 10) * 0.25 m = 3.25 m: coarse cell (8, 8, 3) holds it.
  EXPECT_NE(coarse.at(8, 8, 3), 0);
  EXPECT_EQ(coarse.at(0, 0, 7), 0) << "outside the room: nothing held";
}

}  // namespace
}  // namespace flyco::prediction
