#!/usr/bin/env bash
# runtime_test.sh GAITDESIGN SOURCE_DIR: the controller a robot runs, as a robot's build
# would take it.
#   1. runtime/gaitctl.c compiles alone as C99 with -Wall -Wextra -Werror -pedantic, and
#      calls nothing but libm (its undefined symbols are all libm's);
#   2. every gait of a run gets DIR/<gait>_ctl.h, and the example loop builds from it with
#      its Makefile and a C compiler alone, and answers each sample with a torque line;
#   3. software in the loop (tests/sil/sil_rk4.c: its own RK4 of eq. (1), exact contact):
#      at 1 kHz the exported controller settles on each gait (every period from the 10th
#      cycle within 0.2 % of T_opt, tracking error under 2 % of alpha) without one
#      allocation while it runs, and its period is the tool's own `control: { rate: 1000 }`
#      start scenario's (the same runtime step on the tool's event-driven simulator) to 1e-6.
set -u
bin=$1
src=$(cd "$2" && pwd)
cc=${CC:-cc}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
pass() { echo "ok: $*"; }
fail() {
    echo "FAIL: $*"
    fails=$((fails + 1))
}

# 1. C99 alone, libm alone.
if "$cc" -std=c99 -Wall -Wextra -Werror -pedantic -c "$src/runtime/gaitctl.c" -o "$tmp/gaitctl.o"; then
    pass "runtime/gaitctl.c compiles with $cc -std=c99 -Wall -Wextra -Werror -pedantic -c"
else
    fail "runtime/gaitctl.c does not compile as C99 alone"
fi
libm=$("$cc" -print-file-name=libm.so.6)
others=$(nm -u "$tmp/gaitctl.o" | awk '{ print $2 }' | sed 's/@.*//' | sort -u |
    while read -r s; do nm -D --defined-only "$libm" | awk '{ print $3 }' | sed 's/@.*//' |
        grep -qx "$s" || echo "$s"; done)
if [ -z "$others" ] && [ -n "$(nm -u "$tmp/gaitctl.o")" ]; then
    pass "gaitctl.o calls libm only: $(nm -u "$tmp/gaitctl.o" | awk '{ print $2 }' | tr '\n' ' ')"
else
    fail "gaitctl.o calls outside libm: $others"
fi

# 2. The exported headers and the example loop.
cat >"$tmp/sil.yaml" <<'EOF'
library: sil
analysis: { resonance: { points: 0 }, floquet: false, margins: false }
control: { rate: 1000 }
animation: { cycles: 0 }
gaits:
  - { name: walk_F100, type: walking, alpha: 0.4, F_w: 100 }
  - { name: jog-F100, type: jogging, alpha: 0.4, delta: 0.3, match_area: walk_F100 }
EOF
"$bin" run "$tmp/sil.yaml" --out "$tmp/out" --quiet >/dev/null 2>"$tmp/run.err" ||
    fail "the run failed: $(cat "$tmp/run.err")"
for gait in walk_F100 jog-F100; do
    [ -s "$tmp/out/${gait}_ctl.h" ] && pass "DIR/${gait}_ctl.h written" ||
        fail "no DIR/${gait}_ctl.h"
done
grep -q 'static const struct gaitctl_gait gaitctl_jog_F100 = {' "$tmp/out/jog-F100_ctl.h" &&
    pass "jog-F100's controller is gaitctl_jog_F100" || fail "jog-F100's identifier"
cp -r "$src/runtime" "$tmp/runtime"
if make -s -C "$tmp/runtime/examples" CC="$cc" DIR="$tmp/out" GAIT=jog-F100 >"$tmp/make.log" 2>&1; then
    lines=$(printf '0 0.4 -0.4 0 0\n0.001 0.399 -0.399 -0.1 0.1\n0.002 0.398 -0.398 -0.2 0.2\n' |
        "$tmp/runtime/examples/loop" | awk 'NF == 2 && $1 + 0 == $1' | wc -l)
    [ "$lines" = 3 ] && pass "the example loop builds with make alone and answers 3 samples" ||
        fail "the example loop answered $lines of 3 samples"
else
    fail "the example loop does not build: $(cat "$tmp/make.log")"
fi

# 3. Software in the loop at 1 kHz on each gait, the plant from the config (nominal model:
# m 10 kg, l 1 m: J = m l^2 / 3, G = m g l / 2; walking gamma 20000 N/m).
col() { # col GAIT NAME: a column of summary.csv
    awk -F, -v g="$1" -v c="$2" 'NR == 1 { for (i = 1; i <= NF; i++) k[$i] = i; next }
        $1 == g { print $k[c] }' "$tmp/out/summary.csv"
}
for gait in walk_F100 jog-F100; do
    id=$(printf '%s' "$gait" | tr -c 'A-Za-z0-9_' '_')
    if ! "$cc" -std=c99 -O2 -Wall -Wextra -Werror -pedantic -I "$src/runtime" -I "$tmp/out" \
        -DGAITCTL_HEADER="\"${gait}_ctl.h\"" -DGAITCTL_GAIT="gaitctl_$id" \
        -o "$tmp/sil_$id" "$src/tests/sil/sil_rk4.c" "$src/runtime/gaitctl.c" -lm; then
        fail "sil_rk4.c does not compile for $gait"
        continue
    fi
    T=$(col "$gait" T_opt)
    wql=$(col "$gait" omega_ql)
    gamma=$(col "$gait" gamma)
    Fmax=$(col "$gait" F_max)
    eps=$(col "$gait" eps)
    [ "$Fmax" = inf ] && Fmax=0
    read -r period worst err allocs < <("$tmp/sil_$id" 3.3333333333333335 0.2 100 100 49.05 1 \
        "$gamma" "$Fmax" "$eps" 0.4 "$wql" 1000 40)
    echo "  $gait at 1 kHz: mean period $period s (T_opt $T), worst period $worst of T_opt," \
        "error $err rad, $allocs allocations"
    awk -v w="$worst" 'BEGIN { exit !(w < 0.002) }' &&
        pass "$gait: every period from the 10th cycle within 0.2 % of T_opt" ||
        fail "$gait: a period off T_opt by $worst"
    tool=$(col "$gait" track_period)
    awk -v a="$period" -v b="$tool" 'BEGIN { d = (a - b) / b; exit !(d < 1e-6 && d > -1e-6) }' &&
        pass "$gait: the period is the tool's rate-1000 start scenario's ($tool s) to 1e-6" ||
        fail "$gait: period $period s against the tool's $tool s"
    awk -v e="$err" 'BEGIN { exit !(e < 0.02 * 0.4) }' &&
        pass "$gait: tracking error under 2 % of alpha" || fail "$gait: tracking error $err rad"
    [ "$allocs" = 0 ] && pass "$gait: gaitctl_step made no allocation" ||
        fail "$gait: $allocs allocations while the controller ran"
done

[ $fails = 0 ] || { echo "$fails failed"; exit 1; }
echo "all runtime checks passed"
