#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The test "InfoApp": osgtrilinear_info prints what it is asked for, each value checked against
# a source other than the program: the nodekit's version against CMake's project version, OSG's
# against OSG's own osgversion tool, the serializer plugin's file against the plugin target's
# file (found with no OSG_LIBRARY_PATH: the nodekit puts its folder on osgDB's path), the GPU
# path and both modes' programs on llvmpipe (OpenGL 4.5), the programs refused when the shaders
# are broken, and the settings read back from the environment it was given.
#   $1 the program, $2 the project version, $3 the serializer plugin's file, $4 shaders/
set -euo pipefail
exe="$1"
version="$2"
plugin="$(realpath "$3")"
shaders="$4"
fail() { echo "info test: $*" >&2; echo "--- output:" >&2; cat "$out" >&2; exit 1; }
out="$(mktemp)"
trap 'rm -f "$out"' EXIT

expect() { grep -qF -- "$1" "$out" || fail "no line '$1'"; }

env -u OSG_LIBRARY_PATH -u OSGTRILINEAR_FORCE_CPU OSGTRILINEAR_HEADLESS=osmesa "$exe" > "$out" 2>&1 ||
    fail "exit status $? with the osmesa backend"
expect "  osgTrilinear: $version"
if command -v osgversion > /dev/null; then
    expect "  OpenSceneGraph: $(osgversion --version-number)"
fi
expect "  serializers (osgTrilinear::* in .osgt/.osgb/.osgx): $plugin"
expect "  wrapper osgTrilinear::DeformationGrid: loaded"
expect "  .deform pseudo-loader: $(dirname "$plugin")/osgdb_deform.so"
expect "  headless backend: osmesa (OSGTRILINEAR_HEADLESS=osmesa)"
grep -q '^  GL_RENDERER: .\+' "$out" || fail "no GL_RENDERER"
expect "  GPU path (GL 3.0, GLSL 1.30, 3D textures): supported"
expect "  PRECISE program links: yes"
expect "  HARDWARE program links: yes"
expect "  non-linear deformations drawn by: the GPU"
expect "  OSGTRILINEAR_FORCE_CPU: off (OSGTRILINEAR_FORCE_CPU unset)"
expect "  OSG_LIBRARY_PATH: OSG_LIBRARY_PATH unset"

# Every OSGTRILINEAR_ variable the libraries read (their sources' getenv calls) is registered
# with osg::ApplicationUsage, and shown with its value.
src="$(dirname "$shaders")"
vars="$(grep -rhoE 'getenv\("OSGTRILINEAR_[A-Z_]+"\)' "$src/osgTrilinear" | sed 's/getenv("\(.*\)")/\1/' | sort -u)"
[ -n "$vars" ] || fail "no getenv(\"OSGTRILINEAR_...\") in $src/osgTrilinear"
for var in $vars; do
    grep -q "^  registered $var .*: $var" "$out" || fail "$var is read but not registered"
done

# The settings follow the environment.
env OSGTRILINEAR_FORCE_CPU=1 OSGTRILINEAR_SHADER_PATH=/nowhere OSGTRILINEAR_HEADLESS=osmesa \
    "$exe" > "$out" 2>&1 || fail "exit status $? with the CPU forced"
expect "  non-linear deformations drawn by: the CPU (forced"
expect "  OSGTRILINEAR_FORCE_CPU: on (OSGTRILINEAR_FORCE_CPU=1)"
expect "  OSGTRILINEAR_SHADER_PATH: OSGTRILINEAR_SHADER_PATH=/nowhere"

# Shaders that do not compile (OSGTRILINEAR_SHADER_PATH overrides every file of shaders/): the
# programs do not link, and the CPU draws.
bad="$(mktemp -d)"
for shader in "$shaders"/*; do
    echo "this is not GLSL" > "$bad/$(basename "$shader")"
done
env OSGTRILINEAR_SHADER_PATH="$bad" OSGTRILINEAR_HEADLESS=osmesa "$exe" > "$out" 2>&1 ||
    fail "exit status $? with broken shaders"
rm -rf "$bad"
expect "  PRECISE program links: no ("
expect "  HARDWARE program links: no ("
expect "  non-linear deformations drawn by: the CPU (the nodekit's programs do not link here)"

# Without GL, and an unknown option refused.
"$exe" --no-gl > "$out" 2>&1 || fail "exit status $? with --no-gl"
grep -q "GL_RENDERER" "$out" && fail "--no-gl made a context"
if "$exe" --frob > "$out" 2>&1; then fail "--frob accepted"; fi
expect "--frob"
echo "info test: versions, plugins, context, paths and settings as expected"
