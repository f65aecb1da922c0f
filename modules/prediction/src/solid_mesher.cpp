// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/solid_mesher.hpp"

#include <algorithm>

namespace flyco::prediction {

std::size_t fill_diagonal_squares(VoxelGrid& s) {
  auto on = [&](int i, int j, int k) { return s.get(i, j, k) != 0; };
  // The three axis planes: (u, v) steps of a 2 x 2 square.
  static constexpr int kSteps[3][2][3] = {{{1, 0, 0}, {0, 1, 0}}, {{0, 1, 0}, {0, 0, 1}}, {{0, 0, 1}, {1, 0, 0}}};
  std::size_t added = 0;
  std::vector<Eigen::Vector3i> filled, next;
  // Fixes the square with lower corner (i, j, k) in plane `p`; records cells it fills.
  auto fix = [&](int i, int j, int k, int p, std::vector<Eigen::Vector3i>& out) {
    const int* u = kSteps[p][0];
    const int* v = kSteps[p][1];
    const int i3 = i + u[0] + v[0], j3 = j + u[1] + v[1], k3 = k + u[2] + v[2];
    if (i < 0 || j < 0 || k < 0 || !s.inside(i3, j3, k3)) return;
    const Eigen::Vector3i a(i, j, k), b(i + u[0], j + u[1], k + u[2]), c(i + v[0], j + v[1], k + v[2]), d(i3, j3, k3);
    const bool sa = on(a.x(), a.y(), a.z()), sb = on(b.x(), b.y(), b.z()), sc = on(c.x(), c.y(), c.z()), sd = on(d.x(), d.y(), d.z());
    if (sa && sd && !sb && !sc) {
      s.at(b.x(), b.y(), b.z()) = 1;
      s.at(c.x(), c.y(), c.z()) = 1;
      out.push_back(b);
      out.push_back(c);
    } else if (sb && sc && !sa && !sd) {
      s.at(a.x(), a.y(), a.z()) = 1;
      s.at(d.x(), d.y(), d.z()) = 1;
      out.push_back(a);
      out.push_back(d);
    }
  };
  // One full pass over raw indices (the hot loop: every square of the box), then only the
  // squares that touch a cell the previous pass filled.
  const std::ptrdiff_t sx = 1, sy = s.nx, sz = std::ptrdiff_t(s.nx) * s.ny;
  const std::ptrdiff_t stride[3][2] = {{sx, sy}, {sy, sz}, {sz, sx}};
  for (int p = 0; p < 3; ++p) {
    const int* u = kSteps[p][0];
    const int* v = kSteps[p][1];
    const std::ptrdiff_t du = stride[p][0], dv = stride[p][1];
    for (int k = 0; k + u[2] + v[2] < s.nz; ++k)
      for (int j = 0; j + u[1] + v[1] < s.ny; ++j) {
        const std::uint8_t* row = s.value.data() + s.index(0, j, k);
        for (int i = 0; i + u[0] + v[0] < s.nx; ++i) {
          const std::uint8_t* c = row + i;
          const bool a = c[0] != 0, d = c[du + dv] != 0;
          if (a == d && (c[du] != 0) == (c[dv] != 0) && a != (c[du] != 0)) fix(i, j, k, p, filled);
        }
      }
  }
  while (!filled.empty()) {
    added += filled.size();
    next.clear();
    for (const auto& c : filled) {
      for (int p = 0; p < 3; ++p) {
        const int* u = kSteps[p][0];
        const int* v = kSteps[p][1];
        for (int du = -1; du <= 0; ++du)
          for (int dv = -1; dv <= 0; ++dv) fix(c.x() + du * u[0] + dv * v[0], c.y() + du * u[1] + dv * v[1], c.z() + du * u[2] + dv * v[2], p, next);
      }
    }
    filled.swap(next);
  }
  return added;
}

std::size_t fill_enclosed_cavities(VoxelGrid& s, std::vector<std::uint8_t>& reached, std::vector<std::size_t>& stack) {
  reached.assign(s.value.size(), 0);
  stack.clear();
  auto seed = [&](std::size_t idx) {
    if (s.value[idx] == 0 && reached[idx] == 0) {
      reached[idx] = 1;
      stack.push_back(idx);
    }
  };
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        if (i == 0 || j == 0 || k == 0 || i == s.nx - 1 || j == s.ny - 1 || k == s.nz - 1) seed(s.index(i, j, k));
      }
  while (!stack.empty()) {
    const std::size_t idx = stack.back();
    stack.pop_back();
    s.for_each_face_neighbour(idx, seed);
  }
  std::size_t filled = 0;
  for (std::size_t idx = 0; idx < s.value.size(); ++idx) {
    if (s.value[idx] == 0 && reached[idx] == 0) {
      s.value[idx] = 1;
      ++filled;
    }
  }
  return filled;
}

namespace {

// Grows the nonzero cells of `mask` (nx x ny x nz, row-major like VoxelGrid) by `reach` cells
// along each axis in turn: a cube, in three passes of a running count. `line` is one axis's
// copy of the values before its pass.
void dilate_by_cube(std::vector<std::uint8_t>& mask, int nx, int ny, int nz, int reach, std::vector<std::uint8_t>& line) {
  const int size[3] = {nx, ny, nz};
  const std::size_t stride[3] = {1, std::size_t(nx), std::size_t(nx) * std::size_t(ny)};
  for (int axis = 0; axis < 3; ++axis) {
    const int n = size[axis];
    const int a = axis == 0 ? 1 : 0, b = axis == 2 ? 1 : 2;  // the other two axes
    line.resize(std::size_t(n));
    for (int v = 0; v < size[b]; ++v) {
      for (int u = 0; u < size[a]; ++u) {
        const std::size_t base = std::size_t(u) * stride[a] + std::size_t(v) * stride[b];
        for (int t = 0; t < n; ++t) line[std::size_t(t)] = mask[base + std::size_t(t) * stride[axis]];
        // count: set cells of line within [t - reach, t + reach].
        int count = 0;
        for (int t = 0; t <= std::min(reach, n - 1); ++t) count += line[std::size_t(t)] != 0;
        for (int t = 0; t < n; ++t) {
          mask[base + std::size_t(t) * stride[axis]] = count > 0 ? 1 : 0;
          if (t + reach + 1 < n) count += line[std::size_t(t + reach + 1)] != 0;
          if (t - reach >= 0) count -= line[std::size_t(t - reach)] != 0;
        }
      }
    }
  }
}

}  // namespace

std::size_t close_narrow_openings(VoxelGrid& s, int reach, std::vector<std::uint8_t>& outside, std::vector<std::uint8_t>& near,
                                  std::vector<std::size_t>& stack) {
  if (reach <= 0 || s.value.empty()) return 0;
  // Worked on a copy padded with reach + 1 empty cells on every side: beyond the box is open
  // sky, and a box drawn tight around the target must not keep the cube from its walls.
  const int pad = reach + 1;
  const int px = s.nx + 2 * pad, py = s.ny + 2 * pad, pz = s.nz + 2 * pad;
  auto padded = [&](int i, int j, int k) { return (std::size_t(k + pad) * std::size_t(py) + std::size_t(j + pad)) * std::size_t(px) + std::size_t(i + pad); };
  near.assign(std::size_t(px) * std::size_t(py) * std::size_t(pz), 0);
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) near[padded(i, j, k)] = s.at(i, j, k) != 0 ? 1 : 0;
  // Where the cube's centre may be: no solid cell within `reach` along any axis.
  std::vector<std::uint8_t> line;
  dilate_by_cube(near, px, py, pz, reach, line);
  // Every centre reachable from the padded border.
  VoxelGrid shape;  // only for its neighbour walk
  shape.nx = px;
  shape.ny = py;
  shape.nz = pz;
  outside.assign(near.size(), 0);
  stack.clear();
  auto seed = [&](std::size_t idx) {
    if (near[idx] == 0 && outside[idx] == 0) {
      outside[idx] = 1;
      stack.push_back(idx);
    }
  };
  seed(0);  // a corner of the padding: the padding is one connected shell of free centres
  while (!stack.empty()) {
    const std::size_t idx = stack.back();
    stack.pop_back();
    shape.for_each_face_neighbour(idx, seed);
  }
  // What the cube touches from there.
  dilate_by_cube(outside, px, py, pz, reach, line);
  std::size_t filled = 0;
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        std::uint8_t& cell = s.at(i, j, k);
        if (cell == 0 && outside[padded(i, j, k)] == 0) {
          cell = 1;
          ++filled;
        }
      }
  return filled;
}

void mesh_solid(const VoxelGrid& s, SolidMesh& out, const SolidMesherConfig& config, SolidMesherScratch* scratch) {
  SolidMesherScratch local;
  SolidMesherScratch& w = scratch != nullptr ? *scratch : local;
  out.vertices.clear();
  out.triangles.clear();
  // Cube (i, j, k) has the cell centres i..i+1, j..j+1, k..k+1 as corners, for i in -1..nx-1.
  const int cx = s.nx + 1, cy = s.ny + 1, cz = s.nz + 1;
  auto cube_index = [&](int i, int j, int k) { return (std::size_t(k + 1) * cy + (j + 1)) * cx + (i + 1); };
  std::vector<std::int32_t>& vertex_of = w.vertex_of;
  vertex_of.assign(std::size_t(cx) * cy * cz, -1);
  std::vector<Eigen::Vector3i>& cube_of_vertex = w.cube_of_vertex;
  cube_of_vertex.clear();
  // A copy with one empty cell of padding on every side: corner reads without bounds checks.
  const int px = s.nx + 2, py = s.ny + 2, pz = s.nz + 2;
  std::vector<std::uint8_t>& padded = w.padded;
  padded.assign(std::size_t(px) * py * pz, 0);
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) padded[(std::size_t(k + 1) * py + (j + 1)) * px + (i + 1)] = s.at(i, j, k) != 0 ? 1 : 0;
  auto on = [&](int i, int j, int k) { return padded[(std::size_t(k + 1) * py + (j + 1)) * px + (i + 1)] != 0; };

  for (int k = -1; k < s.nz; ++k) {
    for (int j = -1; j < s.ny; ++j) {
      for (int i = -1; i < s.nx; ++i) {
        const std::uint8_t* base = &padded[(std::size_t(k + 1) * py + (j + 1)) * px + (i + 1)];
        const std::size_t dy = std::size_t(px), dz = std::size_t(px) * py;
        const int solid = base[0] + base[1] + base[dy] + base[dy + 1] + base[dz] + base[dz + 1] + base[dz + dy] + base[dz + dy + 1];
        if (solid == 0 || solid == 8) continue;
        // Mean of the crossing edges' midpoints.
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        int n = 0;
        for (int c = 0; c < 8; ++c) {
          const int a[3] = {i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)};
          for (int axis = 0; axis < 3; ++axis) {
            if (((c >> axis) & 1) != 0) continue;  // each edge once, from its lower corner
            int b[3] = {a[0], a[1], a[2]};
            ++b[axis];
            if (on(a[0], a[1], a[2]) != on(b[0], b[1], b[2])) {
              sum += 0.5F * (s.centre(a[0], a[1], a[2]) + s.centre(b[0], b[1], b[2]));
              ++n;
            }
          }
        }
        vertex_of[cube_index(i, j, k)] = std::int32_t(out.vertices.size());
        out.vertices.push_back(sum / float(n));
        cube_of_vertex.emplace_back(i, j, k);
      }
    }
  }

  std::vector<std::array<std::uint32_t, 4>>& quads = w.quads;
  quads.clear();
  auto add_quad = [&](const Eigen::Vector3i (&c)[4], bool flip) {
    std::array<std::uint32_t, 4> q{};
    for (int n = 0; n < 4; ++n) q[std::size_t(n)] = std::uint32_t(vertex_of[cube_index(c[n].x(), c[n].y(), c[n].z())]);
    if (flip) std::swap(q[1], q[3]);
    quads.push_back(q);
  };
  for (int k = -1; k < s.nz; ++k) {
    for (int j = -1; j < s.ny; ++j) {
      for (int i = -1; i < s.nx; ++i) {
        const bool here = on(i, j, k);
        // x: cells (i, j, k) - (i + 1, j, k); the cubes around that edge; outward +x when here.
        if (j >= 0 && k >= 0 && here != on(i + 1, j, k)) {
          const Eigen::Vector3i c[4] = {{i, j - 1, k - 1}, {i, j, k - 1}, {i, j, k}, {i, j - 1, k}};
          add_quad(c, !here);
        }
        if (i >= 0 && k >= 0 && here != on(i, j + 1, k)) {
          const Eigen::Vector3i c[4] = {{i - 1, j, k - 1}, {i - 1, j, k}, {i, j, k}, {i, j, k - 1}};
          add_quad(c, !here);
        }
        if (i >= 0 && j >= 0 && here != on(i, j, k + 1)) {
          const Eigen::Vector3i c[4] = {{i - 1, j - 1, k}, {i, j - 1, k}, {i, j, k}, {i - 1, j, k}};
          add_quad(c, !here);
        }
      }
    }
  }

  // Relaxation inside each vertex's cube.
  if (config.smoothing_steps > 0) {
    std::vector<std::vector<std::uint32_t>>& neighbours = w.neighbours;
    if (neighbours.size() < out.vertices.size()) neighbours.resize(out.vertices.size());
    for (std::size_t v = 0; v < out.vertices.size(); ++v) neighbours[v].clear();
    for (const auto& q : quads) {
      for (int n = 0; n < 4; ++n) neighbours[q[std::size_t(n)]].push_back(q[std::size_t((n + 1) % 4)]);
      for (int n = 0; n < 4; ++n) neighbours[q[std::size_t((n + 1) % 4)]].push_back(q[std::size_t(n)]);
    }
    std::vector<Eigen::Vector3f>& next = w.next;
    next.resize(out.vertices.size());
    for (int step = 0; step < config.smoothing_steps; ++step) {
      for (std::size_t v = 0; v < out.vertices.size(); ++v) {
        Eigen::Vector3f m = Eigen::Vector3f::Zero();
        for (std::uint32_t n : neighbours[v]) m += out.vertices[n];
        m /= float(std::max<std::size_t>(1, neighbours[v].size()));
        const Eigen::Vector3i& c = cube_of_vertex[v];
        // Kept a little inside its cube: two vertices clamped onto the face or corner their
        // cubes share would coincide and leave a triangle of zero area.
        const Eigen::Vector3f lo = s.centre(c.x(), c.y(), c.z()) + Eigen::Vector3f::Constant(0.02F * s.cell),
                              hi = lo + Eigen::Vector3f::Constant(0.96F * s.cell);
        next[v] = 0.5F * out.vertices[v] + 0.5F * m.cwiseMax(lo).cwiseMin(hi);
      }
      out.vertices.swap(next);
    }
  }

  out.triangles.reserve(quads.size() * 2);
  for (const auto& q : quads) {
    const auto& v = out.vertices;
    // Split along the shorter diagonal: flatter, better-shaped triangles.
    if ((v[q[0]] - v[q[2]]).squaredNorm() <= (v[q[1]] - v[q[3]]).squaredNorm()) {
      out.triangles.push_back({q[0], q[1], q[2]});
      out.triangles.push_back({q[0], q[2], q[3]});
    } else {
      out.triangles.push_back({q[0], q[1], q[3]});
      out.triangles.push_back({q[1], q[2], q[3]});
    }
  }
}

}  // namespace flyco::prediction
