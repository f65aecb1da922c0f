# SPDX-License-Identifier: Apache-2.0
# flyco-sim: the onboard drivers against a simulated scene in lockstep (hal/sim).
flyco_library(sim_stack SOURCES check_flight.cpp scan_loop.cpp mission_runner.cpp return_height.cpp survey_route.cpp height_field_model.cpp frontier_explorer.cpp planner_camera.cpp prediction_scorer.cpp delivery_evaluation.cpp INCLUDE .
  DEPS flyco::hal_sim flyco::hal_socketcan flyco::mapping flyco::perception_sim flyco::planning_local flyco::control
       flyco::prediction flyco::mission flyco::ground_responder flyco::planning_global flyco::delivery)
flyco_executable(flyco-sim SOURCES main.cpp scan_mission.cpp scene_setup.cpp scan_report.cpp mission_report.cpp scene_seed.cpp truth_predictor.cpp route_record.cpp route_targets_record.cpp coverage_targets_record.cpp
  DEPS flyco::sim_stack flyco::mapping_octomap flyco::delivery flyco::planning_global flyco::opencv_imgcodecs flyco::opencv_imgproc flyco::opencv_core)
target_compile_definitions(flyco-sim PRIVATE
  FLYCO_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/hal/sim/scenes/default/scene.toml")
