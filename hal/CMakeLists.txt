# SPDX-License-Identifier: Apache-2.0
# hal: device interfaces and their back ends. Nothing here yet: issue "Hardware abstraction
# layer, real device drivers, and the lockstep simulator" adds them, each with
# flyco_hal_backend() from toolchain/cmake/FlycoTargets.cmake.
