# SPDX-License-Identifier: Apache-2.0
flyco_test(delivery_unit_tests
           SOURCES test_capture_policy.cpp test_colmap_model.cpp test_image_recorder.cpp test_point_cloud_ply.cpp
           DEPS flyco::delivery flyco::opencv_imgcodecs flyco::opencv_core LABELS delivery)
