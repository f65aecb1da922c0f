#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs every Debian 12 package FlyCo needs to build, test and cross-build for the Jetson.
# Idempotent: packages already present are left alone, so it is cheap to run on every CI job.
# Each issue that adds a dependency adds it to exactly one of the lists below.
set -euo pipefail

# Build tools and the test/benchmark frameworks.
build_packages=(
  build-essential cmake ninja-build ccache git pkg-config
  clang libclang-rt-14-dev   # libFuzzer and the sanitizer runtimes for the fuzz preset
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox                # the PNG plots of flyco-sim's mission report and the mission benchmark
  nlohmann-json3-dev         # reading the missions' report.json in tests/bench/bench_missions
)
# Libraries the onboard code links (header-only ones cross-build for free).
library_packages=(
  libtomlplusplus-dev   # parameter override files (platform/params)
  libeigen3-dev         # linear algebra in modules/
  libboost-dev          # Boost.CRC for the Livox and DJI R SDK checksums (hal/), header-only
  libembree-dev         # ray casting in the simulator (hal/sim/src/world.cpp)
  libassimp-dev         # OBJ/PLY/STL/OFF mesh loading in the simulator
  libopencv-videoio-dev libopencv-imgproc-dev libopencv-imgcodecs-dev  # camera back end
  liboctomap-dev        # the mission map export (modules/mapping/octomap) and a mapping baseline
  libdynamicedt3d-dev   # distance-field baseline (tests/bench/bench_mapping)
  libopencv-video-dev libopencv-dnn-dev  # perception: box Kalman filter, segmentation inference
  libnanoflann-dev      # KD-trees in the global planner (modules/planning/global), header-only
  liblzf-dev            # binary_compressed PCD files in tests/bench/pcd_points.hpp
  liblbfgs-dev          # the L-BFGS baseline in tests/bench/bench_local_planner (not linked onboard)
  libcgal-dev           # closed test meshes by alpha wrapping (tests/tools/make_closed_mesh), host only
  libzstd-dev           # the prediction link's wire format (modules/prediction)
  cyclonedds-dev cyclonedds-tools  # the 4G link to the ground station over DDS (platform/dds); idlc
)
# Cross toolchain for the Jetson Orin NX and the emulator that runs its tests here.
cross_packages=(
  g++-aarch64-linux-gnu qemu-user-static
)

all=("${build_packages[@]}" "${library_packages[@]}" "${cross_packages[@]}")

missing=()
for pkg in "${all[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-host: all ${#all[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup-host: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup-host: done"
