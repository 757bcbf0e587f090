#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Renders the pictures of README.md and docs/GUIDE.md into docs/images/ with the demo programs (headless, OSMesa).
#   OSGTRILINEAR_BUILD_DIR   build folder (default: build), built beforehand (scripts/demo.sh)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build="${OSGTRILINEAR_BUILD_DIR:-build}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for demo in figure1 cuboid normals helix tiles attach; do
    "$build/bin/osgtrilinear_$demo" --headless "$tmp"
done
mkdir -p docs/images
for f in figure1_linear figure1_trilinear figure3_cuboid figure4_parallelepiped figure7_helix \
         figure9_tiles normals_side_by_side; do
    cp "$tmp/$f.png" docs/images/
done
cp "$tmp/attach_2.png" docs/images/attach.png
echo "docs/images/ updated"
