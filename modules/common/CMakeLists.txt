# SPDX-License-Identifier: Apache-2.0
# common: small geometry the stages share (no state, no threads), so that no module reaches into
# another's internals for it.
flyco_library(common_geometry SOURCES src/farthest_point_sampling.cpp DEPS Eigen3::Eigen)
