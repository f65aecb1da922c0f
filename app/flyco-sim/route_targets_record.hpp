// SPDX-License-Identifier: Apache-2.0
#pragma once
// Research record, off unless flyco-sim --record-route-targets: per global planning cycle,
// each viewpoint of the route and the unobserved surface points it was chosen to cover, as
// `route_targets.csv` in the delivery. It answers where a route's flight went and why: a
// viewpoint whose points lie off the true surface chases a phantom of the prediction; one whose
// points the camera saw before chases surface the coverage record lost when the prediction
// moved. Rows stream to the file as cycles end (fire station seed 1: 6 million, 260 MB), so the
// recording allocates and writes on the global thread: a benchmark run never turns it on.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "flyco/planning/global_planning_stage.hpp"
#include "flyco/platform/clock.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::sim_app {

class RouteTargetsRecord {
 public:
  platform::Status open(const std::filesystem::path& file);
  // After a cycle that planned: the stage's last plan and what its planner chose to cover.
  void add(platform::Nanos now, const planning::GlobalPlanningStage& stage);
  // Flushes and closes; the first write error since open, if any.
  platform::Status close();

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> file_;
  std::filesystem::path path_;
  bool write_failed_ = false;
};

}  // namespace flyco::sim_app
