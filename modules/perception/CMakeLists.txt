# SPDX-License-Identifier: Apache-2.0
# perception: prompt-grounded segmentation behind the Segmenter interface, the streaming memory
# bank, and cross-modal refinement with the LiDAR clusters (paper, Algorithm 1). Host only
# until the Jetson sysroot provides OpenCV.
if(TARGET flyco::opencv_core AND TARGET flyco::opencv_imgproc AND TARGET flyco::opencv_video)
  flyco_library(perception
    SOURCES
      src/mask_ops.cpp
      src/memory_bank.cpp
      src/box_tracker.cpp
      src/geometric_clusters.cpp
      src/cross_modal_refiner.cpp
      src/camera_pose_source.cpp
      src/segmented_frame_buffer.cpp
    DEPS flyco::mapping flyco::common_geometry flyco::hal flyco::opencv_core
    PRIVATE_DEPS flyco::opencv_imgproc flyco::opencv_video)
  target_link_libraries(flyco_perception PUBLIC flyco::opencv_video)  # box_tracker.hpp includes it
  target_compile_options(flyco_perception PRIVATE $<$<CONFIG:Debug>:-O1>)
  flyco_library(perception_sim SOURCES sim/src/sim_segmenter.cpp INCLUDE sim/include
                DEPS flyco::perception PRIVATE_DEPS flyco::opencv_imgproc)
  target_compile_options(flyco_perception_sim PRIVATE $<$<CONFIG:Debug>:-O1>)
  if(TARGET flyco::opencv_dnn)
    flyco_library(perception_dnn SOURCES dnn/src/dnn_segmenter.cpp INCLUDE dnn/include
                  DEPS flyco::perception flyco::opencv_dnn PRIVATE_DEPS flyco::opencv_imgproc)
  endif()
elseif(NOT CMAKE_CROSSCOMPILING)
  message(WARNING "OpenCV core/imgproc/video not found: modules/perception is not built")
endif()
