# SPDX-License-Identifier: Apache-2.0
flyco_test(planning_unit_tests SOURCES test_atsp.cpp test_surface_mesh.cpp DEPS flyco::planning_global LABELS cross planning)
if(TARGET planning_unit_tests)
  target_compile_options(planning_unit_tests PRIVATE $<$<CONFIG:Debug>:-O1>)
endif()
