# SPDX-License-Identifier: Apache-2.0
# Scenarios: modules flown through whole simulated situations (the paper's experiments).
if(TARGET flyco_perception_sim)
  flyco_test(scenario_tests SOURCES test_perception_ablation.cpp
             DEPS flyco::perception_sim flyco::hal_sim flyco::opencv_imgproc LABELS scenario TIMEOUT 600)
endif()
flyco_test(global_coverage_tests SOURCES test_global_coverage.cpp
           DEPS flyco::planning_global flyco::hal_sim LABELS scenario planning TIMEOUT 600)
if(TARGET global_coverage_tests)
  target_include_directories(global_coverage_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(global_coverage_tests PRIVATE FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(global_coverage_tests PRIVATE $<$<CONFIG:Debug>:-O1>)
endif()
