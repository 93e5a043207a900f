#!/usr/bin/env bash
# A 16-run sweep of diagrams/cobot/exp_7_3_line.xml (--vary loop.G3=5:1:20, one metric) with
# --jobs 1 and --jobs 2: wall and CPU seconds (user + sys, /usr/bin/time) of the whole sweep,
# median of RUNS runs each, taken in turn (1 2 1 2 ...) so a drift of the machine's load hits
# both alike. The diagram is compiled once per sweep; the runs share it.
#
# On a shared machine the speed-up is bounded by the cores that are really free: the script
# prints the load average before and after and the estimate  free = cores - load  (a 1-minute
# average; other processes take the rest) and the cores each sweep received (CPU / wall). A
# speed-up below 2 with CPU(2)/CPU(1) near 1 and jobs 2 receiving no more cores than jobs 1
# means the sweep did no extra work and the machine's other load took the second core.
#
# Usage: bench/bench_sweep.sh [BUILD_DIR] [RUNS]; the last line is
#   speed-up jobs 2 over jobs 1 (wall): X
set -euo pipefail
build=${1:-build}
runs=${2:-3}
bin="$build/blocksim"
diagram=diagrams/cobot/exp_7_3_line.xml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

load() { cut -d' ' -f1 /proc/loadavg; }
cores=$(nproc)
echo "cores: $cores; load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "free cores (estimate, cores - 1-min load): $(awk -v c="$cores" -v l="$(load)" 'BEGIN { f = c - l; print (f < 0 ? 0 : f) }')"
if [ "$(cat /proc/sys/kernel/sched_autogroup_enabled 2>/dev/null || echo 0)" = 1 ]; then
  echo "sched_autogroup is on: this session's threads share one CPU weight against other busy" \
       "sessions, so on a loaded machine a second thread may receive no more CPU"
fi

one() {  # jobs -> "wall cpu" of one sweep
  local jobs=$1
  rm -rf "$out/sweep"
  /usr/bin/time -f "%e %U %S" -o "$out/time" "$bin" sweep "$diagram" --vary loop.G3=5:1:20 \
    --metric 'l_err_max=max(abs(l_err))' --jobs "$jobs" --quiet --out "$out/sweep" >/dev/null
  test "$(wc -l < "$out/sweep/sweep.csv")" -eq 17
  awk '{print $1, $2 + $3}' "$out/time"
}

for _ in $(seq "$runs"); do
  one 1 >> "$out/j1"
  one 2 >> "$out/j2"
done
median() {  # column $2 of file $1
  awk -v c="$2" '{print $c}' "$1" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'
}
w1=$(median "$out/j1" 1); c1=$(median "$out/j1" 2)
w2=$(median "$out/j2" 1); c2=$(median "$out/j2" 2)
echo "jobs 1: wall $w1 s, cpu $c1 s (median of $runs)"
echo "jobs 2: wall $w2 s, cpu $c2 s (median of $runs)"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
awk -v c1="$c1" -v w1="$w1" -v c2="$c2" -v w2="$w2" \
  'BEGIN { printf "cores received (cpu / wall): jobs 1 %.2f, jobs 2 %.2f\n", c1 / w1, c2 / w2 }'
awk -v a="$c2" -v b="$c1" 'BEGIN { printf "cpu jobs 2 / jobs 1: %.3f\n", a / b }'
awk -v a="$w1" -v b="$w2" 'BEGIN { printf "speed-up jobs 2 over jobs 1 (wall): %.2f\n", a / b }'
