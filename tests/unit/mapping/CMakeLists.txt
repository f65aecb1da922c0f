# SPDX-License-Identifier: Apache-2.0
flyco_test(mapping_unit_tests SOURCES test_occupancy_map.cpp test_distance_field.cpp DEPS flyco::mapping LABELS cross mapping)
if(TARGET mapping_unit_tests)
  target_compile_options(mapping_unit_tests PRIVATE $<$<CONFIG:Debug>:-O1>)
endif()
