#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The test "AttachExampleFrames": osgtrilinear_attach --headless writes five animation frames
# that differ from each other (the figure moves between them) and that do not depend on the
# render speed (a second run, slowed down by a busy neighbour or not, writes the same bytes).
# With $3 (osgTrilinearAttachFrameTool), the same for an animated osgAnimation model file that it
# writes, far from the origin and scaled: its frames differ only if the model's own animation
# runs at the frames' times, and each frame must be filled by the model (at least MIN_COVER
# percent of its pixels not the clear colour), which only a camera framing the model it was
# given achieves.
#   $1 the example's executable, $2 a scratch folder, $3 (optional) the tool
set -euo pipefail
exe="$1"
work="$2"
tool="${3:-}"
MIN_COVER=1.5 # measured at 160x120: 3.1-3.6 framed; 0.2 when framing the scene with the grid not yet placed
rm -rf "$work"
mkdir -p "$work"

# Five frames of "$@" (the example's arguments), twice; all different, the same in both runs.
check() {
    local name="$1" run i j
    shift
    for run in a b; do
        "$exe" --headless "$work/$name-$run" --size 160x120 "$@" > "$work/$name-$run.log" 2>&1 || {
            cat "$work/$name-$run.log" >&2
            echo "attach test ($name): the example failed (run $run)" >&2
            exit 1
        }
    done
    local frames=()
    for i in 0 1 2 3 4; do
        for run in a b; do
            [ -s "$work/$name-$run/attach_$i.png" ] ||
                { echo "attach test ($name): no $name-$run/attach_$i.png" >&2; exit 1; }
        done
        frames+=("$work/$name-a/attach_$i.png")
        cmp -s "$work/$name-a/attach_$i.png" "$work/$name-b/attach_$i.png" || {
            echo "attach test ($name): frame $i differs between two runs (it follows the clock)" >&2
            exit 1
        }
    done
    for ((i = 0; i < ${#frames[@]}; ++i)); do
        for ((j = i + 1; j < ${#frames[@]}; ++j)); do
            if cmp -s "${frames[i]}" "${frames[j]}"; then
                echo "attach test ($name): frames $i and $j are byte-identical (nothing moved in" \
                    "view)" >&2
                exit 1
            fi
        done
    done
    echo "attach test ($name): 5 frames, all different, the same in two runs"
}

# Each frame of $1 at least MIN_COVER percent covered.
covered() {
    local name="$1" i cover
    for i in 0 1 2 3 4; do
        cover="$("$tool" coverage "$work/$name-a/attach_$i.png")"
        awk -v c="$cover" -v m="$MIN_COVER" 'BEGIN { exit !(c >= m) }' || {
            echo "attach test ($name): frame $i is ${cover}% covered, under ${MIN_COVER}%: the" \
                "camera does not frame the model" >&2
            exit 1
        }
        echo "attach test ($name): frame $i ${cover}% covered"
    done
}

check figure
if [ -n "$tool" ]; then
    covered figure
    "$tool" write "$work/animated.osgt" || { echo "attach test: could not write the model" >&2; exit 1; }
    check model "$work/animated.osgt"
    covered model
fi
