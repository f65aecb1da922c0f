# SPDX-License-Identifier: Apache-2.0
flyco_test(prediction_unit_tests
           SOURCES test_wire_codec.cpp test_request_builder.cpp test_main_parts.cpp test_narrow_openings.cpp test_geometric_predictor.cpp test_masked_top.cpp test_rise_persistence.cpp test_view_spread_frames.cpp test_prediction_client.cpp
                   test_ground_telemetry.cpp
           DEPS flyco::prediction flyco::planning_global flyco::zstd flyco::opencv_imgcodecs LABELS prediction)
target_include_directories(prediction_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(prediction_unit_tests PRIVATE FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET flyco_prediction_onnx)
  flyco_test(prediction_onnx_tests SOURCES test_onnx_predictor.cpp DEPS flyco::prediction_onnx flyco::planning_global
             LABELS prediction)
  target_include_directories(prediction_onnx_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endif()
