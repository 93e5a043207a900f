#!/usr/bin/env bash
# Sanitizer stage: one clang build in build-san/ with AddressSanitizer, LeakSanitizer
# and UndefinedBehaviorSanitizer (float-cast-overflow included, nothing recoverable), which runs
#   1. the engine's and the solvers' unit tests,
#   2. the bad-input corpus tests/bad/ (ctest -L bad),
#   3. every diagram in diagrams/, shortened to --t-end $SAN_T_END,
#   4. the libFuzzer targets for $FUZZ_SECONDS seconds in all (0: skip), each after replaying
#      its regressions: blocksim_fuzz (diagrams, half the time; seeded from the XML in diagrams/
#      and tests/bad/, regressions tests/fuzz/regressions/), blocksim_fuzz_json (the JSON
#      reader, a quarter; seeded from the JSON files there, tests/fuzz/regressions_json/) and
#      blocksim_fuzz_metric (the metric parser, the rest; seeded from the facts files' metrics,
#      tests/fuzz/regressions_metric/).
# Any sanitizer report, crash, leak or fuzzer finding fails the script (non-zero exit).
#
#   bash scripts/sanitize.sh                 everything (scripts/test.sh runs this after ctest)
#   FUZZ_SECONDS=900 bash scripts/sanitize.sh   a longer fuzzing run
set -euo pipefail
# ASan's frames are several times larger than a release build's: the loader's and compiler's
# recursion over subsystems nested to the 256-level limit needs more than the default 8 MiB of
# stack under it (a release build runs the same 256-deep diagram in the default stack).
# The soft limit only: the corpus case crash/thread_start_fails raises it much further.
ulimit -S -s 262144 2>/dev/null || ulimit -S -s unlimited 2>/dev/null || true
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
cmake --build "$BUILD" -j"$JOBS" --target blocksim bad_corpus_runner engine_tests solver_tests blocksim_fuzz \
  blocksim_fuzz_json blocksim_fuzz_metric

export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1"
# scripts/lsan.supp: what a library keeps allocated until the process ends, by design.
export LSAN_OPTIONS="exitcode=23:suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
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

# fuzz TARGET SECONDS CORPUS_DIR DICT REGRESSIONS_DIR [libFuzzer options...]
fuzz() {
  local target="$1" seconds="$2" corpus="$3" dict="$4" regdir="$5"
  shift 5
  local exe="$BUILD/tests/fuzz/$target" artifacts="$BUILD/fuzz-artifacts/$target"
  mkdir -p "$artifacts"
  local regressions=("$regdir"/*)
  if [ -e "${regressions[0]}" ]; then
    stage "$target regressions: ${#regressions[@]} input(s)"
    "$exe" -artifact_prefix="$artifacts/" "${regressions[@]}"
  fi
  stage "$target for $seconds s ($(ls "$corpus" | wc -l) seeds; findings go to $artifacts/)"
  "$exe" "$corpus" -dict="$dict" -max_total_time="$seconds" -seed="${FUZZ_SEED:-1}" \
    -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" "$@" \
    2>&1 | grep -Ev '^#[0-9]+\s+(NEW|REDUCE|pulse)' || { echo "sanitize: $target found something (see above and $artifacts/)" >&2; exit 1; }
}

if [ "$FUZZ_SECONDS" -gt 0 ]; then
  json_seconds=$(( (FUZZ_SECONDS + 3) / 4 ))
  metric_seconds=$(( (FUZZ_SECONDS + 3) / 4 ))
  diagram_seconds=$(( FUZZ_SECONDS - json_seconds - metric_seconds ))
  [ "$diagram_seconds" -gt 0 ] || diagram_seconds=1
  mkdir -p "$tmp/corpus" "$tmp/corpus_json" "$tmp/corpus_metric"
  find diagrams tests/bad -name '*.xml' -exec cp --backup=numbered -t "$tmp/corpus" {} +
  find diagrams tests/bad -name '*.json' -size -64k -exec cp --backup=numbered -t "$tmp/corpus_json" {} +
  # one seed per metric of the facts files ("metric": "...")
  n=0
  while IFS= read -r m; do
    n=$((n + 1))
    printf '%s' "$m" > "$tmp/corpus_metric/m$n"
  done < <(grep -ho '"metric": *"[^"]*"' diagrams/*/facts_*.json 2>/dev/null | sed -E 's/^"metric": *"(.*)"$/\1/' | sort -u)
  printf 'max(abs(x))' > "$tmp/corpus_metric/m0"
  fuzz blocksim_fuzz "$diagram_seconds" "$tmp/corpus" tests/fuzz/blocksim.dict tests/fuzz/regressions -max_len=65536
  fuzz blocksim_fuzz_json "$json_seconds" "$tmp/corpus_json" tests/fuzz/json.dict tests/fuzz/regressions_json -max_len=65536
  fuzz blocksim_fuzz_metric "$metric_seconds" "$tmp/corpus_metric" tests/fuzz/metric.dict tests/fuzz/regressions_metric -max_len=4096
fi
stage "no finding"
