# SPDX-License-Identifier: Apache-2.0
flyco_test(prediction_unit_tests
           SOURCES test_wire_codec.cpp test_request_builder.cpp test_geometric_predictor.cpp
           DEPS flyco::prediction flyco::planning_global LABELS prediction)
