#!/usr/bin/env bash
# The bash completion of blocksim (`blocksim help --format bash`, installed as
# share/bash-completion/completions/blocksim): source it, set COMP_WORDS and COMP_CWORD as bash
# does when Tab is pressed, call the completion function, compare COMPREPLY with what a user
# expects there.
#
#   bash tests/cli/completion_test.sh build/cli/blocksim.bash build/blocksim
set -u
completion=${1:?usage: completion_test.sh BLOCKSIM.bash BLOCKSIM}
exe=${2:?usage: completion_test.sh BLOCKSIM.bash BLOCKSIM}
# shellcheck source=/dev/null
source "$completion" || { echo "FAIL: cannot source $completion"; exit 1; }

failures=0

# The completions of the command line "$@" (the last word is the one being completed), sorted,
# one per line.
complete_line() {
  COMP_WORDS=("$@")
  COMP_CWORD=$(($# - 1))
  COMPREPLY=()
  _blocksim
  printf '%s\n' "${COMPREPLY[@]}" | LC_ALL=C sort
}

# expect WANT WORD...: the completions of WORD... are the lines of WANT.
expect() {
  local want got
  want=$(printf '%s\n' "$1" | LC_ALL=C sort)
  shift
  got=$(complete_line "$@")
  if [[ $got != "$want" ]]; then
    echo "FAIL: completing '$*'"
    echo "  expected: $(echo "$want" | tr '\n' ' ')"
    echo "  got:      $(echo "$got" | tr '\n' ' ')"
    failures=$((failures + 1))
  else
    echo "ok: '$*' -> $(echo "$got" | tr '\n' ' ')"
  fi
}

# The function is registered for the command.
if ! complete -p blocksim 2>/dev/null | grep -q -- '-F _blocksim blocksim'; then
  echo "FAIL: 'complete -p blocksim' does not name _blocksim"
  failures=$((failures + 1))
fi

# Commands.
expect run blocksim ru
expect $'sweep\nsweep-merge' blocksim sw
expect $'--help\n--version' blocksim --
# Options of the command, and only of it.
expect --figures blocksim run --fig
expect --figures blocksim rerun --fig
expect "" blocksim sweep --fig          # sweep writes no figures
expect $'--fix-input\n--fix-output\n--fix-state' blocksim trim --fix
expect $'--x\n--xlabel' blocksim plot --x
# Enumerations: the values the option's help lists, for this command.
expect $'csv\nmat\nboth' blocksim run --format ''
expect $'json\nmat\nboth' blocksim linearize --format ''
expect $'cvode-bdf\ncvode-adams' blocksim sweep --solver cvode
expect $'markdown\nman' blocksim help --format ma
# A free value (a number): nothing is offered.
expect "" blocksim run --t-end ''
# Bash splits --set mu=1 and --w -2:3:400 at = and : (COMP_WORDBREAKS): still a free value.
expect "" blocksim run --set mu = ''
expect "" blocksim run --set mu =
expect "" blocksim bode --w -2 : ''

# Block types, from the blocksim being completed (`blocksim blocks --list`).
expect "$("$exe" blocks --list | cut -f2 | grep '^Ste')" "$exe" blocks Ste
expect --list "$exe" blocks --li

# Files and directories, in a temporary folder.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/x.xdir" "$tmp/results"
touch "$tmp/x.xml" "$tmp/x.xsd" "$tmp/x.xml.bak" "$tmp/a.xml" "$tmp/x.csv" "$tmp/r.json" \
      "$tmp/r.csv" "$tmp/op.json"
cd "$tmp" || exit 1
expect $'x.xdir\nx.xml' blocksim run x.x             # a diagram: *.xml (and directories)
expect $'x.xdir\nx.xml' blocksim check --t-end 5 x.x # after an option and its value
expect $'op.json\nr.json\nresults\nx.xdir' blocksim run FOO.xml --initial ''  # OP.json: *.json
expect $'r.csv\nresults\nx.csv\nx.xdir' blocksim plot ''              # RUN.csv...
expect $'r.json\nop.json\nresults\nx.xdir' blocksim rerun ''          # RUN.json
expect $'results\nx.xdir' blocksim run x.xml --out ''                # DIR: directories only
expect $'results\nx.xdir' blocksim sweep-merge ''                   # DIR...
expect $'r.csv\nr.json' blocksim report --report-file r.     # FILE: any file

if ((failures > 0)); then
  echo "$failures completion check(s) failed"
  exit 1
fi
echo "all completion checks passed"
