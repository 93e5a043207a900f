#!/usr/bin/env bash
# ThreadSanitizer check of the shared-model concurrency test (issue 8): builds only the
# engine, the block libraries and tests/concurrency/ with -fsanitize=thread in build-tsan/,
# then runs them (4 threads x 10 runs per diagram sharing one CompiledDiagram). Exits
# non-zero on any reported race. Takes ~10 min from scratch on the 2-core machine, ~1 min
# when ccache is warm (build) + ~1 min (run).
# Note: TSan sees only instrumented code; races inside uninstrumented shared libraries
# (libmuparser, SUNDIALS) are not reported. blocksim gives every workspace its own parsers
# and solver memory, so nothing of theirs is shared between threads.
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-/work}" CCACHE_DIR="${CCACHE_DIR:-/work/.ccache}"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" >/dev/null
cmake --build build-tsan -j2 --target concurrency_tests
TSAN_OPTIONS="halt_on_error=1 exitcode=66 ${TSAN_OPTIONS:-}" build-tsan/tests/concurrency_tests
