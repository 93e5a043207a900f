#!/usr/bin/env bash
# Set up, build, and run the whole test suite through ctest; then the sanitizer stage
# (scripts/sanitize.sh: ASan + UBSan build running the unit tests, the bad-input corpus, every
# diagram and the fuzz target for 60 s) and the ThreadSanitizer stage (scripts/tsan.sh: the
# shared-model concurrency test). BLOCKSIM_SANITIZE=0 / BLOCKSIM_TSAN=0 skip them locally.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
BUILD_DIR="${BLOCKSIM_BUILD_DIR:-build}"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)"
if [ "${BLOCKSIM_SANITIZE:-1}" != 0 ]; then
  bash scripts/sanitize.sh
fi
if [ "${BLOCKSIM_TSAN:-1}" != 0 ]; then
  bash scripts/tsan.sh
fi
