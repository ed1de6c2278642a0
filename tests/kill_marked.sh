#!/usr/bin/env bash
# Kills every process that carries the environment entry MARK (as it started: /proc's
# environ), but this one, its caller and TEST_PID, then removes DIR.
# usage: kill_marked.sh MARK DIR TEST_PID
mark=$1 dir=$2 test_pid=$3
for e in /proc/[0-9]*/environ; do
  pid=${e#/proc/} pid=${pid%/environ}
  [ "$pid" = "$$" ] || [ "$pid" = "$PPID" ] || [ "$pid" = "$test_pid" ] && continue
  grep -qxzF "$mark" "$e" 2>/dev/null && kill -9 "$pid" 2>/dev/null
done
rm -rf "$dir"
