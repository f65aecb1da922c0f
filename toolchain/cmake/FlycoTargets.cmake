# SPDX-License-Identifier: Apache-2.0
# Helpers that declare a module, a HAL back end, a test or a benchmark in a few lines, with the
# project's warnings and include layout applied the same way everywhere.
#
#   flyco_library(platform            # target flyco_platform, alias flyco::platform
#     SOURCES src/a.cpp src/b.cpp
#     INCLUDE include                 # public header folder (default: include)
#     DEPS Threads::Threads           # public link dependencies
#     PRIVATE_DEPS flyco_tomlpp)      # private link dependencies
#   flyco_test(platform_unit SOURCES test_a.cpp DEPS flyco::platform)
#   flyco_bench(bench_channels SOURCES bench_channels.cpp DEPS flyco::platform)
#
# A library's public headers live in <INCLUDE>/flyco/<name>/.
include_guard(GLOBAL)

function(flyco_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Werror=return-type)
  # GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string operator+ at -O2
  # (GCC bug 105329, fixed in 13); they are not in our code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
endfunction()

function(flyco_library name)
  cmake_parse_arguments(ARG "" "INCLUDE" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target flyco_${name})
  if(NOT ARG_INCLUDE)
    set(ARG_INCLUDE include)
  endif()
  set(include_dir ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_INCLUDE})
  if(ARG_SOURCES)
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${include_dir})
    target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    flyco_warnings(${target})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${include_dir})
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  endif()
  add_library(flyco::${name} ALIAS ${target})
endfunction()

# A HAL back end is a library like any other; the separate name keeps the intent readable
# where an app composes its back ends.
function(flyco_hal_backend name)
  flyco_library(hal_${name} ${ARGN})
endfunction()

function(flyco_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  flyco_warnings(${name})
endfunction()

# TIMEOUT (seconds) and LABELS are passed to every discovered test case.
function(flyco_test name)
  if(NOT FLYCO_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 60)
  endif()
  # A timeout is there to catch a hang, so it scales with how much slower the build runs:
  # ThreadSanitizer slows the threaded suites 5-15x against an optimised build, ASan about 2x.
  # Unscaled, the systems-check flight on the default scene (13 s optimised) timed out at 180 s
  # under TSan on a slow CI machine (stop 23).
  if("thread" IN_LIST FLYCO_SANITIZE)
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * 3")
  elseif("address" IN_LIST FLYCO_SANITIZE)
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * 2")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  flyco_warnings(${name})
  # Test sources are compiled a few to a translation unit: each includes GoogleTest and the
  # module headers it tests, and parsing those again per file was near half of every build's
  # time (CI builds the suites four times: debug, ASan, TSan, aarch64).
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${FLYCO_UNITY_TESTS} UNITY_BUILD_BATCH_SIZE 6)
  # PRE_TEST discovery: listing the tests at ctest time (under the emulator when cross-built)
  # instead of at build time keeps cross builds from needing qemu while compiling.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  # Labels are set from a second ctest include file, run after discovery has listed the tests
  # in ${name}_TESTS: passed through gtest_discover_tests' PROPERTIES, a list of labels is
  # flattened on the way (only the first would apply, the second read as a property name).
  if(ARG_LABELS)
    set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
    file(WRITE ${labels_file}
      "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
  endif()
  # Suites labelled "threads" (they start threads) are what ThreadSanitizer's CI step builds and
  # runs: the target threaded_tests builds all of them, so the label is their only list.
  if("threads" IN_LIST ARG_LABELS)
    if(NOT TARGET threaded_tests)
      add_custom_target(threaded_tests)
    endif()
    add_dependencies(threaded_tests ${name})
  endif()
endfunction()

function(flyco_bench name)
  if(NOT FLYCO_BUILD_BENCH)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  flyco_warnings(${name})
endfunction()
