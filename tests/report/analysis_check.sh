#!/usr/bin/env bash
# report.analysis: `blocksim report` with Fig 7.5 alone; its page must carry both analysis
# sections of diagrams/report.json after Fig 7.5, passed, with their figures drawn.
# Usage: analysis_check.sh BLOCKSIM OUT_DIR   (from the repository root)
set -u
exe=$1
out=$2
rm -rf "$out"
"$exe" report --facts tests/report/analysis_facts.json --out "$out" --quiet
status=$?
fail() { echo "report.analysis: $*" >&2; exit 1; }
[ "$status" -eq 0 ] || fail "blocksim report exited $status"
page=$out/index.html
[ -f "$page" ] || fail "no $page"
for id in analysis_7_5_steering_loop analysis_7_3_line_error_dynamics; do
  grep -q "<section class=\"figure analysis\" id=\"$id\">" "$page" || fail "no section $id"
  grep -A1 "id=\"$id\">" "$page" | grep -q 'badge pass' || fail "section $id did not pass"
  grep -q "href=\"#$id\"" "$page" || fail "no contents entry for $id"
done
# the analysis checks are not fact rows: the summary's fact counts (0 here) stay those of the facts
[ "$(grep -c '<tr class="fact ' "$page")" = 0 ] || fail "analysis rows counted as facts (tr.fact)"
grep -q '<tr class="check pass">' "$page" || fail "no analysis check rows"
# the sections follow the Fig 7.5 section, in the report file's order
order=$(grep -o 'id="\(fig_7_5\|analysis_7_5_steering_loop\|analysis_7_3_line_error_dynamics\)"' "$page" | tr '\n' ' ')
[ "$order" = 'id="fig_7_5" id="analysis_7_5_steering_loop" id="analysis_7_3_line_error_dynamics" ' ] ||
  fail "sections out of order: $order"
for f in analysis/analysis_7_5_steering_loop/analysis_7_5_steering_loop_bode \
         analysis/analysis_7_3_line_error_dynamics/analysis_7_3_line_error_dynamics_locus; do
  for ext in png svg csv gp; do
    [ -s "$out/$f.$ext" ] || fail "missing $f.$ext"
  done
done
echo "report.analysis: ok"
