#!/bin/sh
# SPDX-License-Identifier: MIT
# The BlenderLattice test: Blender builds and exports random Lattice modifiers
# (tests/blender/lattice_cases.py with scripts/blender-lattice-export.py), the nodekit bakes them
# and compares with Blender's evaluated vertices (BlenderLatticeCompare).
# usage: run.sh BLENDER SOURCE_DIR COMPARE_PROGRAM OUT_DIR
set -e
blender=$1 source=$2 compare=$3 out=$4
rm -rf "$out"
mkdir -p "$out"
"$blender" -b --factory-startup -noaudio -P "$source/tests/blender/lattice_cases.py" -- \
    "$source/scripts/blender-lattice-export.py" "$out" > "$out/blender.log" 2>&1 || {
    cat "$out/blender.log"
    exit 1
}
grep '^lattice_cases:' "$out/blender.log"
"$compare" "$out"
