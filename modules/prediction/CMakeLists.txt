# SPDX-License-Identifier: Apache-2.0
# prediction: the target surface completion the ground station runs (and the drone, when the
# link is down): the request built from the target map and segmented frames (paper Eq. 5), its
# compact wire format, the Predictor interface with the geometric back end, and the onboard
# client. Host only until the Jetson sysroot provides OpenCV and zstd.
if(TARGET flyco_perception AND TARGET flyco::zstd AND TARGET flyco::opencv_imgcodecs)
  flyco_library(prediction
    SOURCES
      src/wire_codec.cpp
      src/request_builder.cpp
      src/solid_mesher.cpp
      src/geometric_predictor.cpp
      src/masked_top.cpp
      src/closure_memory.cpp
      src/rise_persistence.cpp
      src/view_spread_frames.cpp
      src/point_surface.cpp
      src/prediction_client.cpp
      src/ground_telemetry.cpp
    DEPS flyco::perception flyco::common_geometry flyco::platform flyco::opencv_core
    PRIVATE_DEPS flyco::zstd flyco::opencv_imgcodecs flyco::opencv_imgproc)
  # The carving loops at -O0 make the debug tests take tens of seconds.
  target_compile_options(flyco_prediction PRIVATE $<$<CONFIG:Debug>:-O1>)
elseif(NOT CMAKE_CROSSCOMPILING)
  message(WARNING "perception, zstd or OpenCV imgcodecs missing: modules/prediction is not built")
endif()
# The DDS back end of the ground link (host only, as platform/dds is).
if(TARGET flyco_prediction AND TARGET flyco_platform_dds)
  flyco_library(prediction_dds SOURCES dds/src/dds_prediction_link.cpp INCLUDE dds/include
                DEPS flyco::prediction flyco::platform_dds)
endif()
# The learned-model slot (ONNX through OpenCV's DNN module), host only like the module.
if(TARGET flyco_prediction AND TARGET flyco::opencv_dnn)
  flyco_library(prediction_onnx SOURCES onnx/src/onnx_predictor.cpp INCLUDE onnx/include
                DEPS flyco::prediction flyco::opencv_dnn PRIVATE_DEPS flyco::opencv_imgproc)
endif()
