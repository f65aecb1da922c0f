# SPDX-License-Identifier: Apache-2.0
# flyco-ground: the ground station's prediction service over the 4G link (host builds).
flyco_library(ground_service SOURCES ground_service.cpp INCLUDE . DEPS flyco::prediction flyco::platform_dds)
flyco_executable(flyco-ground SOURCES main.cpp DEPS flyco::ground_service flyco::prediction_dds flyco::prediction_onnx)
