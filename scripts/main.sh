#!/usr/bin/env bash
# The main job: set up, build, and reproduce every result under results/:
#   results/demo/     the demos: Van der Pol (CSV + JSON), and the DC motor with backlash, the
#                     thermostat and the recorded-push line run (CSV + JSON, figures in
#                     results/figures/<demo>/)
#   results/cobot/    every experiment of the dissertation (CSV + JSON per experiment)
#   results/arm/      every experiment of the KUKA chapter (diagrams/arm/exp_*.xml)
#   results/figures/<run>/  every figure they declare (PNG + SVG + the gnuplot script), one
#                     folder per run so that no run overwrites another's figures
#   results/animations/<run>/  every animation the experiments declare: <id>.mp4 (H.264, needs
#                     ffmpeg) and <id>.html (the interactive viewer, three.js copied beside it)
#   results/report/   the conformance report: index.html (every thesis figure, its block
#                     picture, its experiment's animation viewer, SPEC's facts checked), fails
#                     when a fact fails
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
BUILD_DIR="${BLOCKSIM_BUILD_DIR:-build}"
BLOCKSIM="$BUILD_DIR/blocksim"

"$BLOCKSIM" run diagrams/demo/van_der_pol.xml --out results/demo --quiet
for demo in diagrams/demo/dc_motor_backlash.xml diagrams/demo/thermostat.xml \
            diagrams/cobot/line_push_profile.xml; do
  echo "main: $demo"
  "$BLOCKSIM" run "$demo" --out results/demo --figures results/figures --quiet
done
for exp in diagrams/cobot/exp_*.xml; do
  echo "main: $exp"
  "$BLOCKSIM" run "$exp" --out results/cobot --figures results/figures \
    --animations results/animations --quiet
done
for exp in diagrams/arm/exp_*.xml; do
  echo "main: $exp"
  "$BLOCKSIM" run "$exp" --out results/arm --figures results/figures \
    --animations results/animations --quiet
done
echo "main: $(ls results/cobot/*.csv | wc -l) experiments, $(ls results/figures/*/*.png | wc -l) figures," \
     "$(ls results/animations/*/*.mp4 | wc -l) animations in $(pwd)/results"
echo "main: conformance report"
"$BLOCKSIM" report --out results/report
