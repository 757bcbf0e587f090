#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the Debian package of osgTrilinear: the nodekit's libraries, headers, CMake and
# pkg-config files, the osgDB plugins in OpenSceneGraph's own plugin folder (where osgviewer and
# osgconv look with no OSG_LIBRARY_PATH) and the programs osgtrilinear_edit and
# osgtrilinear_info. Prints the .deb's path last. Install it with
#   apt-get install ./build-deb/osgtrilinear_<version>_<arch>.deb
#   OSGTRILINEAR_DEB_BUILD_DIR  build folder (default: build-deb)
#   OSGTRILINEAR_CMAKE_ARGS     extra arguments for the CMake configure step
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/deps.sh
osgtrilinear_install_deps

build="${OSGTRILINEAR_DEB_BUILD_DIR:-build-deb}"
mkdir -p "$build"
# /usr: OpenSceneGraph's own prefix on Debian, so that GNUInstallDirs gives lib/<multiarch> and
# the plugins land in lib/<multiarch>/osgPlugins-<OSG version>.
# shellcheck disable=SC2086 # the extra arguments are meant to split
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr \
    -DOSGTRILINEAR_BUILD_TESTS=OFF -DOSGTRILINEAR_BUILD_BENCHMARKS=OFF \
    -DOSGTRILINEAR_BUILD_EXAMPLES=OFF -DOSGTRILINEAR_BUILD_PLUGINS=ON \
    -DOSGTRILINEAR_BUILD_APPS=ON ${OSGTRILINEAR_CMAKE_ARGS:-} > "$build/configure.log" ||
    { cat "$build/configure.log" >&2; exit 1; }
cmake --build "$build" --parallel 2
(cd "$build" && cpack -G DEB > cpack.log) || { cat "$build/cpack.log" >&2; exit 1; }
ls "$PWD/$build"/osgtrilinear_*.deb | tail -n 1
