#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer target of the serializers in build-fuzz/ (clang, libFuzzer + ASan +
# UBSan) and runs it for a bounded time (default 60 s) from the seeds the plugin tests wrote
# (<test build>/fuzz-seeds, OSGTRILINEAR_BUILD_DIR or build/), the committed samples and the
# files of the fuzzer's own attachment and anchor templates (build-fuzz/template-seeds, which it
# writes at start).
# Fails when the fuzzer finds a crash, a leak, a timeout or an out-of-memory; the reproducer is
# left in build-fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds="${1:-60}"
seeds="${OSGTRILINEAR_BUILD_DIR:-build}/fuzz-seeds"
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
    -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DOSGTRILINEAR_BUILD_FUZZERS=ON -DOSGTRILINEAR_BUILD_TESTS=OFF \
    -DOSGTRILINEAR_BUILD_EXAMPLES=OFF -DOSGTRILINEAR_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz --target osgTrilinearSerializerFuzzer
mkdir -p build-fuzz/corpus build-fuzz/artifacts build-fuzz/template-seeds
export OSGTRILINEAR_FUZZ_TEMPLATE_SEEDS=build-fuzz/template-seeds
inputs=(build-fuzz/corpus build-fuzz/template-seeds tests/data/plugins/v0 tests/data/plugins/v1
    tests/data/plugins/bad)
if [ -d "$seeds" ]; then
    inputs+=("$seeds")
else
    echo "warning: no seeds in $seeds (run the tests first); starting from the committed samples" >&2
fi
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
build-fuzz/bin/osgTrilinearSerializerFuzzer -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=3072 -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/ "${inputs[@]}"
