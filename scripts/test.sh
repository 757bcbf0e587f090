#!/usr/bin/env bash
# Builds osgTrilinear (Release) and runs every test but the known failures (ctest label
# known-failure: cases found and not fixed yet). Installs missing Debian packages first.
#   OSGTRILINEAR_BUILD_DIR   build folder (default: build)
#   OSGTRILINEAR_CMAKE_ARGS  extra arguments for the CMake configure step
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/deps.sh
osgtrilinear_install_deps

build="${OSGTRILINEAR_BUILD_DIR:-build}"
# shellcheck disable=SC2086 # the extra arguments are meant to split
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release ${OSGTRILINEAR_CMAKE_ARGS:-}
cmake --build "$build" --parallel 2
ctest --test-dir "$build" --output-on-failure --parallel 2 -LE known-failure
