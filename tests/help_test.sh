#!/usr/bin/env bash
# The command line explains itself: --help, help [COMMAND], COMMAND --help (exit 0, each
# option with its default), --version (the commit run.yaml records), --jobs defaulting to
# the CPUs, an option a command has not, and the man page installed with the tool.
# Arguments: gaitdesign, the source directory, the build directory.
. "$(dirname "$0")/lib.sh"
src=$2
build=$3
"$gd" --help >"$tmp/h.txt" 2>&1
check "--help exits 0 ($?)" $?
for c in run analyze merge; do
  grep -q "^usage: gaitdesign $c\|^       gaitdesign $c" "$tmp/h.txt"
  check "--help names the command $c" $?
done
"$gd" help >"$tmp/h2.txt" 2>&1 && cmp -s "$tmp/h.txt" "$tmp/h2.txt"
check "help prints what --help prints, exit 0" $?
opts_run="--out --jobs --shard --merge --wait --quiet"
opts_analyze="--out --wait --quiet"
opts_merge="--wait --quiet"
for c in run analyze merge; do
  "$gd" $c --help >"$tmp/$c.txt" 2>"$tmp/$c.err"
  rc=$?
  check "$c --help exits 0 ($rc) with nothing on stderr" $([ $rc = 0 ] && [ ! -s "$tmp/$c.err" ] && echo 0 || echo 1)
  "$gd" help $c | cmp -s - "$tmp/$c.txt"
  check "help $c prints what $c --help prints" $?
  eval "opts=\$opts_$c"
  missing=""
  for o in $opts; do
    # the option's line, then its default on the next one
    awk -v o="$o" '$1 == o { getline; found = ($1 == "default:") } END { exit !found }' \
      "$tmp/$c.txt" || missing="$missing $o"
  done
  check "$c --help lists each of its options with its default (missing:$missing)" \
    $([ -z "$missing" ] && echo 0 || echo 1)
done
cpus=$(nproc)
grep -q "default: the number of CPUs ($cpus here)" "$tmp/run.txt"
check "--jobs defaults to the number of CPUs ($cpus)" $?
"$gd" help bogus >/dev/null 2>"$tmp/hb.err"
check "help of an unknown command exits 2" $([ $? = 2 ] && echo 0 || echo 1)

"$gd" --version >"$tmp/v.txt" 2>&1
check "--version exits 0" $?
(cd "$tmp" && "$gd" analyze --out "$tmp/an" --quiet >/dev/null 2>&1)
commit=$(sed -n 's/^commit: *//p' "$tmp/an/run.yaml" | tr -d '"')
version=$(sed -n 's/^version: *//p' "$tmp/an/run.yaml" | tr -d '"')
grep -qF "gaitdesign $version (commit $commit)" "$tmp/v.txt"
check "--version says the version and commit run.yaml records ($version, $commit)" $?

for c in analyze merge; do
  "$gd" $c x --jobs 2 >/dev/null 2>"$tmp/j.err"
  rc=$?
  grep -q "^gaitdesign: $c has no --jobs" "$tmp/j.err"
  said=$?
  check "$c --jobs 2 exits 2 ($rc) saying $c has no --jobs" $([ $rc = 2 ] && [ $said = 0 ] && echo 0 || echo 1)
done
"$gd" run --jobs >/dev/null 2>"$tmp/jv.err"
rc=$?
grep -q "needs a value: --jobs N" "$tmp/jv.err"
said=$?
check "run --jobs without N exits 2 ($rc) naming the value it needs" $([ $rc = 2 ] && [ $said = 0 ] && echo 0 || echo 1)
"$gd" run --colour >/dev/null 2>"$tmp/u.err"
rc=$?
grep -q "run has no option '--colour' (gaitdesign help run lists them)" "$tmp/u.err"
said=$?
check "an unknown option exits 2 ($rc) pointing at help" $([ $rc = 2 ] && [ $said = 0 ] && echo 0 || echo 1)

# The man page: every option of run's help is in it, and it is installed with the tool.
missing=""
for o in $opts_run --version; do
  grep -q "^\.[BT]*I* *\\\\-\\\\-${o#--}\|^\.B \\\\-\\\\-${o#--}" "$src/man/gaitdesign.1" || missing="$missing $o"
done
check "the man page describes every option (missing:$missing)" $([ -z "$missing" ] && echo 0 || echo 1)
if command -v man >/dev/null; then
  man -l "$src/man/gaitdesign.1" 2>/dev/null | grep -q "EXIT STATUS"
  check "the man page renders" $?
fi
cmake --install "$build" --prefix "$tmp/inst" >/dev/null 2>&1
check "cmake --install puts the tool and share/man/man1/gaitdesign.1 in place" \
  $([ -x "$tmp/inst/bin/gaitdesign" ] && cmp -s "$tmp/inst/share/man/man1/gaitdesign.1" "$src/man/gaitdesign.1" && echo 0 || echo 1)
finish help
