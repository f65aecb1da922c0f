# SPDX-License-Identifier: Apache-2.0
# flyco-ground: the ground station's prediction service over the 4G link (host builds).
# The answer to one request, transport-free: the DDS service here and flyco-sim's in-process link.
flyco_library(ground_responder SOURCES request_responder.cpp INCLUDE . DEPS flyco::prediction)
if(TARGET flyco_prediction_dds AND TARGET flyco_prediction_onnx)
  flyco_library(ground_service SOURCES ground_service.cpp INCLUDE . DEPS flyco::ground_responder flyco::platform_dds)
  flyco_executable(flyco-ground SOURCES main.cpp DEPS flyco::ground_service flyco::prediction_dds flyco::prediction_onnx)
endif()
