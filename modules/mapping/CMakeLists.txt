# SPDX-License-Identifier: Apache-2.0
# mapping: labeled occupancy around the drone and its incremental distance field (the target
# map and the OctoMap export follow).
flyco_library(mapping SOURCES src/occupancy_map.cpp src/distance_field.cpp DEPS Eigen3::Eigen)
# Voxel loops over Eigen types are ~100x slower unoptimised; build them with -O1 even in Debug
# (as ASan recommends anyway) so the tests, sanitizer runs and qemu runs stay quick.
target_compile_options(flyco_mapping PRIVATE $<$<CONFIG:Debug>:-O1>)
