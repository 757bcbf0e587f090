#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The host's instructions per object and frame of the cull benchmark's rows, counted by callgrind
# (deterministic, unlike wall clock on a shared machine): the steady frames of one row of
# osgtrilinear_bench_render's part 2 (the helix of small spheres), instrumented alone.
#
#   scripts/callgrind-host.sh [--build DIR] [--helix N] [--frames N] [--shadowed] [KEY...]
#
# KEY: the rows to count (M, MU, GM, GL, GN; default M GN). For each it prints two figures:
#   host  the whole steady frames (cull and draw) without the GL driver: the self cost of every
#         function but those of libOSMesa and of the code it compiles at run time (llvmpipe's
#         shaders, which callgrind sees in no object file)
#   cull  the cull alone: what osgUtil::SceneView::cullStage runs (--toggle-collect)
# Each count is divided by the frames and the objects. --shadowed counts the scene of part 2b
# (the helix in a ViewDependentShadowMap scene). Needs valgrind and a Release build with the
# benchmarks (scripts/test.sh builds one in build/).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build=build
helix=500
frames=4
shadowed=()
keys=()
while (($#)); do
    case "$1" in
    --build) build="$2"; shift 2 ;;
    --helix) helix="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --shadowed) shadowed=(--shadowed); shift ;;
    -h | --help) sed -n '3,16p' "$0"; exit 0 ;;
    -*) echo "callgrind-host.sh: unknown option $1" >&2; exit 2 ;;
    *) keys+=("$1"); shift ;;
    esac
done
((${#keys[@]})) || keys=(M GN)
bench="$build/bin/osgtrilinear_bench_render"
[[ -x "$bench" ]] || { echo "callgrind-host.sh: no $bench (build with the benchmarks on)" >&2; exit 1; }
command -v valgrind >/dev/null || { echo "callgrind-host.sh: valgrind is not installed" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OSGTRILINEAR_HEADLESS="${OSGTRILINEAR_HEADLESS:-osmesa}"
export LP_NUM_THREADS=0 # llvmpipe draws on the calling thread: one thread to count

run() { # key, output file, extra valgrind options...
    local key=$1 out=$2
    shift 2
    valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$out" "$@" \
        "$bench" --cull-only "${shadowed[@]}" --helix "$helix" --rounds 1 --frames "$frames" \
        --profile "$key" >"$out.log" 2>&1 || { cat "$out.log" >&2; return 1; }
    grep -q "^Profiled $frames steady frames of $key" "$out.log" ||
        { echo "callgrind-host.sh: no steady frames of $key were profiled" >&2; return 1; }
}

printf '| row | host instructions per object and frame | cull instructions per object and frame |\n'
printf '|---|---:|---:|\n'
for key in "${keys[@]}"; do
    run "$key" "$work/host.$key"
    run "$key" "$work/cull.$key" "--toggle-collect=osgUtil::SceneView::cullStage*"
    host=$(callgrind_annotate --threshold=100 "$work/host.$key" | awk '
        /file:function/ { table = 1; next }
        table && /^ *[0-9,]+ / {
            if ($0 ~ /\[\?\?\?\]$/ || $0 ~ /libOSMesa/) next
            n = $1; gsub(",", "", n); sum += n
        }
        END { printf "%.0f", sum }')
    # (Reads to the end: an awk that exits early fails the pipe, set -o pipefail, once
    # callgrind_annotate writes more than a pipe holds.)
    cull=$(callgrind_annotate "$work/cull.$key" |
        awk '/PROGRAM TOTALS/ && !done { n = $1; gsub(",", "", n); print n; done = 1 }')
    awk -v k="$key" -v h="$host" -v c="$cull" -v f="$frames" -v o="$helix" \
        'BEGIN { printf "| %s | %.0f | %.0f |\n", k, h / f / o, c / f / o }'
done
