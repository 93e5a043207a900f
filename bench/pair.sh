# Sourced by bench/compare.sh and bench/devices.sh: one paired timing.
#   pair NAME COMMAND_A COMMAND_B [NOTE]
# runs A and B in turn (A B A B ...; $runs pairs after one warm-up pair) with bench/process_cpu.py
# --vs, or with the paired timer of PAIR_TIMER ("PROGRAM ARGS", called as
# PROGRAM ARGS -n RUNS --vs 'COMMAND_B' -- COMMAND_A and read from its rows "A cpu s",
# "B cpu s" and "A/B cpu", each MIN MEDIAN MAX); each command is one string, split as a shell
# splits words (no shell: `env VAR=VALUE PROGRAM ...` sets a variable). Prints
#   NAME  B's median CPU s  A's median CPU s  median of the pairwise ratios A/B  NOTE
# and appends the ratio to the array `ratios`.
pair() {
  local name=$1 a=$2 b=$3 note=${4:-} out ratio ca cb
  if [ -n "${PAIR_TIMER:-}" ]; then
    # shellcheck disable=SC2086
    out=$($PAIR_TIMER -n "$runs" --vs "$b" -- $a 2>&1) || true
  else
    out=$(python3 "$(dirname "${BASH_SOURCE[0]}")/process_cpu.py" -n "$runs" --vs "$b" "$a" 2>&1) ||
      true
  fi
  ratio=$(awk '$1 == "A/B" && $2 == "cpu" { print $4 }' <<<"$out")
  ca=$(awk '$1 == "A" && $2 == "cpu" { print $5 }' <<<"$out")
  cb=$(awk '$1 == "B" && $2 == "cpu" { print $5 }' <<<"$out")
  if [ -z "$ratio" ]; then
    printf '%-40s failed: %s\n' "$name" "$(tail -1 <<<"$out")"
    return
  fi
  ratios+=("$ratio")
  printf '%-40s %9s %9s %9s %s\n' "$name" "${cb:--}" "${ca:--}" "$ratio" "$note"
}
