# SPDX-License-Identifier: Apache-2.0
# common: small geometry the stages share (no state, no threads), so that no module reaches into
# another's internals for it.
flyco_library(common_geometry SOURCES src/farthest_point_sampling.cpp src/main_parts.cpp DEPS Eigen3::Eigen)
# topics: plain data the stages hand each other (the mapping stage's clearance grid for the
# local planner).
flyco_library(common_topics SOURCES src/clearance_grid.cpp DEPS Eigen3::Eigen)
