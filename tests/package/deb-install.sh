#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The Debian package, installed as a user installs it (issue 33): NOT part of ctest, since it
# needs root and changes the system (it installs the package into /usr and removes it again).
# Run it by hand or in CI, as root, on a machine where no other osgtrilinear package is
# installed:
#   bash tests/package/deb-install.sh
# It builds the package (scripts/deb.sh), checks that its plugins go to OpenSceneGraph's own
# plugin folder, saves a deformed scene with the build's plugins, shows that osgconv without
# OSG_LIBRARY_PATH loses it before the install (the empty-Group trap: the check below can
# fail) and that osgviewer cannot read it, installs the package with apt-get, converts the same
# scene with osgconv and no OSG_LIBRARY_PATH (every property must survive), opens it with
# osgviewer (under Xvfb, a few frames), builds the README's program
# with pkg-config, runs osgtrilinear_info, then purges the package and checks that its files
# are gone.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
[ "$(id -u)" = 0 ] || { echo "deb test: needs root (apt-get install)" >&2; exit 1; }
if [ -n "$(dpkg-query -W -f='${Status}' osgtrilinear 2> /dev/null)" ]; then
    echo "deb test: an osgtrilinear package is installed already; remove it first" >&2
    exit 1
fi
fail() { echo "deb test: $*" >&2; exit 1; }

deb="$(bash scripts/deb.sh | tail -n 1)"
[ -f "$deb" ] || fail "scripts/deb.sh made no package"
build="$(dirname "$deb")"
echo "deb test: built $deb"

# OpenSceneGraph's plugin folder, from OpenSceneGraph's own package.
osgdir="$(dirname "$(dpkg -L libopenscenegraph161 | grep '/osgPlugins-[0-9.]*/osgdb_osg\.so$')")"
[ -d "$osgdir" ] || fail "no OpenSceneGraph plugin folder found"
contents="$(dpkg-deb -c "$deb")"
for plugin in osgdb_serializers_osgtrilinear.so osgdb_deform.so; do
    grep -q " \./${osgdir#/}/$plugin\$" <<< "$contents" ||
        fail "the package does not put $plugin into $osgdir"
done

work="$(mktemp -d)"
removed=0
cleanup() {
    [ "$removed" = 1 ] || apt-get purge -y osgtrilinear > /dev/null 2>&1 || true
    rm -rf "$work"
}
trap cleanup EXIT
bash scripts/models.sh "$work"
(cd "$work" && OSG_LIBRARY_PATH="$build/lib" osgconv 'cow.osgt.twist(90).deform' twisted.osgt \
    > saved.log 2>&1) || { cat "$work/saved.log" >&2; fail "could not save the scene"; }
grep -q 'osgTrilinear::DeformationGrid' "$work/twisted.osgt" || fail "the saved scene has no grid"
grep -q 'ControlPoints' "$work/twisted.osgt" || fail "the saved scene has no control points"

# Before the install OSG's tools do not find the plugins: the conversion loses the grid.
(cd "$work" && env -u OSG_LIBRARY_PATH osgconv twisted.osgt before.osgt > before.log 2>&1) || true
if grep -q 'ControlPoints' "$work/before.osgt" 2> /dev/null; then
    fail "osgconv found the plugins before the install (another copy on the system?)"
fi
viewer() { # osgviewer on the saved scene for a few frames, no OSG_LIBRARY_PATH
    (cd "$work" && env -u OSG_LIBRARY_PATH OSG_RUN_FRAME_COUNT=3 \
        xvfb-run -a osgviewer --window 0 0 160 120 twisted.osgt > "$1" 2>&1)
}
if viewer "$work/viewer-before.log" || ! grep -q 'Unsupported wrapper' "$work/viewer-before.log"; then
    fail "osgviewer read the scene before the install (another copy on the system?)"
fi

apt-get install -y "$deb" > "$work/install.log" 2>&1 ||
    { cat "$work/install.log" >&2; fail "apt-get install failed"; }
echo "deb test: installed"
(cd "$work" && env -u OSG_LIBRARY_PATH -u LD_LIBRARY_PATH osgconv twisted.osgt after.osgt \
    > after.log 2>&1) || { cat "$work/after.log" >&2; fail "osgconv failed after the install"; }
# The whole scene survives: the same file (OSG writes what it read, in the same order).
diff <(grep -v '^#' "$work/twisted.osgt") <(grep -v '^#' "$work/after.osgt") > "$work/diff.txt" ||
    { head -20 "$work/diff.txt" >&2; fail "the converted scene differs from the saved one"; }
echo "deb test: osgconv without OSG_LIBRARY_PATH kept the scene"
viewer "$work/viewer-after.log" || { cat "$work/viewer-after.log" >&2; fail "osgviewer failed"; }
! grep -q 'Unsupported wrapper' "$work/viewer-after.log" ||
    { cat "$work/viewer-after.log" >&2; fail "osgviewer did not find the installed plugins"; }
echo "deb test: osgviewer without OSG_LIBRARY_PATH opened the scene"
# The pseudo-loader too.
(cd "$work" && env -u OSG_LIBRARY_PATH osgconv 'cow.osgt.bend(30,x).deform' bent.osgt > bent.log 2>&1) ||
    { cat "$work/bent.log" >&2; fail "the installed .deform pseudo-loader did not load"; }

# pkg-config: the version, and the README's program built with the package's flags.
[ "$(pkg-config --modversion osgTrilinear)" = "$(sed -n 's/^project(osgTrilinear VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)" ] ||
    fail "pkg-config --modversion osgTrilinear is $(pkg-config --modversion osgTrilinear)"
awk '/^```cpp/ { on = 1; next } /^```/ { if (on && code ~ /int main\(/) { printf "%s", code; exit } on = 0; code = ""; next }
     on { code = code $0 "\n" }' README.md > "$work/main.cpp"
[ -s "$work/main.cpp" ] || fail "no program in README.md"
# shellcheck disable=SC2046 # pkg-config's flags are meant to split
c++ -o "$work/readme" "$work/main.cpp" $(pkg-config --cflags --libs osgTrilinear \
    openscenegraph-osgViewer openscenegraph-osgDB) || fail "the README's program does not build with pkg-config"
echo "deb test: the README's program built with pkg-config"

env -u OSG_LIBRARY_PATH osgtrilinear_info --no-gl > "$work/info.txt" 2>&1 ||
    { cat "$work/info.txt" >&2; fail "osgtrilinear_info failed"; }
grep -qF "serializers (osgTrilinear::* in .osgt/.osgb/.osgx): $osgdir/osgdb_serializers_osgtrilinear.so" \
    "$work/info.txt" || { cat "$work/info.txt" >&2; fail "osgtrilinear_info names another plugin file"; }

apt-get purge -y osgtrilinear > "$work/remove.log" 2>&1 ||
    { cat "$work/remove.log" >&2; fail "apt-get purge failed"; }
removed=1
[ ! -e "$osgdir/osgdb_serializers_osgtrilinear.so" ] || fail "the plugin is still there after removal"
[ ! -e /usr/bin/osgtrilinear_info ] || fail "osgtrilinear_info is still there after removal"
[ -z "$(dpkg-query -W -f='${Status}' osgtrilinear 2> /dev/null)" ] || fail "dpkg still lists the package"
echo "deb test: package built, installed, used without OSG_LIBRARY_PATH and removed"
