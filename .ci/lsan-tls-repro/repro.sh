#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# LeakSanitizer's "Tracer caught signal 11" with GCC 12's sanitizer runtime (Debian 12: GCC
# 12.2, glibc 2.36), reproduced without the project. The runtime's __tls_get_addr interceptor
# sizes a new dynamic TLS block from a glibc <= 2.24 header it assumes before the block when the
# block's address is 16 past a page boundary ("glibc >=2.19 suspected" at verbosity 2). glibc
# 2.25+ puts no header there: the block is a plain malloc chunk, and 16 past a page is where
# AddressSanitizer's allocator puts the first chunk of a page of small chunks. The two words it
# reads are ASan's chunk header, the exit-time check scans that made-up range and its tracer
# faults. intercept_tls_get_addr=0 turns off only that interceptor: the blocks stay heap chunks
# reachable from glibc's DTV, so what they point to is not reported, and real leaks still are.
# (LLVM 17 sizes the blocks with the allocator instead, GCC 14's runtime inherits that.)
# Expected: 1. the crash, 2. no crash and no leak, 3. the leak reported (exit 1).
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cc -O1 -g -fPIC -shared -o "$work/libtlslib.so" tlslib.c
cc -O1 -g -fsanitize=address -o "$work/main" main.c -ldl -lpthread
cd "$work"
fail=0
echo "== 1. default options"
out="$(ASAN_OPTIONS=verbosity=2 LSAN_OPTIONS=log_threads=1 ./main 1 2>&1)"
echo "$out" | grep -E "glibc >=2.19 suspected|DTLS [0-9]+ at|Tracer caught|fatal error"
echo "$out" | grep -q "Tracer caught signal 11" || { echo "no tracer crash"; fail=1; }
echo "== 2. ASAN_OPTIONS=intercept_tls_get_addr=0, 200 threads"
ASAN_OPTIONS=intercept_tls_get_addr=0 ./main 200 || { echo "exit $?"; fail=1; }
echo "== 3. the same with a real leak"
out="$(ASAN_OPTIONS=intercept_tls_get_addr=0 ./main 200 leak 2>&1)"
echo "$out" | grep -E "SUMMARY"
echo "$out" | grep -q "77 byte(s) leaked in 1 allocation" || { echo "not the one leak"; fail=1; }
exit $fail
