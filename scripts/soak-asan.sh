#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The full soak (scripts/soak.sh: 10,000 frames, or $1) under AddressSanitizer and
# UndefinedBehaviorSanitizer, in .ci/run's sanitizer build (build-asan/, configured here as there;
# only the soak's program is built), on OSMesa as .ci/run's sanitizer pass. Fails on any ASan or
# UBSan report, on a leak at exit (LeakSanitizer, with the GL tests' suppressions of OSMesa's own
# per-context records) and on the soak's own checks (the cached paths stay bounded; the resident
# memory check is for builds without sanitizers: here the figures are printed only).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/sanitizers.sh
osgtrilinear_configure_asan build-asan
export LSAN_OPTIONS="suppressions=$PWD/tests/support/lsan-mesa.supp"
OSGTRILINEAR_BUILD_DIR=build-asan OSGTRILINEAR_HEADLESS="${OSGTRILINEAR_HEADLESS:-osmesa}" \
    bash scripts/soak.sh "${1:-10000}"
