#!/usr/bin/env bash
# Bad design: blocks (SPEC 9.1) exit 2 with the file, the line and the key of the fault.
. "$(dirname "$0")/lib.sh"
walk='library: x\ngaits:\n  - name: w\n    type: walking\n    alpha: 0.4\n    F_w: 100\n'
bad() { # name, line, key path expected in the message, yaml
  printf '%b' "$4" >"$tmp/$1.yaml"
  (cd "$tmp" && "$gd" run "$1.yaml" --out "$tmp/out_$1" --quiet) >"$tmp/$1.log" 2>&1
  local rc=$?
  grep -q "$1.yaml:$2: key '$3'" "$tmp/$1.log"
  local named=$?
  check "bad design $1 exits 2 ($rc) naming line $2, key $3" \
    $([ $rc = 2 ] && [ $named = 0 ] && echo 0 || echo 1)
  [ $named = 0 ] || cat "$tmp/$1.log"
}
bad unknown_key 10 'gaits\[0\].design.free.stiffness' \
  "$walk"'    design:\n      period: 0.6\n      free:\n        stiffness: [50, 200]\n'
bad empty_bounds 10 'gaits\[0\].design.free.leg_stiffness' \
  "$walk"'    design:\n      period: 0.6\n      free:\n        leg_stiffness: []\n'
bad equal_bounds 10 'gaits\[0\].design.free.hip_stiffness' \
  "$walk"'    design:\n      period: 0.6\n      free:\n        hip_stiffness: [80, 80]\n'
bad inverted_bounds 11 'gaits\[0\].design.free.F_w' \
  "$walk"'    design:\n      period: 0.6\n      free:\n        leg_stiffness: [50, 200]\n        F_w: [200, 50]\n'
bad wrong_contact_key 10 'gaits\[0\].design.free.delta' \
  "$walk"'    design:\n      period: 0.6\n      free:\n        delta: [0.2, 0.5]\n'
bad period_outside_bracket 8 'gaits\[0\].design.period' \
  "$walk"'    design:\n      period: 3.5\n      free:\n        leg_stiffness: [50, 200]\n'
bad period_and_omega 9 'gaits\[0\].design.omega' \
  "$walk"'    design:\n      period: 0.6\n      omega: 10\n      free:\n        leg_stiffness: [50, 200]\n'
bad swept_period_outside 8 'gaits\[0\].sweep.design_period\[1\]' \
  'library: x\ngaits:\n  - name: w\n    type: walking\n    alpha: 0.4\n    F_w: 100\n    sweep: { design_period: [0.6,\n      9.0] }\n    design: { period: 0.6, free: { leg_stiffness: [50, 200] } }\n'
bad shared_missing_gait 7 'design.gaits\[1\].gait' \
  'library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\ndesign:\n  free: { leg_stiffness: [50, 200] }\n  gaits: [ { gait: w, period: 0.6 },\n           { gait: ghost, period: 0.6 } ]\n'
bad shared_contact_key 5 'design.free.gamma' \
  'library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\ndesign:\n  free: { gamma: [5000, 50000] }\n  gaits: [ { gait: w, period: 0.6 } ]\n'
finish design_config
