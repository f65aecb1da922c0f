# SPDX-License-Identifier: Apache-2.0
if(TARGET flyco_perception)
  flyco_test(perception_unit_tests
             SOURCES test_memory_and_tracking.cpp test_geometric_clusters.cpp test_cross_modal_refiner.cpp
                     test_camera_and_buffer.cpp
             DEPS flyco::perception_sim flyco::opencv_imgproc LABELS perception threads)
  target_compile_options(perception_unit_tests PRIVATE $<$<CONFIG:Debug>:-O1>)
  target_include_directories(perception_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endif()
if(TARGET flyco_perception_dnn)
  flyco_test(perception_dnn_tests SOURCES test_dnn_segmenter.cpp DEPS flyco::perception_dnn flyco::opencv_imgproc
             LABELS perception)
  target_include_directories(perception_dnn_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endif()
