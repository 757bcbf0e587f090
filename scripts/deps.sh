# SPDX-License-Identifier: MIT
# shellcheck shell=bash
# Sourced by demo.sh and test.sh: installs the Debian 12 packages the build needs, when any is
# missing (apt-get, with sudo when not root). Set OSGTRILINEAR_SKIP_DEPS=1 to skip the check.
#   osgtrilinear_install_deps        the nodekit, its plugins and examples (demo.sh)
#   osgtrilinear_install_deps test   also the tests, benchmarks and tools they run (test.sh)

OSGTRILINEAR_PACKAGES=(
    g++ pkg-config cmake ninja-build
    libopenscenegraph-dev openscenegraph libosmesa6-dev libegl-dev libegl-mesa0 libglm-dev
)
OSGTRILINEAR_TEST_PACKAGES=(
    clang libgtest-dev libbenchmark-dev
    xvfb xauth
)

osgtrilinear_install_deps()
{
    if [ "${OSGTRILINEAR_SKIP_DEPS:-0}" = 1 ]; then
        return 0
    fi
    local wanted=("${OSGTRILINEAR_PACKAGES[@]}")
    if [ "${1:-}" = test ]; then
        wanted+=("${OSGTRILINEAR_TEST_PACKAGES[@]}")
    fi
    local missing=() pkg
    for pkg in "${wanted[@]}"; do
        dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
    done
    if [ ${#missing[@]} -eq 0 ]; then
        return 0
    fi
    echo "== installing missing packages: ${missing[*]}"
    local sudo=()
    if [ "$(id -u)" -ne 0 ]; then
        if ! command -v sudo >/dev/null 2>&1; then
            echo "error: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2
            return 1
        fi
        sudo=(sudo)
    fi
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
        "${missing[@]}"
}
