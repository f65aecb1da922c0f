# SPDX-License-Identifier: Apache-2.0
# FlyCo onboard: top-level build. Presets in CMakePresets.json select host, sanitizer and
# Jetson cross builds; every folder below declares its targets with the helpers in
# toolchain/cmake/FlycoTargets.cmake.
cmake_minimum_required(VERSION 3.25)
project(flyco VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FLYCO_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FLYCO_BUILD_BENCH "Build the Google Benchmark binaries in tests/bench" ON)
option(FLYCO_BUILD_APPS "Build the applications in app/" ON)
# The simulator needs Embree and Assimp, which only the host has (Debian ships no arm64 copies
# in the cross sysroot); it never runs on the drone.
if(CMAKE_CROSSCOMPILING)
  set(_flyco_sim_default OFF)
else()
  set(_flyco_sim_default ON)
endif()
option(FLYCO_BUILD_SIM "Build the simulator (hal/sim) and what depends on it" ${_flyco_sim_default})
option(FLYCO_UNITY_TESTS "Compile each test suite's sources a few to a translation unit (faster builds)" ON)
option(FLYCO_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
set(FLYCO_SANITIZE "" CACHE STRING "Sanitizers to build with: empty, 'address;undefined' or 'thread'")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/toolchain/cmake")
include(FlycoTargets)
include(FlycoDependencies)

if(CMAKE_CROSSCOMPILING AND NOT CMAKE_SYSROOT)
  message(WARNING "Cross-building without FLYCO_SYSROOT: the binaries link Debian's arm64 glibc "
                  "2.36 and will not start on JetPack 6 (glibc 2.35). Fine for qemu tests; for "
                  "flashing see toolchain/SYSROOT.md.")
endif()

if(FLYCO_SANITIZE)
  list(JOIN FLYCO_SANITIZE "," _flyco_sanitizers)
  add_compile_options(-fsanitize=${_flyco_sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_flyco_sanitizers})
endif()
if(FLYCO_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FLYCO_BUILD_FUZZERS needs clang (libFuzzer); use the fuzz preset")
  endif()
  # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(FLYCO_BUILD_TESTS OR FLYCO_BUILD_FUZZERS)
  enable_testing()
endif()

add_subdirectory(platform)
add_subdirectory(hal)
add_subdirectory(modules)
if(FLYCO_BUILD_APPS)
  add_subdirectory(app)
  add_subdirectory(flash)  # the drone computer's package (cpack)
endif()
if(FLYCO_BUILD_TESTS OR FLYCO_BUILD_BENCH OR FLYCO_BUILD_FUZZERS)
  add_subdirectory(tests)
endif()
