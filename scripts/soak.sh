#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The full soak (tests/churn/SoakGLTest.cpp): 10,000 frames (or $1) of two views over paged tiles
# below animated deformations with random edits; the resident memory every 1,000 frames, and the
# check that it changed by at most 5 % over the second half of the run (builds without
# sanitizers). Builds the test in OSGTRILINEAR_BUILD_DIR (default build/) first.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build="${OSGTRILINEAR_BUILD_DIR:-build}"
frames="${1:-10000}"
cmake --build "$build" --parallel 2 --target osgTrilinearSoakGLTest
OSGTRILINEAR_SOAK_FRAMES="$frames" OSGTRILINEAR_SOAK_TRACE=1 \
    OSGTRILINEAR_HEADLESS="${OSGTRILINEAR_HEADLESS:-egl}" "$build/bin/osgTrilinearSoakGLTest"
