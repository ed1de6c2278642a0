# Sourced by the scheduler tests, after they wrote DIR/cleanup.sh (run as
# `cleanup.sh DIR TEST_PID`): gd_guard DIR runs it on any exit of this shell and, through a
# guard process, when the shell is killed outright (a ctest timeout). A cleanup script ends
# with `bash "$GD_KILL_MARKED" MARK DIR TEST_PID`: what still carries MARK in its
# environment is killed and DIR removed.
GD_KILL_MARKED=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/kill_marked.sh
export GD_KILL_MARKED
gd_guard() { # DIR
  gd_guard_dir=$1
  trap '[ -f "$gd_guard_dir/cleanup.sh" ] && bash "$gd_guard_dir/cleanup.sh" "$gd_guard_dir" $$' EXIT
  trap 'exit 1' INT TERM
  setsid bash -c 'while kill -0 "$1" 2>/dev/null; do sleep 1; done
    [ -f "$2/cleanup.sh" ] && bash "$2/cleanup.sh" "$2" "$1"' guard $$ "$1" </dev/null >/dev/null 2>&1 &
}
