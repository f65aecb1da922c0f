// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/surface_change.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::planning {
namespace {

// Mean distance of `samples` to the surface `to`, each capped.
double mean_distance_to(const std::vector<Eigen::Vector3f>& samples, const TriangleBvh& to, float cap) {
  double sum = 0;
  for (const Eigen::Vector3f& p : samples) sum += double(std::min(to.closest(p, cap).distance, cap));
  return sum / double(samples.size());
}

bool usable(const SampledSurface& s) {
  return s.samples != nullptr && s.triangles != nullptr && !s.samples->empty() && !s.triangles->empty();
}

}  // namespace

float surface_change(const SampledSurface& a, const SampledSurface& b, float cap) {
  if (!usable(a) || !usable(b) || !(cap > 0)) return std::nanf("");
  return float(0.5 * (mean_distance_to(*a.samples, *b.triangles, cap) + mean_distance_to(*b.samples, *a.triangles, cap)));
}

void thin_samples(const std::vector<Eigen::Vector3f>& points, std::size_t n, std::vector<Eigen::Vector3f>& out) {
  out.clear();
  const std::size_t stride = std::max<std::size_t>(1, n > 0 ? points.size() / n : points.size());
  for (std::size_t i = 0; i < points.size(); i += stride) out.push_back(points[i]);
}

}  // namespace flyco::planning
