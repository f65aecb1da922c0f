# SPDX-License-Identifier: Apache-2.0
# planning: global/ (coverage route on the predicted mesh, 1 Hz) and local/ (trajectory, 20 Hz).
flyco_library(planning_global
  SOURCES
    global/src/atsp.cpp
    global/src/surface_mesh.cpp
    global/src/triangle_bvh.cpp
    global/src/point_kd_tree.cpp
    global/src/cell_thinner.cpp
    global/src/inside_tests.cpp
    global/src/camera_model.cpp
    global/src/viewpoint_generation.cpp
    global/src/smoothed_normals.cpp
    global/src/viewpoint_selection.cpp
    global/src/route_planning.cpp
    global/src/route_roadmap.cpp
    global/src/global_planner.cpp
    global/src/global_planning_stage.cpp
    global/src/camera_coverage_record.cpp
    global/src/missed_target_record.cpp
    global/src/surface_change.cpp
    global/src/reachable_space.cpp
  INCLUDE global/include
  DEPS flyco::platform flyco::common_topics Eigen3::Eigen
  PRIVATE_DEPS flyco::common_geometry flyco_nanoflann)
target_compile_options(flyco_planning_global PRIVATE $<$<CONFIG:Debug>:-O1>)
flyco_library(planning_local
  SOURCES
    local/src/banded_lu.cpp
    local/src/minco_snap.cpp
    local/src/grid_astar.cpp
    local/src/trajectory_cost.cpp
    local/src/lbfgs.cpp
    local/src/local_planner.cpp
    local/src/local_trajectory.cpp
    local/src/local_planning_stage.cpp
    local/src/camera_lever_arm.cpp
  INCLUDE local/include
  DEPS flyco::planning_global flyco::platform flyco::common_topics Eigen3::Eigen)
target_compile_options(flyco_planning_local PRIVATE $<$<CONFIG:Debug>:-O1>)
