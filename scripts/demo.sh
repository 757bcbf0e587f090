#!/usr/bin/env bash
# The main job: installs missing Debian packages, builds osgTrilinear (Release) and runs the
# demo programs listed below.
#   OSGTRILINEAR_BUILD_DIR   build folder (default: build)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/deps.sh
osgtrilinear_install_deps

build="${OSGTRILINEAR_BUILD_DIR:-build}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --parallel 2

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

mkdir -p out
for demo in "${DEMOS[@]}"; do
    echo "== $demo"
    # shellcheck disable=SC2086 # a demo line may carry arguments
    "$build"/$demo
done
