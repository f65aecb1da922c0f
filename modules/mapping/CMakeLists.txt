# SPDX-License-Identifier: Apache-2.0
# mapping: labeled occupancy around the drone (the incremental ESDF and the target map follow).
flyco_library(mapping SOURCES src/occupancy_map.cpp DEPS Eigen3::Eigen)
