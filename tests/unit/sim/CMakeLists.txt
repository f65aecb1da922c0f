# SPDX-License-Identifier: Apache-2.0
flyco_test(sim_unit_tests
  SOURCES test_world.cpp test_sensors_sim.cpp test_vehicle_sim.cpp test_coverage.cpp test_scene.cpp
  DEPS flyco::hal_sim
  LABELS sim)
target_compile_definitions(sim_unit_tests PRIVATE FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
