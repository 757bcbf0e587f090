#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The randomized differential test of whole graphs for a long run: random scene graphs edited
# frame after frame, every frame's GPU and CPU pictures against the exact evaluation of every
# path drawn by plain OSG (tests/random/). CI runs 104 graphs (seeds 1-104); this runs more.
#   scripts/differential.sh 600s      graphs for 600 seconds
#   scripts/differential.sh 5000      5000 graphs
#   scripts/differential.sh 600s 1000 ... from seed 1000 (default: 105, after the CI's seeds)
#   OSGTRILINEAR_DIFFERENTIAL_CASE="seed frames id,id,..." scripts/differential.sh   one case
# A failing seed is shrunk and printed with the numbers of a regression case; its pictures
# (expected, actual, diff) land in the build's tests/differential folder. Exit status 1 when a
# graph failed.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build="${OSGTRILINEAR_BUILD_DIR:-build}"
amount="${1:-600s}"
first="${2:-105}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --parallel 2 --target osgTrilinearRandomGLTest
export OSGTRILINEAR_HEADLESS="${OSGTRILINEAR_HEADLESS:-egl}"
export OSGTRILINEAR_DIFFERENTIAL_SEED="$first"
if [[ "$amount" == *s ]]; then
    export OSGTRILINEAR_DIFFERENTIAL_SECONDS="${amount%s}"
else
    export OSGTRILINEAR_DIFFERENTIAL_COUNT="$amount"
fi
out="$build/tests/differential"
mkdir -p "$out"
cd "$out"
exec "$OLDPWD/$build/bin/osgTrilinearRandomGLTest" --gtest_filter=DifferentialGLTest.RandomGraphs
