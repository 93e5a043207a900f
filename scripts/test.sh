#!/usr/bin/env bash
# Set up, build, and run the whole test suite through ctest; then the sanitizer stage
# (scripts/sanitize.sh: ASan + UBSan build running the unit tests, the bad-input corpus, every
# diagram and the fuzz target for 60 s). BLOCKSIM_SANITIZE=0 skips that stage locally.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
BUILD_DIR="${BLOCKSIM_BUILD_DIR:-build}"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)"
if [ "${BLOCKSIM_SANITIZE:-1}" != 0 ]; then
  bash scripts/sanitize.sh
fi
