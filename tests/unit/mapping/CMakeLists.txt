# SPDX-License-Identifier: Apache-2.0
flyco_test(mapping_unit_tests
  SOURCES test_occupancy_map.cpp test_distance_field.cpp test_target_map.cpp test_pose_history.cpp
          test_scan_assembler.cpp test_clearance_export.cpp test_unseen_obstacles.cpp test_seen_free_grid.cpp
  DEPS flyco::mapping LABELS cross mapping)
if(TARGET mapping_unit_tests)
  target_compile_options(mapping_unit_tests PRIVATE $<$<CONFIG:Debug>:-O1>)
endif()
if(TARGET flyco_mapping_octomap)
  flyco_test(mapping_octomap_tests SOURCES test_mission_octree.cpp DEPS flyco::mapping_octomap ${OCTOMAP_LIBRARIES}
             LABELS mapping)
endif()
