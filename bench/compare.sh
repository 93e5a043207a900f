#!/usr/bin/env bash
# Speed of one build against another, benchmark by benchmark: every workload below is run with
# BASE_BUILD's and NEW_BUILD's programs in turn (new, base, new, base ...; RUNS pairs after one
# warm-up pair), and each line gives the median CPU seconds (user + sys of the whole process)
# of both and the median of the pairwise ratios new/base (below 1: the new build is faster).
#
#   bench/compare.sh BASE_BUILD NEW_BUILD [RUNS]        (RUNS default 5; run from anywhere)
#
# Workloads:
#   blocksim run of the generated diagrams of bench/diagrams.py (chain, wide, subsys at 1k, 10k,
#     100k blocks; fcn at 1k and 10k), of every experiment diagrams/cobot/exp_*.xml and of
#     diagrams/demo/van_der_pol.xml; blocksim sweep of bench/bench_sweep.sh (16 runs, jobs 1).
#     The CSV column says whether both builds wrote the same CSV, byte for byte.
#   every C++ benchmark bench/bench_*.cpp built in both builds (BUILD/bench/NAME), with the
#     arguments of ARGS below, as a whole process; one not built in both is listed as skipped
#     (cmake --build BUILD --target NAME builds it).
# Not run: bench/bench_python.py (the Python module, timed against itself) and the scripts
# bench_chapter7.sh / bench_sweep.sh (their workloads are the experiment and sweep lines).
#
# The timer is bench/process_cpu.py --vs; PAIR_TIMER="PROGRAM ARGS" names another paired timer
# (see bench/pair.sh), A being the new build and B the base.
# Last line: the geometric mean and the largest of the ratios.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: bench/compare.sh BASE_BUILD NEW_BUILD [RUNS]" >&2
  exit 2
fi
base=$(cd "$1" && pwd)
new=$(cd "$2" && pwd)
runs=${3:-5}
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
for b in "$base" "$new"; do
  if [ ! -x "$b/blocksim" ]; then
    echo "compare.sh: no $b/blocksim (build the blocksim target)" >&2
    exit 2
  fi
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 "$here/diagrams.py" "$tmp/diagrams"

# Arguments of each C++ benchmark when run here: light settings that exist in every version.
declare -A ARGS=(
  [bench_engine]=""
  [bench_eval_scaling]="1000 10000"
  [bench_fresh_memory]="64"
  [bench_jacobian]=""
  [bench_params]="20"
  [bench_scaling]="--reps 1 --rhs-calls 0"
  [bench_threads]="$root/diagrams/cobot/exp_5_3_line_free_resize.xml 4"
  [bench_vdp]="--runs 1"
)

ratios=()
# shellcheck source=bench/pair.sh
. "$here/pair.sh"
printf '%-40s %9s %9s %9s %s\n' benchmark base_cpu new_cpu new/base csv
run_pair() {  # name, diagram file, extra args...: blocksim run with both builds
  local name=$1 file=$2
  shift 2
  "$base/blocksim" run "$file" --out "$tmp/base" --quiet "$@" >/dev/null
  "$new/blocksim" run "$file" --out "$tmp/new" --quiet "$@" >/dev/null
  local csv=same f
  for f in "$tmp/base"/*.csv; do
    cmp -s "$f" "$tmp/new/$(basename "$f")" || csv=DIFFERS
  done
  rm -rf "$tmp/base" "$tmp/new"
  pair "run $name" "$new/blocksim run $file --out $tmp/new --quiet $*" \
    "$base/blocksim run $file --out $tmp/base --quiet $*" "$csv"
}

while read -r d; do
  run_pair "$d" "$tmp/diagrams/$d.xml"
done < <(python3 "$here/diagrams.py" --list)
for f in "$root"/diagrams/cobot/exp_*.xml "$root/diagrams/demo/van_der_pol.xml"; do
  run_pair "$(basename "$f" .xml)" "$f"
done

sweep="sweep $root/diagrams/cobot/exp_7_3_line.xml --vary loop.G3=5:1:20 --jobs 1 --quiet"
pair "sweep exp_7_3_line (16 runs)" \
  "$new/blocksim $sweep --metric l_err_max=max(abs(l_err)) --out $tmp/sweep_new" \
  "$base/blocksim $sweep --metric l_err_max=max(abs(l_err)) --out $tmp/sweep_base"

for src in "$here"/bench_*.cpp; do
  name=$(basename "$src" .cpp)
  if [ ! -x "$base/bench/$name" ] || [ ! -x "$new/bench/$name" ]; then
    printf '%-40s skipped: not built in both builds\n' "$name"
    continue
  fi
  pair "$name ${ARGS[$name]:-}" "$new/bench/$name ${ARGS[$name]:-}" \
    "$base/bench/$name ${ARGS[$name]:-}"
done

printf '%s\n' "${ratios[@]}" | awk '
  { s += log($1); n += 1; if ($1 > w) w = $1 }
  END { if (n) printf "new/base CPU over %d benchmarks: geometric mean %.3f, largest %.3f\n", n, exp(s / n), w }'
