# SPDX-License-Identifier: Apache-2.0
flyco_test(control_unit_tests
           SOURCES test_observer_and_pid.cpp test_control_stage.cpp
           DEPS flyco::control LABELS cross control)
# The closed loop against the simulator's vehicle model (host only, as the simulator is).
if(FLYCO_BUILD_SIM)
  # The wall flight replans against a blocked A* for its last seconds: about 30 s in the debug
  # build and up to a minute under ASan on a busy 2-core machine.
  flyco_test(control_sim_tests SOURCES test_closed_loop.cpp DEPS flyco::control flyco::hal_sim LABELS control sim
             TIMEOUT 180)
  target_include_directories(control_sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endif()
