#!/usr/bin/env bash
# The main job: set up, build, and reproduce every result under results/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
BUILD_DIR="${BLOCKSIM_BUILD_DIR:-build}"
"$BUILD_DIR/blocksim" run diagrams/demo/van_der_pol.xml --out results --quiet
echo "main: results in $(pwd)/results"
