# SPDX-License-Identifier: Apache-2.0
# Cross toolchain for the NVIDIA Jetson Orin NX (8x Cortex-A78AE, Armv8.2-A) with Debian 12's
# aarch64-linux-gnu GCC 12.
#
# glibc: JetPack 6 is Ubuntu 22.04 with glibc 2.35, while Debian 12's cross libc is 2.36. A
# binary linked against the Debian cross libc may require GLIBC_2.36 symbols and then refuses to
# start on the drone. Setting FLYCO_SYSROOT to a copy of the Jetson's rootfs makes the compiler
# and linker use the Jetson's own headers and libraries, so the binary needs nothing newer than
# what the drone has. Without it the build targets Debian's arm64 libc: good for qemu tests in
# CI, not for flashing. See toolchain/SYSROOT.md.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Cortex-A78AE implements Armv8.2-A with the dot-product, FP16 and RCpc extensions. GCC 12
# knows the core by name; -mcpu sets both the ISA and the tuning.
set(CMAKE_C_FLAGS_INIT "-mcpu=cortex-a78ae")
set(CMAKE_CXX_FLAGS_INIT "-mcpu=cortex-a78ae")

if(DEFINED ENV{FLYCO_SYSROOT} AND NOT FLYCO_SYSROOT)
  set(FLYCO_SYSROOT "$ENV{FLYCO_SYSROOT}")
endif()
if(FLYCO_SYSROOT)
  if(NOT EXISTS "${FLYCO_SYSROOT}/usr/include/aarch64-linux-gnu")
    message(FATAL_ERROR "FLYCO_SYSROOT='${FLYCO_SYSROOT}' does not look like a Jetson rootfs "
                        "(no usr/include/aarch64-linux-gnu); see toolchain/SYSROOT.md")
  endif()
  set(CMAKE_SYSROOT "${FLYCO_SYSROOT}")
  set(CMAKE_FIND_ROOT_PATH "${FLYCO_SYSROOT}")
  set(_flyco_target_libs "${FLYCO_SYSROOT}")
else()
  # Debian's cross libc lives here (package libc6-dev-arm64-cross).
  set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
  set(_flyco_target_libs /usr/aarch64-linux-gnu)
endif()
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Tests (and gtest discovery) run the aarch64 binaries through user-mode qemu, which finds the
# target's dynamic loader and libraries under -L.
find_program(FLYCO_QEMU_AARCH64 qemu-aarch64-static qemu-aarch64)
if(FLYCO_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${FLYCO_QEMU_AARCH64};-L;${_flyco_target_libs}")
endif()
