# The preamble the command-line test scripts share; sourced, not run:
#   . "$(dirname "$0")/lib.sh"
# It sets gd (the gaitdesign binary, the script's first argument) and tmp (a scratch
# directory), and on any exit runs what the script registered with at_exit, then removes
# tmp. check records one assertion; finish prints the tally and exits with it.
set -u
gd=$1
tests_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
fails=0
tmp=$(mktemp -d)
gd_exit_hooks=()
at_exit() { # command (a string, run by eval) to run on exit, before tmp is removed
  gd_exit_hooks+=("$1")
}
gd_on_exit() {
  local h
  for h in "${gd_exit_hooks[@]}"; do eval "$h"; done
  rm -rf "$tmp"
}
trap gd_on_exit EXIT
trap 'exit 1' INT TERM
check() { # description, condition result (0 passes)
  if [ "$2" = 0 ]; then echo "ok   $1"; else echo "FAIL $1"; fails=$((fails + 1)); fi
}
finish() { # name of the suite: one line with the tally; exit 1 if a check failed
  [ $fails = 0 ] && echo "all $1 checks passed" || { echo "$fails $1 checks failed"; exit 1; }
}
