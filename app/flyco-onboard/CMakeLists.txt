# SPDX-License-Identifier: Apache-2.0
# flyco-onboard: the drone's composition root. The library holds everything but main() so that
# tests can check the thread table and the parameter blocks without starting the app.
flyco_library(onboard_app
  SOURCES
    health_monitor.cpp
    onboard_params.cpp
    topology.cpp
    cli.cpp
    onboard_app.cpp
  INCLUDE .
  DEPS flyco::platform)

flyco_executable(flyco-onboard SOURCES main.cpp DEPS flyco::onboard_app)
