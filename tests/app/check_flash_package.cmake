# SPDX-License-Identifier: Apache-2.0
# Builds the flyco-onboard package from BUILD_DIR's CPack configuration into PACKAGE_DIR and
# reads it back with dpkg-deb: the architecture is the build's target, every file sits where the
# drone computer's system looks for it, the control scripts run, and the field configuration is
# a conffile (an upgrade keeps what the integrator set).
cmake_minimum_required(VERSION 3.25)
include("${BUILD_DIR}/CPackConfig.cmake")  # CPACK_* as flash/CMakeLists.txt set them

file(REMOVE_RECURSE "${PACKAGE_DIR}")
execute_process(COMMAND cpack --config "${BUILD_DIR}/CPackConfig.cmake" -B "${PACKAGE_DIR}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cpack failed (${rc}):\n${out}")
endif()
set(deb "${PACKAGE_DIR}/${CPACK_PACKAGE_NAME}_${CPACK_PACKAGE_VERSION}_${CPACK_DEBIAN_PACKAGE_ARCHITECTURE}.deb")
if(NOT EXISTS "${deb}")
  message(FATAL_ERROR "cpack wrote no ${deb}:\n${out}")
endif()

function(deb_query result)
  execute_process(COMMAND dpkg-deb ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE text ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "dpkg-deb ${ARGN} failed: ${err}")
  endif()
  set(${result} "${text}" PARENT_SCOPE)
endfunction()

deb_query(arch --field "${deb}" Architecture)
string(STRIP "${arch}" arch)
if(NOT arch STREQUAL CPACK_DEBIAN_PACKAGE_ARCHITECTURE)
  message(FATAL_ERROR "package architecture '${arch}', the build targets '${CPACK_DEBIAN_PACKAGE_ARCHITECTURE}'")
endif()

deb_query(contents --contents "${deb}")
foreach(path
    ./usr/bin/flyco-onboard
    ./etc/flyco/onboard.toml
    ./usr/lib/systemd/system/flyco-onboard.service
    ./usr/lib/sysctl.d/90-flyco-onboard.conf
    ./usr/lib/systemd/network/80-flyco-can0.network
    ./usr/lib/modules-load.d/flyco-can.conf
    ./usr/share/doc/flyco-onboard/README.md)
  string(FIND "${contents}" " ${path}\n" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the package has no ${path}; it holds:\n${contents}")
  endif()
endforeach()
if(NOT contents MATCHES "-rwxr-xr-x [^\n]* ./usr/bin/flyco-onboard\n")
  message(FATAL_ERROR "./usr/bin/flyco-onboard is not executable in the package:\n${contents}")
endif()

set(control "${PACKAGE_DIR}/control")
file(REMOVE_RECURSE "${control}")
deb_query(ignored --control "${deb}" "${control}")
file(READ "${control}/conffiles" conffiles)
if(NOT conffiles MATCHES "(^|\n)/etc/flyco/onboard.toml\n")
  message(FATAL_ERROR "/etc/flyco/onboard.toml is not a conffile; conffiles holds:\n${conffiles}")
endif()
foreach(script postinst prerm)
  execute_process(COMMAND sh -n "${control}/${script}" RESULT_VARIABLE parses ERROR_VARIABLE err)
  execute_process(COMMAND test -x "${control}/${script}" RESULT_VARIABLE executable)
  if(NOT parses EQUAL 0 OR NOT executable EQUAL 0)
    message(FATAL_ERROR "the package's ${script} is not an executable shell script: ${err}")
  endif()
endforeach()
message(STATUS "${deb}: ${arch}, every file in place, onboard.toml a conffile")
