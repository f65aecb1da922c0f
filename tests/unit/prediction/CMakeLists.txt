# SPDX-License-Identifier: Apache-2.0
flyco_test(prediction_unit_tests
           SOURCES test_wire_codec.cpp test_request_builder.cpp test_geometric_predictor.cpp test_prediction_client.cpp
           DEPS flyco::prediction flyco::planning_global LABELS prediction)
target_include_directories(prediction_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
