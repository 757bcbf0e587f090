#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs every command line of the docs (README.md, docs/*.md, plugins/README.md) against a build
# tree, as a user pastes them, and compiles their C++ programs: the test "DocCommandLines"
# (tests/plugins/CMakeLists.txt).
#
# The convention (docs/GUIDE.md, "The docs' command lines"): a fenced block opened with ```bash
# is run; the blocks of one file run in order, in one bash process with `set -e`, so later
# blocks use the files and variables of earlier ones. A block opened with ```sh is shown but
# not run (it installs packages, builds everything or needs a GPU); it is still parsed with
# `bash -n`, so an unquoted parenthesis fails there too. No heredocs in ```bash blocks. A
# ```cpp block with a main() is a whole program, and the next ```cmake block after it (before
# the next program) is its CMakeLists.txt, the program being main.cpp: each program is built
# with exactly those lines against this build installed into a scratch prefix (with the compiler
# in $DOC_CXX, default c++), so that a doc whose program and CMake lines disagree (a library the
# program calls and the lines do not link) fails. A program without CMake lines fails too.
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

# Every header the docs name (<osgTrilinear/...>: GUIDE's "which class for what" table, the
# programs, the prose) is a public header of the source tree; CHANGES.md names past ones too.
for doc in "${docs[@]}"; do
    [ "$(basename "$doc")" = CHANGES.md ] && continue
    while read -r header; do
        name="${header#<}"
        name="${name%>}"
        found=""
        for dir in "$src"/osgTrilinear/include "$src"/osgTrilinear/*/include; do
            [ -f "$dir/$name" ] && found=1
        done
        [ -n "$found" ] || {
            echo "docs test: ${doc#"$src"/} names $header, which is no public header" >&2
            exit 1
        }
    done < <(grep -oE '<osgTrilinear/[A-Za-z/]+>' "$doc" | sort -u)
done
ran=0
programs_found=()

# Each program is a project of its own: main.cpp and the doc's CMake lines as its
# CMakeLists.txt, configured against the install prefix only (no package registry, no build
# tree), built and linked. Built one after the other while the command lines run (they take
# longer than the lines do).
build_programs() {
    local entry rel program at project
    cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" 2>&1 || {
        cat "$work/install.log" >&2
        echo "docs test: cmake --install of the build tree failed" >&2
        return 1
    }
    for entry in "$@"; do
        rel="${entry%%:*}"
        program="${entry#*:}"
        at="$(sed -n '1s/#line \([0-9]*\).*/\1/p' "$program")"
        project="${program%.cpp}"
        mkdir -p "$project"
        cp "$program" "$project/main.cpp"
        cp "${program%.cpp}.cmake" "$project/CMakeLists.txt"
        if ! cmake -S "$project" -B "$project/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
            -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_BUILD_TYPE=Release \
            -DCMAKE_CXX_COMPILER="${DOC_CXX:-c++}" > "$project/configure.log" 2>&1; then
            cat "$project/configure.log" >&2
            echo "docs test: the CMake lines after the C++ program at line $at of $rel do not" \
                "configure" >&2
            return 1
        fi
        if ! cmake --build "$project/build" > "$project/build.log" 2>&1; then
            cat "$project/build.log" >&2
            echo "docs test: the C++ program at line $at of $rel does not build with the CMake" \
                "lines after it" >&2
            return 1
        fi
        echo "docs test: built the C++ program at line $at of $rel"
    done
}
for doc in "${docs[@]}"; do
    rel="${doc#"$src"/}"
    name="$(echo "$rel" | tr '/.' '__')"
    script="$work/$name.sh"
    # bash blocks into one script with a marker before each line (not after a line continued
    # with a backslash); sh blocks into a script only parsed; each cpp block with a main() into
    # a file of its own, the next cmake block into its CMakeLists.txt beside it (a program
    # without one is listed in the .missing file).
    awk -v rel="$rel" -v script="$script" -v checked="$work/$name.sh-only.sh" \
        -v programs="$work/$name.program" -v missing="$work/$name.missing" '
        BEGIN {
            print "set -eE" > script
            print "trap '\''echo \"docs test: $__doc_at failed (exit $?): $BASH_COMMAND\" >&2'\'' ERR" > script
            printf "" > checked
            printf "" > missing
        }
        /^```/ {
            if (block == "") {
                block = substr($0, 4); sub(/[ \t].*/, "", block); if (block == "") block = "other"
                if (block == "bash") { blocks++; print "# " rel ":" NR > script }
                if (block == "cpp") { code = "#line " (NR + 1) " \"" rel "\"\n"; at = NR + 1 }
                if (block == "cmake") { lists = "" }
            } else {
                if (block == "cpp" && code ~ /int main\(/) {
                    if (pending) print pending > missing
                    file = programs (++nprograms) ".cpp"; printf "%s", code > file; close(file)
                    pending = at
                }
                if (block == "cmake" && pending) {
                    file = programs nprograms ".cmake"; printf "%s", lists > file; close(file)
                    pending = ""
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
        block == "cmake" { lists = lists $0 "\n" }
        END {
            if (pending) print pending > missing
            print blocks + 0 > (script ".count")
        }' "$doc"
    while read -r at; do
        echo "docs test: the C++ program at line $at of $rel has no \`\`\`cmake block after it" \
            "(its CMakeLists.txt, before the next program)" >&2
        exit 1
    done < "$work/$name.missing"
    parse "$work/$name.sh-only.sh" "$doc" "$rel" sh
    for program in "$work/$name".program*.cpp; do
        [ -e "$program" ] && programs_found+=("$rel:$program")
    done
    parse "$work/$name.sh" "$doc" "$rel" bash
done
if [ "${#programs_found[@]}" -eq 0 ]; then
    echo "docs test: no C++ program (a \`\`\`cpp block with main()) found" >&2
    exit 1
fi
build_programs "${programs_found[@]}" &
builder=$!
trap 'kill "$builder" 2> /dev/null || true' EXIT # a failing command line ends the builds too
for doc in "${docs[@]}"; do
    rel="${doc#"$src"/}"
    script="$work/$(echo "$rel" | tr '/.' '__').sh"
    count="$(cat "$script.count")"
    [ "$count" -gt 0 ] || continue
    echo "== $rel: $count block(s)"
    # Shown as it runs, and kept: an example line whose lattice folds over (the nodekit's
    # warning) fails the test, since a user copying it would get a model drawn inside out.
    (cd "$work" && bash "$script") 2>&1 | tee "$script.out"
    if grep -q "the lattice folds over" "$script.out"; then
        echo "docs test: a command line of $rel deforms a model into a folded lattice:" >&2
        grep "the lattice folds over" "$script.out" >&2
        exit 1
    fi
    ran=$((ran + count))
done
if [ "$ran" -eq 0 ]; then
    echo "docs test: no \`\`\`bash block found" >&2
    exit 1
fi
wait "$builder" || exit 1
echo "docs test: $ran block(s) ran, ${#programs_found[@]} program(s) built"
