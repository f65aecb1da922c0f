# SPDX-License-Identifier: Apache-2.0
flyco_test(planning_unit_tests
           SOURCES test_atsp.cpp test_surface_mesh.cpp test_configuration_space.cpp test_global_planner.cpp test_minco.cpp test_grid_astar.cpp test_trajectory_cost.cpp test_lbfgs.cpp test_local_planner.cpp test_local_trajectory.cpp test_local_planning_stage.cpp test_camera_coverage_record.cpp test_point_kd_tree.cpp test_cell_thinner.cpp test_seeable_surface.cpp test_smoothed_normals.cpp test_surface_change.cpp test_new_surface_hold.cpp test_route_planning.cpp test_reachable_space.cpp
           DEPS flyco::planning_global flyco::planning_local LABELS cross planning threads TIMEOUT 300)
if(TARGET planning_unit_tests)
  target_compile_options(planning_unit_tests PRIVATE $<$<CONFIG:Debug>:-O1>)
  target_include_directories(planning_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endif()
# Its own binary: it replaces the global operator new to count allocations. Not under the
# sanitizers, which bring their own allocator.
if(NOT FLYCO_SANITIZE)
  flyco_test(local_planning_allocation_tests SOURCES test_local_planning_allocations.cpp
             DEPS flyco::planning_local LABELS cross planning)
  target_include_directories(local_planning_allocation_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endif()
