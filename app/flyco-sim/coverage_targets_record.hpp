// SPDX-License-Identifier: Apache-2.0
#pragma once
// Research record, off unless flyco-sim --record-coverage: the last prediction's coverage
// targets that the completion measure counts, each with the views the onboard camera record
// credits it with (planning::CameraCoverageRecord::views_of), as `coverage_targets.csv` in the
// delivery. Set against the evaluation's missed cells (plots/missed_points.csv), it tells the
// surface the onboard estimate counted seen twice while the delivered images saw it once from
// the surface it knew was short, and from the surface no target stood near (not predicted).
// Written once, after the flight.
#include <filesystem>

#include "flyco/planning/camera_coverage_record.hpp"
#include "flyco/planning/viewpoint_generation.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::sim_app {

platform::Status write_coverage_targets(const std::filesystem::path& file, const planning::CoverageTargets& targets,
                                        const planning::CameraCoverageRecord& record);

}  // namespace flyco::sim_app
