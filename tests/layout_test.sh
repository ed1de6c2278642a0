#!/usr/bin/env bash
# layout_test.sh SOURCE_DIR [BUILD_DIR]: the dependency rules of the README's Layout section,
# read from its `rooms` block, hold on the tree:
#   - a file includes headers of its own room, of rooms before it in its layer's line, and of
#     lower layers only (designer -> ocp -> dynamics; runtime includes nothing of ours);
#   - an `_impl.h` header is included from its own folder only (and by the white-box unit
#     tests under tests/, which may look inside a room);
#   - no two object files call each other, directly or round a loop (nm of BUILD_DIR's
#     libraries; tsort finds the loop).
# Before checking the tree it checks itself: a forbidden edge planted into a copy must fail.
set -u
src=$(cd "$1" && pwd)
build=${2:-}

# "layer: room < room < ..." lines, lowest layer first.
rules() {
    awk '/^## Layout/ { on = 1; next } /^## / { on = 0 }
         on && /^```rooms/ { blk = 1; next } blk && /^```/ { blk = 0 } blk' "$1/README.md"
}

# check TREE: prints every broken rule, exits 1 when there is one.
check() {
    local tree=$1
    rules "$tree" | awk -v tree="$tree" '
        BEGIN { FS = "[: ]+" }
        { layer[NR] = $1; n = 0
          for (i = 2; i <= NF; i++) if ($i != "<" && $i != "") {
              room = $1 "/" $i; if ($i == $1) room = $1
              rank[room] = NR * 100 + (++n); lay[room] = NR } }
        END {
            if (NR == 0) { print "README.md has no rooms block under ## Layout"; exit 1 }
            cmd = "cd " tree " && find dynamics ocp designer runtime -name \"*.[ch]\" -o -name \"*.cpp\" 2>/dev/null"
            while ((cmd | getline f) > 0) files[f] = 1
            close(cmd)
            for (f in files) { h = f; sub(/.*\//, "", h); dir = f; sub(/\/[^\/]*$/, "", dir)
                               if (h ~ /\.h$/) where[h] = dir }
            cmd = "cd " tree " && ls tests/*.c tests/*/*.c 2>/dev/null"
            while ((cmd | getline f) > 0) files[f] = 1
            close(cmd)
            bad = 0
            for (f in files) {
                dir = f; sub(/\/[^\/]*$/, "", dir)
                room = dir # a folder inside a room (runtime/examples) is of that room
                while (!(room in rank) && room ~ /\//) sub(/\/[^\/]*$/, "", room)
                if (room in rank) dir = room
                while ((getline line < (tree "/" f)) > 0) {
                    if (line !~ /^#include "/) continue
                    h = line; sub(/^#include "/, "", h); sub(/".*/, "", h)
                    if (!(h in where)) continue
                    to = where[h]
                    while (!(to in rank) && to ~ /\//) sub(/\/[^\/]*$/, "", to)
                    if (h ~ /_impl\.h$/ && to != dir && dir !~ /^tests/) {
                        printf "%s includes %s: a private header of %s\n", f, h, to; bad = 1; continue }
                    if (dir ~ /^tests/) continue
                    if (!(dir in rank)) { printf "%s: folder %s is in no room of the rules\n", f, dir; bad = 1; continue }
                    if (dir ~ /^runtime/ && to != dir) {
                        printf "%s includes %s (%s): runtime depends on nothing of ours\n", f, h, to; bad = 1; continue }
                    if (rank[to] > rank[dir]) {
                        printf "%s includes %s (%s): %s may not depend on it\n", f, h, to, dir; bad = 1 }
                }
                close(tree "/" f)
            }
            exit bad
        }'
}

# Self-check: a planted edge from the lowest designer room up to the CLI's must be caught.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -r "$src/README.md" "$src/dynamics" "$src/ocp" "$src/designer" "$tmp"/
[ -d "$src/runtime" ] && cp -r "$src/runtime" "$tmp"/
planted=$(ls "$tmp"/designer/config/*.c | head -1)
lib_header=$(cd "$tmp/designer/library" && ls *.h | head -1)
sed -i "1i #include \"$lib_header\"" "$planted"
if check "$tmp" >/dev/null; then
    echo "FAIL: a planted include of $lib_header into ${planted#$tmp/} was not caught"
    exit 1
fi
echo "ok: a planted include of $lib_header into ${planted#$tmp/} is caught"

status=0
if ! out=$(check "$src"); then
    echo "FAIL: the tree breaks the rules of README.md's Layout section:"
    echo "$out"
    status=1
else
    echo "ok: every #include follows the rules of README.md's Layout section"
fi

if [ -n "$build" ]; then
    # Object-level calls: A -> B when A uses a symbol B defines (B's static library members).
    nm -A --defined-only "$build"/dynamics/*.a "$build"/ocp/*.a "$build"/designer/*.a 2>/dev/null |
        awk '$2 ~ /^[TDRB]$/ { split($1, p, ":"); print $3, p[2] }' | sort -u >"$tmp/defs"
    nm -A --undefined-only "$build"/dynamics/*.a "$build"/ocp/*.a "$build"/designer/*.a 2>/dev/null |
        awk '{ split($1, p, ":"); print $NF, p[2] }' | sort -u >"$tmp/uses"
    if [ ! -s "$tmp/defs" ]; then
        echo "FAIL: no object files under $build"
        exit 1
    fi
    join "$tmp/uses" "$tmp/defs" | awk '$2 != $3 { print $2, $3 }' | sort -u >"$tmp/edges"
    if ! tsort "$tmp/edges" >/dev/null 2>"$tmp/loop"; then
        echo "FAIL: object files that call each other round a loop:"
        grep -v "input contains a loop" "$tmp/loop" | sed 's/^tsort: /  /'
        status=1
    else
        echo "ok: no loop among the $(cut -d' ' -f1 "$tmp/edges" | sort -u | wc -l) object files that call others"
    fi
fi
exit $status
