# SPDX-License-Identifier: MIT
# shellcheck shell=bash
# Sourced by .ci/run and soak-asan.sh: the sanitizer builds' settings, in one place.
#   osgtrilinear_sanitizer_opt          CMake arguments of every sanitizer build (-O1 -g1)
#   osgtrilinear_configure_asan DIR     configures the ASan + UBSan build in DIR (examples and
#                                       benchmarks off) and exports ASAN_OPTIONS, UBSAN_OPTIONS
# Extra CMake arguments (a compiler launcher, say) come from OSGTRILINEAR_CMAKE_ARGS.

# The sanitizer builds compile at -O1 with line tables only (-g1): a third of -O2 -g's compile
# time (gtest's macros under ASan+UBSan), with the same findings and file:line stack traces.
osgtrilinear_sanitizer_opt=(-DCMAKE_BUILD_TYPE=RelWithDebInfo
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG")

osgtrilinear_configure_asan()
{
    local dir="$1"
    local sanitize="-fsanitize=address,undefined -fno-omit-frame-pointer"
    # shellcheck disable=SC2086 # the extra arguments are meant to split
    cmake -S . -B "$dir" -G Ninja "${osgtrilinear_sanitizer_opt[@]}" \
        -DCMAKE_C_FLAGS="$sanitize" -DCMAKE_CXX_FLAGS="$sanitize" \
        -DCMAKE_EXE_LINKER_FLAGS="$sanitize" -DCMAKE_SHARED_LINKER_FLAGS="$sanitize" \
        -DCMAKE_MODULE_LINKER_FLAGS="$sanitize" \
        -DOSGTRILINEAR_BUILD_EXAMPLES=OFF -DOSGTRILINEAR_BUILD_BENCHMARKS=OFF \
        ${OSGTRILINEAR_CMAKE_ARGS:-}
    # intercept_tls_get_addr=0: GCC 12's __tls_get_addr interceptor sizes a dynamic TLS block
    # that starts 16 bytes past a page from a glibc <= 2.24 header that glibc 2.36 does not
    # write (it reads AddressSanitizer's chunk header), and LeakSanitizer's exit-time scan of
    # that made-up range faults in its tracer ("Tracer caught signal 11") after a test passed,
    # in whichever test's allocations put a block there. .ci/lsan-tls-repro/repro.sh shows it
    # without the project. Off, the blocks are still scanned as heap chunks reachable from
    # glibc's DTV, and leaks are still reported.
    export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:intercept_tls_get_addr=0
    export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
}
