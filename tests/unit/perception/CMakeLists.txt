# SPDX-License-Identifier: Apache-2.0
if(TARGET flyco_perception)
  flyco_test(perception_unit_tests SOURCES test_memory_and_tracking.cpp test_geometric_clusters.cpp
             DEPS flyco::perception flyco::opencv_imgproc LABELS perception)
  target_compile_options(perception_unit_tests PRIVATE $<$<CONFIG:Debug>:-O1>)
endif()
