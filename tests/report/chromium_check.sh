#!/usr/bin/env bash
# The conformance report in a real browser (ctest report.chromium): headless Chromium (Debian
# package chromium; WebGL of the animation viewers through its software renderer SwiftShader;
# --no-sandbox because CI runs as root; no network is used: every resource of the page is a
# relative file) renders REPORT_DIR/index.html and
#   1. takes a screenshot (REPORT_DIR/screenshot.png) and records the console: the page has no
#      script and the animation viewers in its iframes log nothing, so any console message is
#      an error;
#   2. loads a copy of the page with a test-only script that, after the load event, lists every
#      <img> whose image did not load (complete && naturalWidth > 0), every animation viewer
#      (iframe, loaded at once in the copy) that did not draw its first frame
#      (window.blocksimViewer.ready; --allow-file-access-from-files lets the page's script see
#      into its iframes) or wrote to the console, and compares the summary counts (facts checked, passed, failed;
#      experiments run, failed) with the table rows;
#   3. checks that the checker can fail: the copy with one broken image, one broken viewer and
#      a wrong summary count must be flagged.
# usage: chromium_check.sh REPORT_DIR
set -euo pipefail
dir=$(realpath "$1")
page="$dir/index.html"
[ -f "$page" ] || { echo "chromium_check: no $page (run blocksim report first)"; exit 1; }
chrome=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chrome" ]; then
  echo "chromium_check: chromium not found: install the Debian package chromium (scripts/install-deps.sh)"
  exit 1
fi
work=$(mktemp -d)
check_copy="$dir/.chromium_check.html"
broken_copy="$dir/.chromium_check_broken.html"
trap 'rm -rf "$work" "$check_copy" "$broken_copy"' EXIT

run_chrome() {  # run_chrome STDERR_FILE ARGS...
  local err=$1; shift
  timeout 300 "$chrome" --headless --no-sandbox --no-first-run \
    --use-angle=swiftshader --enable-unsafe-swiftshader \
    --user-data-dir="$work/profile" --enable-logging=stderr --v=0 "$@" 2> "$err"
}

# 1. screenshot and console of the page as it is.
rm -f "$dir/screenshot.png"
run_chrome "$work/console.txt" --hide-scrollbars --window-size=1300,2200 \
  --virtual-time-budget=15000 --screenshot="$dir/screenshot.png" "file://$page" > /dev/null
[ -s "$dir/screenshot.png" ] || { echo "chromium_check: no screenshot written"; cat "$work/console.txt"; exit 1; }
if grep -q 'CONSOLE' "$work/console.txt"; then
  echo "chromium_check: console messages while loading $page:"
  grep 'CONSOLE' "$work/console.txt"
  exit 1
fi

# 2. images and counts, by a script in a copy of the page (same folder: same relative paths).
cat > "$work/check_script.html" <<'EOF_SCRIPT'
<script>
window.addEventListener("load", function () {
  var out = [];
  var imgs = document.querySelectorAll("img");
  for (var i = 0; i < imgs.length; i++)
    if (!(imgs[i].complete && imgs[i].naturalWidth > 0)) out.push("image not found: " + imgs[i].getAttribute("src"));
  var frames = document.querySelectorAll("iframe"), ready = 0;
  for (var f = 0; f < frames.length; f++) {
    var v = null;
    try { v = frames[f].contentWindow.blocksimViewer; } catch (e) { v = null; }
    if (v && v.ready && v.frameCount > 0) ++ready;
    else out.push("viewer not drawn: " + frames[f].getAttribute("src"));
  }
  function n(id) { var e = document.getElementById(id); return e ? parseInt(e.textContent, 10) : NaN; }
  function rows(sel) { return document.querySelectorAll(sel).length; }
  var pairs = [["facts-checked", "tr.fact"], ["facts-passed", "tr.fact.pass"], ["facts-failed", "tr.fact.fail"],
               ["experiments-run", "tr.experiment"], ["experiments-failed", "tr.experiment.fail"]];
  for (var k = 0; k < pairs.length; k++)
    if (n(pairs[k][0]) !== rows(pairs[k][1]))
      out.push("summary " + pairs[k][0] + " = " + n(pairs[k][0]) + " but the page has " + rows(pairs[k][1]) + " rows " + pairs[k][1]);
  var pre = document.createElement("pre");
  pre.id = "chromium-check";
  var nl = String.fromCharCode(10), mark = "CHECK-";
  pre.textContent = mark + "BEGIN" + nl + "images " + imgs.length + ", viewers " + ready + ", fact rows " + rows("tr.fact") + nl +
                    out.join(nl) + (out.length ? nl : "") + mark + "END";
  document.body.appendChild(pre);
});
</script>
EOF_SCRIPT
inject() {  # inject OUT [EXTRA_HTML]: the page with the script (and extra markup) before </body>,
            # its viewers loaded at once (not when scrolled to)
  printf '%s\n' "${2:-}" > "$work/extra.html"
  awk -v sf="$work/check_script.html" -v xf="$work/extra.html" \
    '{ if ($0 == "</body>") { while ((getline l < xf) > 0) print l; while ((getline l < sf) > 0) print l } print }' \
    "$page" | sed 's/ loading="lazy"//g' > "$1"
}
check() {  # check HTML_FILE: prints the checker's lines
  run_chrome "$work/dom_err.txt" --allow-file-access-from-files --virtual-time-budget=15000 \
    --dump-dom "file://$1" > "$work/dom.html"
  sed -n '/CHECK-BEGIN/,/CHECK-END/p' "$work/dom.html" | sed '1d;$d'
}

inject "$check_copy"
result=$(check "$check_copy")
if grep -q 'CONSOLE' "$work/dom_err.txt"; then  # every viewer loaded now, not only those in view
  echo "chromium_check: console messages while loading $check_copy (its viewers):"
  grep 'CONSOLE' "$work/dom_err.txt"
  exit 1
fi
echo "chromium_check: $result" | head -1
if [ -z "$result" ]; then
  echo "chromium_check: the check script did not run (no result in the DOM)"; exit 1
fi
problems=$(echo "$result" | tail -n +2)
if [ -n "$problems" ]; then
  echo "chromium_check: $page:"; echo "$problems"; exit 1
fi

# 3. the checker must see a broken image and a broken viewer.
inject "$broken_copy" '<img src="figures/no_such_run/no_such_figure.png" alt="deliberately missing">
<iframe src="animations/no_such_run/no_such_viewer.html"></iframe>'
sed -i -e 's/id="facts-checked">[0-9]*/id="facts-checked">99999/' \
    -e 's|<iframe class="viewer" [^>]*></iframe>||g' "$broken_copy"  # step 2 loaded the real ones
broken=$(check "$broken_copy")
if ! echo "$broken" | grep -q 'image not found: figures/no_such_run/no_such_figure.png' ||
   ! echo "$broken" | grep -q 'viewer not drawn: animations/no_such_run/no_such_viewer.html' ||
   ! echo "$broken" | grep -q 'summary facts-checked = 99999'; then
  echo "chromium_check: the checker did not flag a deliberately missing image, viewer and a wrong count:"
  echo "$broken"; exit 1
fi
echo "chromium_check: ok (no console message, every image loaded, every viewer drawn, summary = table rows; screenshot $dir/screenshot.png)"
