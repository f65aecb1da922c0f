# SPDX-License-Identifier: Apache-2.0
# tools/: programs that make test and benchmark inputs (run by hand; see each file's header).
# Not under the sanitizers: the tool only makes committed data, and CGAL costs a minute to compile.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE CACHE INTERNAL "the tool is built -O2 whatever the build type")
find_package(CGAL QUIET)
if(CGAL_FOUND AND NOT FLYCO_SANITIZE)
  add_executable(make_closed_mesh make_closed_mesh.cpp)
  target_link_libraries(make_closed_mesh PRIVATE CGAL::CGAL flyco::hal_sim flyco::planning_global Eigen3::Eigen lzf)
  target_include_directories(make_closed_mesh PRIVATE ${PROJECT_SOURCE_DIR}/tests/bench)
  # CGAL's templates at -O0 make the tool take minutes on the office building.
  target_compile_options(make_closed_mesh PRIVATE -O2)
endif()
