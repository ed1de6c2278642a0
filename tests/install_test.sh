#!/usr/bin/env bash
# The installed tree: `cmake --install BUILD --prefix P` into a temporary prefix, then two
# programs of a user's own built against P alone (pkg-config, find_package), each solving
# the built-in walk from code, their omega_opt and effort_rms against summary.csv of P's
# command run of the built-in library (relative 1e-12). The shared library exports the API
# alone (nm -D: gd_ symbols).
set -uo pipefail
src=$1
build=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
P=$tmp/prefix
fails=0
check() { # what, status (0 ok)
  if [ "$2" = 0 ]; then echo "ok   $1"; else echo "FAIL $1"; fails=$((fails + 1)); fi
}

cmake --install "$build" --prefix "$P" >"$tmp/install.log" 2>&1
check "cmake --install" $?
missing=0
for f in bin/gaitdesign include/gaitdesign.h include/gaitctl.h lib/libgaitdesign.so.0 \
  lib/libgaitdesign.a lib/pkgconfig/gaitdesign.pc lib/cmake/gaitdesign/gaitdesignConfig.cmake \
  lib/cmake/gaitdesign/gaitdesignConfigVersion.cmake share/man/man1/gaitdesign.1 \
  share/gaitdesign/runtime/gaitctl.c; do
  [ -e "$P/$f" ] || { echo "     missing: $f"; missing=1; }
done
check "the installed tree has the command, libraries, headers, packages and man page" $missing
(cd "$P" && find . -type f -o -type l | sort) >"$tmp/tree"

soname=$(readelf -d "$P/lib/libgaitdesign.so" | sed -n 's/.*Library soname: \[\(.*\)\]/\1/p')
check "libgaitdesign.so's SONAME is libgaitdesign.so.0 ($soname)" \
  $([ "$soname" = libgaitdesign.so.0 ] && echo 0 || echo 1)
nm -D --defined-only "$P/lib/libgaitdesign.so" | awk '{ print $NF }' |
  grep -v -E '^(_edata|_end|__bss_start|_init|_fini)$' >"$tmp/exports"
n_gd=$(grep -c '^gd_' "$tmp/exports")
others=$(grep -v '^gd_' "$tmp/exports" | head -5 | tr '\n' ' ')
check "nm -D exports $n_gd gd_ symbols and nothing else ($others)" \
  $([ "$n_gd" -gt 20 ] && [ -z "$others" ] && echo 0 || echo 1)

"$P/bin/gaitdesign" run --quiet --out "$tmp/o" >/dev/null 2>"$tmp/run.err"
check "the installed command runs the built-in library" $?

export PKG_CONFIG_PATH=$P/lib/pkgconfig
cc -std=c11 -Wall -Werror -o "$tmp/walk_pc" "$src/tests/consumer/walk.c" \
  $(pkg-config --cflags --libs gaitdesign) -Wl,-rpath,"$P/lib" 2>"$tmp/cc.err"
check "a C program builds with pkg-config --cflags --libs gaitdesign" $?
cmake -S "$src/tests/consumer" -B "$tmp/cm" -DCMAKE_PREFIX_PATH="$P" >"$tmp/cm.log" 2>&1 &&
  cmake --build "$tmp/cm" >>"$tmp/cm.log" 2>&1
check "a C program builds with find_package(gaitdesign)" $?

# omega_opt and effort_rms of walk_F100 in summary.csv against a program's output.
agree() {
  python3 - "$tmp/o/summary.csv" "$1" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
want = next(r for r in rows if r["gait"] == "walk_F100")
got = dict(l.split()[:2] for l in open(sys.argv[2]) if l.startswith(("omega_opt", "effort_rms")))
bad = [k for k in ("omega_opt", "effort_rms")
       if abs(float(got[k]) - float(want[k])) > 1e-12 * abs(float(want[k]))]
print("   ", {k: (got[k], want[k]) for k in ("omega_opt", "effort_rms")})
sys.exit(1 if bad else 0)
PY
}
for prog in "$tmp/walk_pc" "$tmp/cm/walk"; do
  if [ -x "$prog" ]; then
    "$prog" >"$tmp/out" 2>"$tmp/err"
    st=$?
    agree "$tmp/out"
    check "$(basename "$(dirname "$prog")")/$(basename "$prog"): omega_opt and effort_rms are summary.csv's (1e-12)" \
      $([ $st = 0 ] && agree "$tmp/out" >/dev/null && echo 0 || echo 1)
  fi
done
ldd "$tmp/cm/walk" >"$tmp/ldd" 2>&1
grep -q "$P/lib/libgaitdesign.so.0" "$tmp/ldd"
check "the find_package program runs on the installed library" $?

# The user guide's "Use it from C" is this program.
awk '/^## Use it from C/ { s = 1 } s && /^```c$/ { c = 1; next } c && /^```$/ { exit } c' \
  "$src/README.md" >"$tmp/guide.c"
diff -q "$tmp/guide.c" "$src/tests/consumer/walk.c" >/dev/null
check "README's \"Use it from C\" code is tests/consumer/walk.c" $?

echo "installed tree:"
sed 's/^/  /' "$tmp/tree"
[ $fails = 0 ] && echo "all install checks passed" || echo "$fails install checks failed"
[ $fails = 0 ]
