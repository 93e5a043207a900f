#!/usr/bin/env bash
# ThreadSanitizer stage: a clang-16 build in build-tsan/ of tests/concurrency/ only
# (the engine, the block libraries, the test support and concurrency_tests) with
# -fsanitize=thread, then runs it (4 threads x 10 runs per diagram sharing one CompiledDiagram,
# each run equal to the serial one bit for bit). Exits non-zero on any reported race.
# To keep CI short: -O1 with line tables only, a unity build (CMAKE_UNITY_BUILD), no
# benchmarks, one target. scripts/test.sh runs this after ctest (BLOCKSIM_TSAN=0 skips it).
# ccache is used when installed unless CCACHE_DISABLE=1.
# Note: TSan sees only instrumented code; races inside uninstrumented shared libraries
# (libmuparser, SUNDIALS) are not reported. blocksim gives every workspace its own parsers
# and solver memory, so nothing of theirs is shared between threads.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh sanitize

BUILD="${BLOCKSIM_TSAN_BUILD_DIR:-build-tsan}"
CLANG_BIN=/usr/lib/llvm-16/bin
TSAN="-fsanitize=thread -fno-omit-frame-pointer"
launcher=()
if [ "${CCACHE_DISABLE:-0}" != 1 ] && command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi

echo "tsan: configure and build $BUILD (clang 16, ThreadSanitizer) ($(date +%T))"
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Tsan "${launcher[@]}" \
  -DCMAKE_CXX_COMPILER="$CLANG_BIN/clang++" \
  -DCMAKE_CXX_FLAGS_TSAN="-O1 -gline-tables-only $TSAN" \
  -DCMAKE_EXE_LINKER_FLAGS_TSAN="$TSAN" -DCMAKE_SHARED_LINKER_FLAGS_TSAN="$TSAN" \
  -DCMAKE_UNITY_BUILD=ON -DBLOCKSIM_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target concurrency_tests

echo "tsan: concurrency_tests ($(date +%T))"
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 ${TSAN_OPTIONS:-}"
export TSAN_SYMBOLIZER_PATH="$CLANG_BIN/llvm-symbolizer"
"$BUILD/tests/concurrency_tests" --no-intro=true
echo "tsan: no race ($(date +%T))"
