#!/usr/bin/env bash
# Sanitizer stage (issue 7): one clang build in build-san/ with AddressSanitizer, LeakSanitizer
# and UndefinedBehaviorSanitizer (float-cast-overflow included, nothing recoverable), which runs
#   1. the engine's and the solvers' unit tests,
#   2. the bad-input corpus tests/bad/ (ctest -L bad),
#   3. every diagram in diagrams/, shortened to --t-end $SAN_T_END,
#   4. the libFuzzer target for $FUZZ_SECONDS seconds (0: skip), seeded from diagrams/ and
#      tests/bad/ (copied into a temp dir), after replaying tests/fuzz/regressions/.
# Any sanitizer report, crash, leak or fuzzer finding fails the script (non-zero exit).
#
#   bash scripts/sanitize.sh                 everything (scripts/test.sh runs this after ctest)
#   FUZZ_SECONDS=900 bash scripts/sanitize.sh   a longer fuzzing run
set -euo pipefail
# ASan's frames are several times larger than a release build's: the loader's and compiler's
# recursion over subsystems nested to the 256-level limit needs more than the default 8 MiB of
# stack under it (a release build runs the same 256-deep diagram in the default stack).
ulimit -s 262144 2>/dev/null || ulimit -s unlimited 2>/dev/null || true
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh sanitize

BUILD="${BLOCKSIM_SAN_BUILD_DIR:-build-san}"
FUZZ_SECONDS="${FUZZ_SECONDS:-60}"
SAN_T_END="${SAN_T_END:-0.3}"
JOBS="$(nproc)"
CLANG_BIN=/usr/lib/llvm-16/bin
SAN="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"

stage() { echo "sanitize: $* ($(date +%T))"; }

stage "configure and build $BUILD (clang 16, ASan + UBSan)"
# -O1 and line tables only: enough for located reports, much cheaper to build than -O2 -g.
# Unity build of the libraries (test executables are never merged, tests/CMakeLists.txt).
# No -DNDEBUG, so Eigen's bounds assertions are on too.
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Sanitize \
  -DCMAKE_CXX_COMPILER="$CLANG_BIN/clang++" \
  -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -gline-tables-only $SAN -fsanitize=fuzzer-no-link" \
  -DCMAKE_EXE_LINKER_FLAGS_SANITIZE="$SAN" \
  -DCMAKE_UNITY_BUILD=ON -DBLOCKSIM_BUILD_BENCH=OFF -DBLOCKSIM_FUZZ=ON >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target blocksim bad_corpus_runner engine_tests solver_tests blocksim_fuzz

export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="exitcode=23"
export ASAN_SYMBOLIZER_PATH="$CLANG_BIN/llvm-symbolizer"

stage "unit tests: engine_tests, solver_tests"
"$BUILD/tests/engine_tests" --no-intro=true --minimal=true
"$BUILD/tests/solver_tests" --no-intro=true --minimal=true

stage "bad-input corpus (ctest -L bad)"
ctest --test-dir "$BUILD" -L bad --output-on-failure -j"$JOBS"

stage "every diagram in diagrams/ (--t-end $SAN_T_END)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failed=0
for f in diagrams/*/*.xml; do
  status=0
  "$BUILD/blocksim" run "$f" --t-end "$SAN_T_END" --out "$tmp/out" --quiet >/dev/null 2>"$tmp/err" || status=$?
  # A subsystem file cannot run on its own: it must load and compile up to its open inports
  # or missing settings (exit 1 with that message). Anything else is a failure.
  if [ "$status" -eq 0 ] ||
     { [ "$status" -eq 1 ] && grep -Eq "inport '[^']+' of diagram '[^']+' is not connected|no [a-z_]+ given" "$tmp/err" &&
       ! grep -Eq "Sanitizer|runtime error" "$tmp/err"; }; then
    echo "  ok ($status) $f"
  else
    echo "  FAILED (exit $status) $f:" >&2
    head -c 16384 "$tmp/err" >&2
    failed=1
  fi
done
[ "$failed" -eq 0 ] || { echo "sanitize: a diagram failed under the sanitizers" >&2; exit 1; }

if [ "$FUZZ_SECONDS" -gt 0 ]; then
  fuzz="$BUILD/tests/fuzz/blocksim_fuzz"
  artifacts="$BUILD/fuzz-artifacts"
  mkdir -p "$artifacts" "$tmp/corpus"
  regressions=(tests/fuzz/regressions/*)
  if [ -e "${regressions[0]}" ]; then
    stage "fuzz regressions: ${#regressions[@]} input(s)"
    "$fuzz" -artifact_prefix="$artifacts/" "${regressions[@]}"
  fi
  find diagrams tests/bad -name '*.xml' -exec cp --backup=numbered -t "$tmp/corpus" {} +
  stage "fuzz for $FUZZ_SECONDS s ($(ls "$tmp/corpus" | wc -l) seeds; findings go to $artifacts/)"
  "$fuzz" "$tmp/corpus" -dict=tests/fuzz/blocksim.dict -max_total_time="$FUZZ_SECONDS" -seed="${FUZZ_SEED:-1}" \
    -timeout=30 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/" \
    2>&1 | grep -Ev '^#[0-9]+\s+(NEW|REDUCE|pulse)' || { echo "sanitize: the fuzzer found something (see above and $artifacts/)" >&2; exit 1; }
fi
stage "no finding"
