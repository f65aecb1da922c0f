# SPDX-License-Identifier: Apache-2.0
# Finds the third-party packages once, for host and cross builds alike. All come from Debian
# (see toolchain/setup-host.sh); nothing is downloaded at configure time.
find_package(Threads REQUIRED)

# Header-only libraries from Debian's /usr/include, usable by host and cross builds alike. A
# cross build cannot put the host's /usr/include on its include path (host glibc headers would
# shadow the target's), so it gets a directory holding only a link to the library's headers:
# `subdir`, or for a library that is one header straight in /usr/include (subdir ""), `probe`.
function(flyco_header_only_library target subdir probe)
  if(subdir STREQUAL "")
    set(entry "${probe}")
  else()
    set(entry "${subdir}")
  endif()
  find_path(_flyco_dir_${target} "${subdir}/${probe}" PATHS /usr/include NO_CMAKE_FIND_ROOT_PATH REQUIRED)
  set(dir "${_flyco_dir_${target}}")
  if(CMAKE_CROSSCOMPILING AND dir STREQUAL "/usr/include")
    set(isolated "${CMAKE_BINARY_DIR}/host-header-only/${target}")
    file(MAKE_DIRECTORY "${isolated}")
    if(NOT EXISTS "${isolated}/${entry}")
      file(CREATE_LINK "/usr/include/${entry}" "${isolated}/${entry}" SYMBOLIC)
    endif()
    set(dir "${isolated}")
  endif()
  add_library(${target} INTERFACE)
  target_include_directories(${target} SYSTEM INTERFACE "${dir}")
endfunction()

# nanoflann (KD-trees in the global planner): modules/planning/global/src/point_kd_tree.cpp.
flyco_header_only_library(flyco_nanoflann "" nanoflann.hpp)

# toml++ (parameter files), used header-only in one translation unit: platform/src/param_file.cpp.
flyco_header_only_library(flyco_tomlpp toml++ toml.h)
target_compile_definitions(flyco_tomlpp INTERFACE TOML_HEADER_ONLY=1 TOML_EXCEPTIONS=0)
# Boost.CRC (wire checksums): hal/src/checksums.cpp.
flyco_header_only_library(flyco_boost_headers boost crc.hpp)

# Eigen (header-only) for the modules' maths. A cross build needs it in the sysroot or, without
# one, the host's copy through the same isolated link as the other header-only libraries.
find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT TARGET Eigen3::Eigen OR CMAKE_CROSSCOMPILING)
  flyco_header_only_library(flyco_eigen eigen3 Eigen/Core)
  target_include_directories(flyco_eigen SYSTEM INTERFACE "${_flyco_dir_flyco_eigen}/eigen3")
  if(NOT TARGET Eigen3::Eigen)
    add_library(Eigen3::Eigen ALIAS flyco_eigen)
  endif()
endif()

# OpenCV, module by module: Debian's per-module -dev packages carry the headers and libraries
# but not OpenCVConfig.cmake (only the libopencv-dev metapackage, which pulls every module, has
# it). Defines flyco::opencv_<module> for each module found.
function(flyco_find_opencv_modules)
  find_path(FLYCO_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
  if(NOT FLYCO_OPENCV_INCLUDE_DIR)
    return()
  endif()
  foreach(module IN LISTS ARGN)
    find_library(FLYCO_OPENCV_${module}_LIBRARY opencv_${module})
    if(FLYCO_OPENCV_${module}_LIBRARY AND NOT TARGET flyco::opencv_${module})
      add_library(flyco::opencv_${module} UNKNOWN IMPORTED GLOBAL)
      set_target_properties(flyco::opencv_${module} PROPERTIES
        IMPORTED_LOCATION "${FLYCO_OPENCV_${module}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${FLYCO_OPENCV_INCLUDE_DIR}")
    endif()
  endforeach()
endfunction()
if(NOT CMAKE_CROSSCOMPILING)
  flyco_find_opencv_modules(core imgproc imgcodecs videoio video dnn)
endif()

# zstd (the prediction link's wire format, modules/prediction/src/wire_codec.cpp) and Cyclone
# DDS (the link itself, platform/dds). Host only until the Jetson sysroot carries them, like
# OpenCV: the prediction client is not in the cross build yet.
if(NOT CMAKE_CROSSCOMPILING)
  find_path(FLYCO_ZSTD_INCLUDE_DIR zstd.h)
  find_library(FLYCO_ZSTD_LIBRARY zstd)
  if(FLYCO_ZSTD_INCLUDE_DIR AND FLYCO_ZSTD_LIBRARY)
    add_library(flyco::zstd UNKNOWN IMPORTED GLOBAL)
    set_target_properties(flyco::zstd PROPERTIES IMPORTED_LOCATION "${FLYCO_ZSTD_LIBRARY}"
                          INTERFACE_INCLUDE_DIRECTORIES "${FLYCO_ZSTD_INCLUDE_DIR}")
  endif()
  find_package(CycloneDDS QUIET)
endif()

if(FLYCO_BUILD_TESTS)
  if(CMAKE_CROSSCOMPILING)
    # Debian ships GoogleTest's sources; build them with the cross compiler.
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    # Its CMake project defines the GTest:: targets itself.
    add_subdirectory(/usr/src/googletest "${CMAKE_BINARY_DIR}/googletest" EXCLUDE_FROM_ALL)
  else()
    find_package(GTest REQUIRED)
  endif()
  include(GoogleTest)
endif()

if(FLYCO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
