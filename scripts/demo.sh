#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The main job: installs missing Debian packages, builds what the demo programs listed below
# need (the nodekit, the examples and the osgDB plugins, no tests or benchmarks) and runs them.
# scripts/test.sh builds everything (in the same build folder too).
#   OSGTRILINEAR_BUILD_DIR   build folder (default: build)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/deps.sh
osgtrilinear_install_deps

build="${OSGTRILINEAR_BUILD_DIR:-build}"
# A new build folder is configured without the tests and benchmarks (their packages are not
# needed); one that test.sh configured keeps them.
if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DOSGTRILINEAR_BUILD_TESTS=OFF \
        -DOSGTRILINEAR_BUILD_BENCHMARKS=OFF -DOSGTRILINEAR_BUILD_APPS=OFF
fi

# What the demo runs, one command per line, relative to the build folder.
DEMOS=(
    "bin/osgtrilinear_points"
    "bin/osgtrilinear_figure1 --headless out"
    "bin/osgtrilinear_normals --headless out"
    "bin/osgtrilinear_cuboid --headless out"
    "bin/osgtrilinear_tiles --headless out"
    "bin/osgtrilinear_helix --headless out"
    "bin/osgtrilinear_attach --headless out"
)

# Only the programs of the list (and what they link), and the plugins, so that osgviewer and
# osgconv open the files the nodekit saves.
targets=(osgdb_serializers_osgtrilinear osgdb_deform)
for demo in "${DEMOS[@]}"; do
    program="${demo%% *}"
    targets+=("${program#bin/}")
done
cmake --build "$build" --parallel 2 --target "${targets[@]}"

mkdir -p out
for demo in "${DEMOS[@]}"; do
    echo "== $demo"
    # shellcheck disable=SC2086 # a demo line may carry arguments
    "$build"/$demo
done
