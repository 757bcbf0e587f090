#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds osgTrilinear (Release) and runs every test. Installs missing Debian packages first.
#   OSGTRILINEAR_BUILD_DIR   build folder (default: build)
#   OSGTRILINEAR_CMAKE_ARGS  extra arguments for the CMake configure step
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/deps.sh
osgtrilinear_install_deps test

build="${OSGTRILINEAR_BUILD_DIR:-build}"
# Every part on, also in a build folder demo.sh configured with the tests off.
# shellcheck disable=SC2086 # the extra arguments are meant to split
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DOSGTRILINEAR_BUILD_TESTS=ON \
    -DOSGTRILINEAR_BUILD_BENCHMARKS=ON -DOSGTRILINEAR_BUILD_EXAMPLES=ON \
    -DOSGTRILINEAR_BUILD_PLUGINS=ON -DOSGTRILINEAR_BUILD_APPS=ON ${OSGTRILINEAR_CMAKE_ARGS:-}
cmake --build "$build" --parallel 2
ctest --test-dir "$build" --output-on-failure --parallel 2
