#!/usr/bin/env bash
# Runs every command line of the docs (README.md, docs/*.md, plugins/README.md) against a build
# tree, as a user pastes them, and compiles their C++ programs: the test "DocCommandLines"
# (tests/plugins/CMakeLists.txt).
#
# The convention (docs/GUIDE.md, "The docs' command lines"): a fenced block opened with ```bash
# is run; the blocks of one file run in order, in one bash process with `set -e`, so later
# blocks use the files and variables of earlier ones. A block opened with ```sh is shown but
# not run (it installs packages, builds everything or needs a GPU); it is still parsed with
# `bash -n`, so an unquoted parenthesis fails there too. No heredocs in ```bash blocks. A
# ```cpp block with a main() is a whole program: it must compile (syntax only, with the
# compiler in $DOC_CXX, default c++, and the nodekit's public headers).
#
# They run in <build>/doc-commands/, where `build` links to the build tree and `scripts` to the
# source's scripts/, so the docs' paths are those of a checkout's root after
# `bash scripts/demo.sh`. osgviewer stops after OSG_RUN_FRAME_COUNT frames, under Xvfb when no
# display is set. Fails on the first failing line, naming its file and line.
#   $1 the source tree, $2 the build tree
set -euo pipefail
src="$(cd "$1" && pwd)"
build="$(cd "$2" && pwd)"

if [ -z "${DISPLAY:-}" ] && [ -z "${OSGTRILINEAR_DOC_XVFB:-}" ]; then
    command -v xvfb-run > /dev/null || { echo "xvfb-run (package xvfb) is not installed" >&2; exit 1; }
    OSGTRILINEAR_DOC_XVFB=1 exec xvfb-run -a -s "-screen 0 640x480x24 -noreset" bash "$0" "$@"
fi

work="$build/doc-commands"
rm -rf "$work"
mkdir -p "$work"
ln -s "$build" "$work/build"
ln -s "$src/scripts" "$work/scripts"
export OSG_RUN_FRAME_COUNT="${OSG_RUN_FRAME_COUNT:-3}"
export OSG_WINDOW="${OSG_WINDOW:-0 0 320 240}" # windows, not full screens

# bash -n on a script made of a doc's blocks; on an error, the doc's line that caused it.
parse() {
    local out line text
    if out="$(bash -n "$1" 2>&1)"; then
        return 0
    fi
    line="$(echo "$out" | sed -n 's/.*line \([0-9]*\):.*/\1/p' | head -1)"
    text="$(sed -n "${line:-0}p" "$1" | sed 's/^__doc_at="[^"]*"; //')"
    echo "docs test: a \`\`\`$4 block of $3 does not parse: $out" >&2
    [ -n "$text" ] && echo "  $3:$(grep -n -F -- "$text" "$2" | head -1 | cut -d: -f1): $text" >&2
    exit 1
}

docs=("$src/README.md" "$src"/docs/*.md "$src/plugins/README.md")
ran=0
compiles=()
for doc in "${docs[@]}"; do
    rel="${doc#"$src"/}"
    name="$(echo "$rel" | tr '/.' '__')"
    script="$work/$name.sh"
    # bash blocks into one script with a marker before each line (not after a line continued
    # with a backslash); sh blocks into a script only parsed; each cpp block with a main() into
    # a file of its own.
    awk -v rel="$rel" -v script="$script" -v checked="$work/$name.sh-only.sh" \
        -v programs="$work/$name.program" '
        BEGIN {
            print "set -eE" > script
            print "trap '\''echo \"docs test: $__doc_at failed (exit $?): $BASH_COMMAND\" >&2'\'' ERR" > script
            printf "" > checked
        }
        /^```/ {
            if (block == "") {
                block = substr($0, 4); sub(/[ \t].*/, "", block); if (block == "") block = "other"
                if (block == "bash") { blocks++; print "# " rel ":" NR > script }
                if (block == "cpp") { code = "#line " (NR + 1) " \"" rel "\"\n" }
            } else {
                if (block == "cpp" && code ~ /int main\(/) {
                    file = programs (++nprograms) ".cpp"; printf "%s", code > file; close(file)
                }
                block = ""
            }
            continued = 0
            next
        }
        block == "bash" {
            if (!continued) printf "__doc_at=\"%s:%d\"; ", rel, NR > script
            print > script
            continued = /\\$/
        }
        block == "sh" { print > checked }
        block == "cpp" { code = code $0 "\n" }
        END { print blocks + 0 > (script ".count") }' "$doc"
    parse "$work/$name.sh-only.sh" "$doc" "$rel" sh
    for program in "$work/$name".program*.cpp; do
        [ -e "$program" ] || continue
        # Compiled while the command lines run (it takes longer than they do).
        (
            if ! "${DOC_CXX:-c++}" -std=c++17 -fsyntax-only -I"$src/osgTrilinear/include" \
                -I"$src/osgTrilinear/math/include" -I"$src/osgTrilinear/lattice/include" \
                -I"$src/osgTrilinear/attachment/include" -I"$src/osgTrilinear/headless/include" \
                "$program"; then
                echo "docs test: the C++ program at line $(sed -n '1s/#line \([0-9]*\).*/\1/p' \
                    "$program") of $rel does not compile" >&2
                exit 1
            fi
        ) &
        compiles+=($!)
    done
    count="$(cat "$script.count")"
    [ "$count" -gt 0 ] || continue
    echo "== $rel: $count block(s)"
    parse "$script" "$doc" "$rel" bash
    (cd "$work" && bash "$script")
    ran=$((ran + count))
done
if [ "$ran" -eq 0 ]; then
    echo "docs test: no \`\`\`bash block found" >&2
    exit 1
fi
programs=0
for pid in "${compiles[@]}"; do
    wait "$pid" || exit 1
    programs=$((programs + 1))
done
if [ "$programs" -eq 0 ]; then
    echo "docs test: no C++ program (a \`\`\`cpp block with main()) found" >&2
    exit 1
fi
echo "docs test: $ran block(s) ran, $programs program(s) compiled"
