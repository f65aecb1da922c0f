# SPDX-License-Identifier: Apache-2.0
# The drone computer's package: `cpack` in a build folder writes flyco-onboard_<version>_<arch>.deb
# (arm64 from the jetson preset) holding the onboard binary and what the Orin's system needs for
# it, from this folder. flash/README.md says how to build, install, check and roll back.
install(TARGETS flyco-onboard RUNTIME DESTINATION bin COMPONENT onboard)
install(FILES onboard.toml DESTINATION /etc/flyco COMPONENT onboard)
install(FILES systemd/flyco-onboard.service DESTINATION lib/systemd/system COMPONENT onboard)
install(FILES sysctl.d/90-flyco-onboard.conf DESTINATION lib/sysctl.d COMPONENT onboard)
install(FILES network/80-flyco-can0.network DESTINATION lib/systemd/network COMPONENT onboard)
install(FILES modules-load.d/flyco-can.conf DESTINATION lib/modules-load.d COMPONENT onboard)
install(FILES README.md DESTINATION share/doc/flyco-onboard COMPONENT onboard)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME flyco-onboard)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "FlyCo onboard team")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "FlyCo onboard runtime for the Jetson Orin NX drone computer")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# dpkg would name the build machine's architecture (amd64) for a cross-build: name the target's.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
else()
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
endif()
# The binary links only the C and C++ runtimes. JetPack 6 has glibc 2.35 (toolchain/SYSROOT.md);
# the jetson preset links libstdc++ statically, a host build needs GCC 12's. Written out rather
# than found by dpkg-shlibdeps, which cannot read a cross-built binary's dependencies without the
# Jetson's package database.
if(CMAKE_EXE_LINKER_FLAGS MATCHES "-static-libstdc\\+\\+")
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6 (>= 2.35)")
else()
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6 (>= 2.35), libstdc++6 (>= 12)")
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd")
# onboard.toml is the field configuration (debian/conffiles): an upgrade must not overwrite what
# the integrator set. postinst and prerm keep their executable bit from the tree.
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    "${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles;${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst;${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
