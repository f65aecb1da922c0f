# SPDX-License-Identifier: Apache-2.0
# Finds the third-party packages once, for host and cross builds alike. All come from Debian
# (see toolchain/setup-host.sh); nothing is downloaded at configure time.
find_package(Threads REQUIRED)

# toml++ is used header-only (one translation unit, platform/src/param_file.cpp), so the same
# headers serve the aarch64 build. A cross build cannot put the host's /usr/include on its
# include path (host glibc headers would shadow the target's), so it gets a directory holding
# only a link to the toml++ headers.
find_path(FLYCO_TOMLPP_DIR toml++/toml.h PATHS /usr/include NO_CMAKE_FIND_ROOT_PATH REQUIRED)
if(CMAKE_CROSSCOMPILING AND FLYCO_TOMLPP_DIR STREQUAL "/usr/include")
  set(_flyco_isolated "${CMAKE_BINARY_DIR}/host-header-only")
  file(MAKE_DIRECTORY "${_flyco_isolated}")
  file(CREATE_LINK "${FLYCO_TOMLPP_DIR}/toml++" "${_flyco_isolated}/toml++" SYMBOLIC)
  set(FLYCO_TOMLPP_DIR "${_flyco_isolated}")
endif()
add_library(flyco_tomlpp INTERFACE)
target_include_directories(flyco_tomlpp SYSTEM INTERFACE "${FLYCO_TOMLPP_DIR}")
target_compile_definitions(flyco_tomlpp INTERFACE TOML_HEADER_ONLY=1 TOML_EXCEPTIONS=0)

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
