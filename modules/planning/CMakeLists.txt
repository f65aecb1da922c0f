# SPDX-License-Identifier: Apache-2.0
# planning: global/ (coverage route on the predicted mesh, 1 Hz) and local/ (trajectory, 20 Hz).
flyco_library(planning_global SOURCES global/src/atsp.cpp global/src/surface_mesh.cpp INCLUDE global/include
              DEPS flyco::platform Eigen3::Eigen)
target_compile_options(flyco_planning_global PRIVATE $<$<CONFIG:Debug>:-O1>)
