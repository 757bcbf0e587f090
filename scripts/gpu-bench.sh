#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The paper's benchmark and the render benchmark on a GPU, through the EGL backend, on a machine
# without package registries: everything the two benchmarks need is packed here into one folder
# that travels, and run there.
#
#   scripts/gpu-bench.sh pack [BUNDLE]        here: builds (Release) and gathers into BUNDLE
#                                             (default: gpu-bundle) the benchmarks, the nodekit,
#                                             its plugins, OpenSceneGraph's libraries and
#                                             plugins, and GLVND (libEGL/libOpenGL); no Mesa
#   scripts/gpu-bench.sh run [BUNDLE] [OUT]   there: runs both benchmarks with
#                                             OSGTRILINEAR_HEADLESS=egl and writes OUT (default:
#                                             gpu-out): paper_table.md, paper_depth.png,
#                                             render.txt, gl.txt
#   scripts/gpu-bench.sh check [BUNDLE] [OUT] pack, then run the bundle here (EGL on Mesa's
#                                             llvmpipe), with the quick settings
#
# The bundle does not carry glibc, libstdc++ or the GPU driver: the machine that runs it has its
# own (the driver's EGL vendor file is looked up in the usual folders, and in
# /usr/local/nvidia/share/glvnd/egl_vendor.d). Set GPU_BENCH_QUICK=1 for a short run, and
# GPU_BENCH_PAPER_ARGS / GPU_BENCH_RENDER_ARGS to pass other arguments.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

pack()
{
    local bundle="${1:-gpu-bundle}" build="${OSGTRILINEAR_BUILD_DIR:-build}"
    cd "$here"
    # shellcheck source=scripts/deps.sh
    source scripts/deps.sh
    osgtrilinear_install_deps
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$build" --parallel 2 --target osgtrilinear_bench_paper osgtrilinear_bench_render \
        osgdb_deform osgdb_serializers_osgtrilinear
    rm -rf "$bundle"
    mkdir -p "$bundle/bin" "$bundle/lib"
    cp "$build"/bin/osgtrilinear_bench_paper "$build"/bin/osgtrilinear_bench_render "$bundle/bin/"

    # The nodekit's libraries and plugins, then every library they need but glibc's, the C++
    # runtime's and Mesa's (the GPU machine has its own driver).
    cp -a "$build"/lib/*.so* "$bundle/lib/"
    local osgplugins
    osgplugins="$(find "$build/lib" -maxdepth 1 -type d -name 'osgPlugins-*' | head -n 1)"
    [ -n "$osgplugins" ] && cp -a "$osgplugins" "$bundle/lib/"
    local sysplugins
    sysplugins="$(dirname "$(ldconfig -p | awk '/libosg\.so\./ {print $NF; exit}')")"
    local version
    version="$(basename "$osgplugins")"
    # OSG's own plugins the benchmarks read or write with (PNG, the native formats).
    for p in osgdb_png osgdb_osg osgdb_deprecated_osg osgdb_serializers_osg \
        osgdb_serializers_osganimation; do
        [ -f "$sysplugins/$version/$p.so" ] && cp "$sysplugins/$version/$p.so" "$bundle/lib/$version/"
    done
    {
        ldd "$bundle"/bin/* "$bundle"/lib/*.so* "$bundle/lib/$version"/*.so 2>/dev/null |
            awk '$2 == "=>" && $3 ~ /^\// {print $3}'
        # GLVND: the EGL loader and the GL dispatch the entry library routes to.
        for l in libEGL.so.1 libOpenGL.so.0 libGL.so.1 libGLX.so.0 libGLdispatch.so.0; do
            ldconfig -p | awk -v l="$l" '$1 == l {print $NF; exit}'
        done
    } | sort -u | while read -r lib; do
        case "$(basename "$lib")" in
        libc.so* | libm.so* | libdl.so* | libpthread.so* | librt.so* | ld-linux* | libstdc++.so* | \
            libgcc_s.so* | libOSMesa.so* | libLLVM* | libglapi.so* | *mesa* | libgallium*) ;;
        *) [ -e "$bundle/lib/$(basename "$lib")" ] || cp -L "$lib" "$bundle/lib/" ;;
        esac
    done
    cp "$here/scripts/gpu-bench.sh" "$bundle/gpu-bench.sh"
    echo "== packed $bundle: $(du -sh "$bundle" | cut -f1)"
}

run()
{
    local bundle out
    bundle="$(cd "${1:-gpu-bundle}" && pwd)"
    out="${2:-gpu-out}"
    mkdir -p "$out"
    out="$(cd "$out" && pwd)"
    local version
    version="$(basename "$(find "$bundle/lib" -maxdepth 1 -type d -name 'osgPlugins-*' | head -n 1)")"
    export LD_LIBRARY_PATH="$bundle/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
    export OSG_LIBRARY_PATH="$bundle/lib"
    export OSGTRILINEAR_HEADLESS="${OSGTRILINEAR_HEADLESS:-egl}"
    # The driver's EGL vendor file, where GLVND would not look for it.
    if [ -z "${__EGL_VENDOR_LIBRARY_FILENAMES:-}" ] &&
        ! ls /usr/share/glvnd/egl_vendor.d/*.json /etc/glvnd/egl_vendor.d/*.json >/dev/null 2>&1; then
        for f in /usr/local/nvidia/share/glvnd/egl_vendor.d/*.json; do
            [ -f "$f" ] && export __EGL_VENDOR_LIBRARY_FILENAMES="$f" && break
        done
    fi
    local paper_args render_args
    if [ "${GPU_BENCH_QUICK:-0}" = 1 ]; then
        paper_args="${GPU_BENCH_PAPER_ARGS:---quick}"
        render_args="${GPU_BENCH_RENDER_ARGS:---quick}"
    else
        paper_args="${GPU_BENCH_PAPER_ARGS:-}"
        render_args="${GPU_BENCH_RENDER_ARGS:-}"
    fi
    [ -n "$version" ] || echo "warning: no osgPlugins folder in $bundle" >&2
    echo "== backend $OSGTRILINEAR_HEADLESS, vendor file ${__EGL_VENDOR_LIBRARY_FILENAMES:-GLVND folders}" |
        tee "$out/gl.txt"
    echo "== osgtrilinear_bench_paper $paper_args --out $out"
    # shellcheck disable=SC2086 # the arguments are meant to split
    "$bundle/bin/osgtrilinear_bench_paper" $paper_args --out "$out" 2>&1 | tee "$out/paper.txt"
    echo "== osgtrilinear_bench_render $render_args"
    # shellcheck disable=SC2086
    "$bundle/bin/osgtrilinear_bench_render" $render_args 2>&1 | tee "$out/render.txt"
    grep -h "^headless\|^GL:" "$out/paper.txt" "$out/render.txt" | sort -u | tee -a "$out/gl.txt"
}

cmd="${1:-}"
shift || true
case "$cmd" in
pack) pack "$@" ;;
run) run "$@" ;;
check)
    bundle="${1:-gpu-bundle}"
    pack "$bundle"
    GPU_BENCH_QUICK=1 run "$bundle" "${2:-gpu-out}"
    ;;
*)
    sed -n '3,21p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
    exit 2
    ;;
esac
