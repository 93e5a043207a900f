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
# the sampled steering loop (the report file's "sampled" diagram) is in the section, checked
grep -q 'analysis_7_5_steering_loop_sampled.xml' "$page" || fail "no sampled steering loop"
grep -q '<tr class="check pass"><td>max |L<sub>d,lin</sub>' "$page" || fail "no passed check of the sampled L_d(z)"
# the analysis checks are not fact rows: the summary's fact counts (0 here) stay those of the facts
[ "$(grep -c '<tr class="fact ' "$page")" = 0 ] || fail "analysis rows counted as facts (tr.fact)"
grep -q '<tr class="check pass">' "$page" || fail "no analysis check rows"
# the sections follow the Fig 7.5 section, in the report file's order
order=$(grep -o 'id="\(fig_7_5\|analysis_7_5_steering_loop\|analysis_7_3_line_error_dynamics\)"' "$page" | tr '\n' ' ')
[ "$order" = 'id="fig_7_5" id="analysis_7_5_steering_loop" id="analysis_7_3_line_error_dynamics" ' ] ||
  fail "sections out of order: $order"
for f in analysis/analysis_7_5_steering_loop/analysis_7_5_steering_loop_bode \
         analysis/analysis_7_5_steering_loop/analysis_7_5_steering_loop_bode_sampled \
         analysis/analysis_7_3_line_error_dynamics/analysis_7_3_line_error_dynamics_locus; do
  for ext in png svg csv gp; do
    [ -s "$out/$f.$ext" ] || fail "missing $f.$ext"
  done
done
# An analysis that cannot be computed (an experiment without the Fig 7.5 loop) fails the report:
# exit 1, the section marked, one line on stderr naming the report file's entry.
bad=$out.bad
rm -rf "$bad" "$bad.json"
cat > "$bad.json" <<EOF_JSON
{ "title": "t", "intro": "i", "other_figures": "o", "documents": [],
  "analyses": [ { "kind": "steering_loop", "id": "broken", "title": "t", "after": "fig_7_5",
    "diagram": "$PWD/diagrams/cobot/analysis_7_5_steering_loop.xml",
    "experiment": "$PWD/diagrams/cobot/exp_7_3_line.xml" } ] }
EOF_JSON
"$exe" report --report-file "$bad.json" --facts tests/report/analysis_facts.json --out "$bad" --quiet \
  2> "$bad.err"
status=$?
[ "$status" -eq 1 ] || fail "a failed analysis: exit $status, expected 1"
grep -q "report: analysis FAIL $bad.json: analyses\[0\] (broken): .*exp_7_3_line.xml: no parameter 'loop.loop_1.K_ff'" "$bad.err" ||
  fail "a failed analysis: stderr does not name it: $(cat "$bad.err")"
grep -A1 'id="broken">' "$bad/index.html" | grep -q 'badge fail' || fail "a failed analysis: section not marked"
rm -rf "$bad" "$bad.json" "$bad.err"
echo "report.analysis: ok"
