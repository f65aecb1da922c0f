# SPDX-License-Identifier: Apache-2.0
# control: trajectory tracking by PID with a linear extended state observer (paper, "PID + ESO")
# to velocity and yaw-rate commands for the flight controller and angles for the gimbal; the
# 50-100 Hz runtime wrapper with its watchdog and its last check before anything reaches the HAL.
flyco_library(control
  SOURCES
    src/linear_eso.cpp
    src/pid_axis.cpp
    src/trajectory_tracker.cpp
    src/control_stage.cpp
  DEPS flyco::planning_local flyco::platform flyco::hal Eigen3::Eigen)
