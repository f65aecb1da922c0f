// SPDX-License-Identifier: Apache-2.0
// Turns a structure from ../shared/data into the closed two-manifold surface the global planner
// takes (what a perfect surface predictor would deliver: the outside of the structure), and
// writes it as OBJ. The meshes there are triangle soups with holes, T-junctions and interior
// floors, and the FC-Planner scenes are point clouds; CGAL's 3D alpha wrapping gives a
// watertight, oriented wrap of either, and its edge-collapse simplification brings the face
// count down to what one planning cycle handles.
//
//   make_closed_mesh <in.obj|in.pcd> <out.obj> <alpha m> <offset m> <max edges>
//
// The committed meshes in tests/data/closed/ were made with it; SOURCE.txt there has the commands.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/alpha_wrap_3.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "flyco/hal/sim/world.hpp"
#include "flyco/planning/point_kd_tree.hpp"
#include "pcd_points.hpp"

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s <in.obj|in.pcd> <out.obj> <alpha m> <offset m> <max edges>\n", argv[0]);
    return 2;
  }
  const std::string in = argv[1], out = argv[2];
  const double alpha = std::stod(argv[3]), offset = std::stod(argv[4]);
  const auto max_edges = std::size_t(std::stoul(argv[5]));
  const auto t0 = std::chrono::steady_clock::now();
  Mesh wrap;
  if (ends_with(in, ".pcd")) {
    std::vector<Eigen::Vector3f> cloud;
    std::string error;
    if (!flyco::bench::read_pcd_xyz(in, cloud, error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    std::vector<Point> points;
    for (const auto& p : cloud) points.emplace_back(p.x(), p.y(), p.z());
    // The wrap needs alpha above the sampling gap, or it shrinks onto each point on its own.
    flyco::planning::PointKdTree tree;
    tree.build(cloud);
    std::vector<float> gaps;
    std::vector<std::uint32_t> near;
    for (std::size_t i = 0; i < cloud.size(); i += 17) {
      float r = 0.05F;
      for (near.clear(); near.size() < 2 && r < 100; r *= 1.5F) tree.within(cloud[i], r, near);
      gaps.push_back(r / 1.5F);
    }
    std::nth_element(gaps.begin(), gaps.begin() + std::ptrdiff_t(gaps.size() / 2), gaps.end());
    std::printf("%s: %zu points, median spacing about %.2f m\n", in.c_str(), cloud.size(), double(gaps[gaps.size() / 2]));
    CGAL::alpha_wrap_3(points, alpha, offset, wrap);
  } else {
    flyco::hal::sim::World world;
    std::uint32_t id = 0;
    const auto loaded = world.load_mesh(in, "structure", flyco::hal::sim::ObjectRole::kTarget, {}, id);
    if (!loaded.is_ok()) {
      std::fprintf(stderr, "%s\n", loaded.message().c_str());
      return 1;
    }
    const auto& m = world.object(id)->mesh;
    std::vector<Point> points;
    for (const auto& v : m.vertices) points.emplace_back(v[0], v[1], v[2]);
    std::vector<std::array<std::size_t, 3>> faces;
    for (const auto& t : m.triangles) faces.push_back({t[0], t[1], t[2]});
    CGAL::alpha_wrap_3(points, faces, alpha, offset, wrap);
  }
  namespace sms = CGAL::Surface_mesh_simplification;
  if (wrap.number_of_edges() > max_edges) {
    sms::Count_stop_predicate<Mesh> stop(max_edges);
    sms::edge_collapse(wrap, stop);
    wrap.collect_garbage();
  }
  if (!CGAL::is_closed(wrap)) {
    std::fprintf(stderr, "%s: the wrap is not closed\n", in.c_str());
    return 1;
  }
  if (!CGAL::Polygon_mesh_processing::is_outward_oriented(wrap)) CGAL::Polygon_mesh_processing::reverse_face_orientations(wrap);
  std::ofstream file(out);
  file << "# closed wrap of " << in << " (alpha " << alpha << " m, offset " << offset << " m), made by make_closed_mesh\n";
  file.precision(7);
  for (const auto v : wrap.vertices()) {
    const Point& p = wrap.point(v);
    file << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  for (const auto f : wrap.faces()) {
    file << 'f';
    for (const auto v : CGAL::vertices_around_face(wrap.halfedge(f), wrap)) file << ' ' << (std::size_t(v) + 1);
    file << '\n';
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %zu vertices, %zu triangles, %.1f m^2, %.2f s\n", out.c_str(), std::size_t(wrap.number_of_vertices()),
              std::size_t(wrap.number_of_faces()), CGAL::Polygon_mesh_processing::area(wrap), seconds);
  return file ? 0 : 1;
}
