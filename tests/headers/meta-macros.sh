#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The test "PublicHeadersCloseMetaMacros": every META_Object / META_Node / META_Deformation line
# of a public header ends with ';', so that clang-format (and a reader) does not take the next
# declaration as the macro's continuation and indent it.
#   $1 the source tree
set -euo pipefail
src="$1"
headers=()
while IFS= read -r -d '' h; do headers+=("$h"); done < <(find "$src/osgTrilinear" -path '*/include/osgTrilinear/*' -type f -print0)
[ "${#headers[@]}" -gt 0 ] || { echo "meta test: no public header under $src/osgTrilinear" >&2; exit 1; }
uses=0
bad=0
for h in "${headers[@]}"; do
    while IFS=: read -r line text; do
        uses=$((uses + 1))
        case "$text" in
            *");") ;;
            *) echo "meta test: ${h#"$src"/}:$line: '$text' has no ';'" >&2; bad=1 ;;
        esac
    done < <(grep -nE '^\s*META_[A-Za-z]+\(' "$h" || true)
done
[ "$uses" -gt 0 ] || { echo "meta test: no META_ macro found" >&2; exit 1; }
[ "$bad" = 0 ] || exit 1
echo "meta test: $uses META_ uses in ${#headers[@]} public headers, each closed with ';'"
