# SPDX-License-Identifier: Apache-2.0
# mapping: labeled occupancy around the drone, its incremental distance field, the target's
# mission-long map, the pose history and the deskewing scan assembler. The OctoMap export is a
# library of its own so the real-time core does not depend on OctoMap.
flyco_library(mapping
  SOURCES
    src/occupancy_map.cpp
    src/distance_field.cpp
    src/target_map.cpp
    src/pose_history.cpp
    src/scan_assembler.cpp
    src/mapping_stage.cpp
    src/clearance_export.cpp
    src/unseen_obstacles.cpp
    src/seen_free_grid.cpp
  DEPS Eigen3::Eigen flyco::platform flyco::hal flyco::common_topics)
# Voxel loops over Eigen types are ~100x slower unoptimised; build them with -O1 even in Debug
# (as ASan recommends anyway) so the tests, sanitizer runs and qemu runs stay quick.
target_compile_options(flyco_mapping PRIVATE $<$<CONFIG:Debug>:-O1>)

find_package(octomap QUIET)
if(octomap_FOUND)
  flyco_library(mapping_octomap SOURCES octomap/src/mission_octree.cpp INCLUDE octomap/include
                DEPS flyco::mapping PRIVATE_DEPS ${OCTOMAP_LIBRARIES})
  target_include_directories(flyco_mapping_octomap SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
elseif(NOT CMAKE_CROSSCOMPILING)
  message(WARNING "OctoMap not found: the mission map export (flyco::mapping_octomap) is not built")
endif()
