#!/usr/bin/env bash
# What each speed device of the engine gains: the same `blocksim run FILE --out DIR --quiet`
# (the whole program: load, compile, run, CSV) with the device on (as built) and off (its
# switch in the environment), in turn (on, off, on, off ...; RUNS pairs after one warm-up
# pair). Each line: the median CPU seconds (user + sys of the process) off and on, and the
# median of the pairwise ratios on/off (below 1: the device gains; 0.95 is 5 % less CPU).
#
#   bench/devices.sh [BUILD_DIR] [RUNS] [DEVICE ...]   (defaults: build, 7, every device)
#
# Devices and their switches (unset: on):
#   huge_heap   BLOCKSIM_HUGE_PAGES=arrays  HugeHeap off: glibc's heap not steered into
#               MADV_HUGEPAGE memory during load and compile (engine/infra/huge_pages.h)
#   huge_pages  BLOCKSIM_HUGE_PAGES=0       HugeHeap and the arrays' MADV_HUGEPAGE hints off
#   huge_arrays the arrays' hints alone: BLOCKSIM_HUGE_PAGES=arrays (on) against =0 (off)
#   huge_arrays_too  the arrays' hints beside HugeHeap: unset (on) against =heap (off)
#   expr_tape   BLOCKSIM_EXPR_TAPE=0        Fcn expressions run by their muparser parser instead
#               of the plan's inline tape (engine/model/expr_tape.h)
# Workloads: the load-and-compile devices on bench/diagrams.py's chain, wide and subsys at 1k,
# 10k and 100k blocks; the tape on its fcn diagrams (1k, 10k blocks) and
# diagrams/demo/van_der_pol.xml. The timer: see bench/pair.sh (PAIR_TIMER).
# Last line per device: its best and worst on/off ratio.
set -euo pipefail
build=$(cd "${1:-build}" && pwd)
runs=${2:-7}
shift $(($# < 2 ? $# : 2))
devices=("$@")
[ ${#devices[@]} -gt 0 ] || devices=(huge_heap huge_pages huge_arrays huge_arrays_too expr_tape)
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
bin="$build/blocksim"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 "$here/diagrams.py" "$tmp/d"
# shellcheck source=bench/pair.sh
. "$here/pair.sh"

load_compile=()
for kind in chain wide subsys; do
  for n in 1k 10k 100k; do load_compile+=("$tmp/d/${kind}_$n.xml"); done
done
printf '%-40s %9s %9s %9s\n' "device workload" off_cpu on_cpu on/off
for device in "${devices[@]}"; do
  case $device in
    huge_heap) on=BLOCKSIM_HUGE_PAGES=1 off=BLOCKSIM_HUGE_PAGES=arrays files=("${load_compile[@]}") ;;
    huge_pages) on=BLOCKSIM_HUGE_PAGES=1 off=BLOCKSIM_HUGE_PAGES=0 files=("${load_compile[@]}") ;;
    huge_arrays) on=BLOCKSIM_HUGE_PAGES=arrays off=BLOCKSIM_HUGE_PAGES=0 files=("${load_compile[@]}") ;;
    huge_arrays_too) on=BLOCKSIM_HUGE_PAGES=1 off=BLOCKSIM_HUGE_PAGES=heap files=("${load_compile[@]}") ;;
    expr_tape)
      on=BLOCKSIM_EXPR_TAPE=1 off=BLOCKSIM_EXPR_TAPE=0
      files=("$tmp/d/fcn_1k.xml" "$tmp/d/fcn_10k.xml" "$root/diagrams/demo/van_der_pol.xml") ;;
    *) echo "devices.sh: unknown device '$device'" >&2; exit 2 ;;
  esac
  ratios=()
  for f in "${files[@]}"; do
    # both through env, so that both pay its start-up alike (VAR=1 is the default, on)
    pair "$device $(basename "$f" .xml)" "env $on $bin run $f --out $tmp/on --quiet" \
      "env $off $bin run $f --out $tmp/off --quiet"
    for csv in "$tmp/on"/*.csv; do
      cmp -s "$csv" "$tmp/off/$(basename "$csv")" || echo "  $(basename "$csv"): on and off differ"
    done
    rm -rf "$tmp/on" "$tmp/off"
  done
  printf '%s\n' "${ratios[@]}" | sort -g | awk -v d="$device" '
    { r[NR] = $1 } END { if (NR) printf "%s: on/off from %s (best) to %s (worst)\n", d, r[1], r[NR] }'
done
