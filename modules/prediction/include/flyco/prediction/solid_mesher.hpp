// SPDX-License-Identifier: Apache-2.0
#pragma once
// A watertight mesh of a voxel solid, as the global planner requires (a closed two-manifold
// with outward counter-clockwise triangles; planning/surface_mesh.hpp).
//
// Surface nets: one vertex per cube of eight cell centres that the surface crosses, one quad
// per pair of neighbouring cells of which one is solid, joining the four cubes around that
// pair. Every quad edge then has exactly two quads unless a 2 x 2 square of cells is solid on
// one diagonal only; such squares are filled first, so the result is manifold by construction.
// Vertices start at the mean of their cube's crossings (edge midpoints) and are relaxed by a
// few Laplacian steps kept inside their own cube, which rounds staircases without letting the
// surface fold. Written here rather than taken from a library: PCL and VTK mesh points or
// scalar fields without this guarantee, and the method is short.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "flyco/prediction/voxel_grid.hpp"

namespace flyco::prediction {

struct SolidMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

struct SolidMesherConfig {
  int smoothing_steps = 3;
};

// Fills the cells that would make the surface non-manifold (see above); `solid` cells are
// nonzero. Returns how many cells it added.
std::size_t fill_diagonal_squares(VoxelGrid& solid);

// Fills the empty cells that the box's outside cannot reach through empty cells (enclosed
// cavities), so that only the outer surface, the one a camera can scan, is meshed. Returns how
// many; `reached` and `stack` are working memory.
std::size_t fill_enclosed_cavities(VoxelGrid& solid, std::vector<std::uint8_t>& reached, std::vector<std::size_t>& stack);

// Fills the empty cells that a cube of (2 * reach + 1) cells cannot get to from the box's
// outside through empty cells, nor touch from where it can: a room seen through a window, a
// hall through a door narrower than the cube, the innermost corner of a nook. This is a
// morphological closing of the solid, for the planner's mesh: a viewpoint, which keeps its
// safe distance from the surface, cannot enter such space, and cameras outside see no more of
// its inner walls than of a closed facade. Returns how many cells it filled; `outside`, `near`
// and `stack` are working memory.
std::size_t close_narrow_openings(VoxelGrid& solid, int reach, std::vector<std::uint8_t>& outside, std::vector<std::uint8_t>& near,
                                  std::vector<std::size_t>& stack);

// Working memory of mesh_solid, kept by a caller that meshes often so that the megabyte-size
// buffers are not allocated (and page-faulted in) every time.
struct SolidMesherScratch {
  std::vector<std::int32_t> vertex_of;
  std::vector<std::uint8_t> padded;
  std::vector<Eigen::Vector3i> cube_of_vertex;
  std::vector<std::array<std::uint32_t, 4>> quads;
  std::vector<std::vector<std::uint32_t>> neighbours;
  std::vector<Eigen::Vector3f> next;
};

// The surface of the nonzero cells of `solid` (after fill_diagonal_squares). Cells on the
// box's border count as outside beyond it, so the surface always closes.
void mesh_solid(const VoxelGrid& solid, SolidMesh& out, const SolidMesherConfig& config = {},
                SolidMesherScratch* scratch = nullptr);

}  // namespace flyco::prediction
