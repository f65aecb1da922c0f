// SPDX-License-Identifier: Apache-2.0
#include "coverage_targets_record.hpp"

#include <cstdio>
#include <memory>

namespace flyco::sim_app {

platform::Status write_coverage_targets(const std::filesystem::path& file, const planning::CoverageTargets& targets,
                                        const planning::CameraCoverageRecord& record) {
  const auto closer = [](std::FILE* f) { std::fclose(f); };
  std::unique_ptr<std::FILE, decltype(closer)> out(std::fopen(file.c_str(), "w"), closer);
  if (!out) return platform::Status::error("cannot write " + file.string());
  bool failed = std::fputs("x,y,z,normal_x,normal_y,normal_z,area_m2,views\n", out.get()) < 0;
  for (std::size_t i = 0; i < targets.points.size() && !failed; ++i) {
    const Eigen::Vector3f& p = targets.points[i];
    const Eigen::Vector3f& n = targets.normals[i];
    failed = std::fprintf(out.get(), "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%d\n", double(p.x()), double(p.y()), double(p.z()), double(n.x()),
                          double(n.y()), double(n.z()), double(targets.areas[i]), record.views_of(p, n)) < 0;
  }
  if (failed || std::fflush(out.get()) != 0) return platform::Status::error("writing " + file.string() + " failed");
  return platform::Status::ok();
}

}  // namespace flyco::sim_app
