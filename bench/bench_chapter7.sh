#!/usr/bin/env bash
# Chapter-7 experiments (diagrams/cobot/exp_7_3_*.xml) under each restart policy:
# CPU seconds (user + sys, /usr/bin/time, median of RUNS runs) with restart="always" (the
# full restart with a new Jacobian at every changed sample hit), restart="reuse" and
# the default restart="auto", and each one's error against an rtol-1e-12 / atol-1e-14 run
# (restart "always") of the same diagram: max over logged columns of
# max_t |y - y_ref| / max_t |y_ref|. OLD_BIN=path/to/blocksim adds a column "old": that
# binary with its default policy (e.g. a build of an earlier commit).
# Usage: [OLD_BIN=...] bench/bench_chapter7.sh [BUILD_DIR] [RUNS]; prints one line per
#   experiment and last: worst always/auto CPU ratio: X
set -euo pipefail
build=${1:-build}
runs=${2:-3}
bin="$build/blocksim"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

cpu() {  # median CPU seconds of $runs runs of: $exe run FILE --out DIR ARGS...
  local f=$1 dir=$2; shift 2
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%U %S" -o "$out/time" "${exe:-$bin}" run "$f" --out "$dir" --quiet "$@" >/dev/null
    awk '{print $1 + $2}' "$out/time"
  done | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'
}

err() {  # relative max error of CSV $1 against CSV $2
  awk -F, 'NR == FNR { if (FNR > 1) for (c = 2; c <= NF; ++c) ref[FNR, c] = $c; next }
           FNR > 1 { for (c = 2; c <= NF; ++c) { d = $c - ref[FNR, c]; if (d < 0) d = -d;
                                                  if (d > e[c]) e[c] = d;
                                                  r = ref[FNR, c]; if (r < 0) r = -r;
                                                  if (r > s[c]) s[c] = r } }
           END { w = 0; for (c in e) { v = e[c] / (s[c] > 0 ? s[c] : 1); if (v > w) w = v }
                 printf "%.3e", w }' "$2" "$1"
}

worst=""
for f in diagrams/cobot/exp_7_3_*.xml; do
  name=$(basename "$f" .xml)
  "$bin" run "$f" --out "$out/ref" --quiet --restart always --rtol 1e-12 --atol 1e-14 >/dev/null
  line=$(printf '%-28s' "$name")
  for p in always reuse auto; do
    c=$(cpu "$f" "$out/$p" --restart "$p")
    e=$(err "$out/$p/$name.csv" "$out/ref/$name.csv")
    line="$line | $p $(printf '%6.3f' "$c") s err $e"
    [ "$p" = always ] && c_always=$c
    [ "$p" = auto ] && c_auto=$c
  done
  if [ -n "${OLD_BIN:-}" ]; then
    c=$(exe=$OLD_BIN cpu "$f" "$out/old")
    e=$(err "$out/old/$name.csv" "$out/ref/$name.csv")
    line="$line | old $(printf '%6.3f' "$c") s err $e"
  fi
  ratio=$(awk -v a="$c_always" -v b="$c_auto" 'BEGIN {printf "%.2f", a / b}')
  echo "$line | always/auto $ratio"
  worst=$(awk -v w="$worst" -v r="$ratio" 'BEGIN {print (w == "" || r < w) ? r : w}')
done
echo "worst always/auto CPU ratio: $worst"
