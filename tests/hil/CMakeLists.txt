# SPDX-License-Identifier: Apache-2.0
# Hardware-in-the-loop: real drivers against the simulated devices, over real sockets.
flyco_test(hil_tests
  SOURCES test_livox_udp.cpp test_gimbal_can.cpp test_sim_flight.cpp test_sim_mapping.cpp test_sim_perception.cpp test_sim_local_flight.cpp
  DEPS flyco::hal_sim flyco::hal_socketcan flyco::mapping flyco::perception_sim flyco::planning_local flyco::control
  LABELS hil threads
  TIMEOUT 300)
target_compile_definitions(hil_tests PRIVATE FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(hil_tests PRIVATE ${PROJECT_SOURCE_DIR}/app/flyco-sim ${PROJECT_SOURCE_DIR}/tests/support)
