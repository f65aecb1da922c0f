# SPDX-License-Identifier: Apache-2.0
flyco_test(mapping_unit_tests SOURCES test_occupancy_map.cpp DEPS flyco::mapping LABELS cross mapping)
