#!/usr/bin/env bash
# The user guide's worked example is the real output: the table README.md shows under
# "<!-- worked-example" is, line for line and digit for digit, the start of what
# `gaitdesign run` (the built-in library) prints on stdout.
# Arguments: gaitdesign, the source directory.
. "$(dirname "$0")/lib.sh"
readme=$2/README.md
awk '/<!-- worked-example/ { on = 1; next } on && /^```text/ { grab = 1; next }
     grab && /^```/ { exit } grab { print }' "$readme" >"$tmp/shown.txt"
n=$(wc -l <"$tmp/shown.txt")
check "README.md shows a worked example of at least 8 lines ($n)" $([ "$n" -ge 8 ] && echo 0 || echo 1)
(cd "$tmp" && "$gd" run --out "$tmp/builtin" --quiet) >"$tmp/stdout.txt" 2>"$tmp/stderr.txt"
check "the built-in run exits 0 ($?)" $?
head -n "$n" "$tmp/stdout.txt" >"$tmp/real.txt"
if ! cmp -s "$tmp/shown.txt" "$tmp/real.txt"; then
  echo "README.md's worked example differs from the real stdout:"
  diff "$tmp/shown.txt" "$tmp/real.txt"
  false
fi
check "the worked example is the built-in run's stdout, digit for digit" $?
finish readme
