#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Writes stand-ins for OpenSceneGraph's sample models into a folder (default: the current one),
# for the commands of README.md and docs/: Debian ships no OpenSceneGraph data. Files that exist
# are kept (OpenSceneGraph-Data's cow.osgt is the better model).
#   cow.osgt   an ellipsoid body on four legs, about 4 x 1.6 x 2.6 units, with normals
# Needs osgconv (package openscenegraph).
set -euo pipefail
out="${1:-.}"
mkdir -p "$out"
if [ -e "$out/cow.osgt" ]; then
    exit 0
fi
obj="$(mktemp --suffix=.obj)"
trap 'rm -f "$obj"' EXIT
# Ellipsoids as latitude-longitude meshes with their exact normals: (cx,cy,cz) centre,
# (rx,ry,rz) radii; the body and four legs.
awk 'function ellipsoid(cx, cy, cz, rx, ry, rz,    i, j, t, p, x, y, z, nx, ny, nz, l, a, b) {
        for (j = 0; j <= 16; j++) for (i = 0; i <= 24; i++) {
            t = 3.14159265358979 * j / 16; p = 2 * 3.14159265358979 * i / 24
            x = sin(t) * cos(p); y = sin(t) * sin(p); z = cos(t)
            printf "v %.6f %.6f %.6f\n", cx + rx * x, cy + ry * y, cz + rz * z
            nx = x / rx; ny = y / ry; nz = z / rz; l = sqrt(nx * nx + ny * ny + nz * nz)
            printf "vn %.6f %.6f %.6f\n", nx / l, ny / l, nz / l
        }
        for (j = 0; j < 16; j++) for (i = 0; i < 24; i++) {
            a = base + j * 25 + i + 1; b = a + 25
            printf "f %d//%d %d//%d %d//%d %d//%d\n", a, a, b, b, b + 1, b + 1, a + 1, a + 1
        }
        base += 17 * 25
    }
    BEGIN {
        base = 0
        ellipsoid(0, 0, 1.6, 2.0, 0.8, 0.7)
        ellipsoid(2.1, 0, 2.0, 0.5, 0.35, 0.4)
        ellipsoid(-1.3, -0.45, 0.55, 0.18, 0.18, 0.6)
        ellipsoid(-1.3, 0.45, 0.55, 0.18, 0.18, 0.6)
        ellipsoid(1.3, -0.45, 0.55, 0.18, 0.18, 0.6)
        ellipsoid(1.3, 0.45, 0.55, 0.18, 0.18, 0.6)
    }' > "$obj"
osgconv -O noRotation "$obj" "$out/cow.osgt" > /dev/null 2>&1
echo "wrote $out/cow.osgt (a stand-in for OpenSceneGraph-Data's cow)"
