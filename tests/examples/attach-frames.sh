#!/usr/bin/env bash
# The test "AttachExampleFrames": osgtrilinear_attach --headless writes five animation frames
# that differ from each other (the figure moves between them) and that do not depend on the
# render speed (a second run, slowed down by a busy neighbour or not, writes the same bytes).
#   $1 the example's executable, $2 a scratch folder
set -euo pipefail
exe="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
for run in a b; do
    "$exe" --headless "$work/$run" --size 160x120 > "$work/$run.log" 2>&1 || {
        cat "$work/$run.log" >&2
        echo "attach test: the example failed (run $run)" >&2
        exit 1
    }
done
frames=()
for i in 0 1 2 3 4; do
    for run in a b; do
        [ -s "$work/$run/attach_$i.png" ] || { echo "attach test: no $run/attach_$i.png" >&2; exit 1; }
    done
    frames+=("$work/a/attach_$i.png")
    cmp -s "$work/a/attach_$i.png" "$work/b/attach_$i.png" ||
        { echo "attach test: frame $i differs between two runs (it follows the clock)" >&2; exit 1; }
done
for ((i = 0; i < ${#frames[@]}; ++i)); do
    for ((j = i + 1; j < ${#frames[@]}; ++j)); do
        if cmp -s "${frames[i]}" "${frames[j]}"; then
            echo "attach test: frames $i and $j are byte-identical (the animation did not move)" >&2
            exit 1
        fi
    done
done
echo "attach test: 5 frames, all different, the same in two runs"
