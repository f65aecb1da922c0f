# SPDX-License-Identifier: Apache-2.0
flyco_test(mission_unit_tests
           SOURCES test_mission_state_machine.cpp test_mission_failsafes.cpp test_mission_prompt.cpp
           DEPS flyco::mission LABELS cross mission)
