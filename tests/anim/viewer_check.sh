#!/usr/bin/env bash
# The animation viewer (anim/html.h) in a real browser (ctest anim.viewer_chromium): headless
# Chromium (Debian package chromium; WebGL through its software renderer SwiftShader;
# --no-sandbox because CI runs as root; no network: the page loads only files beside it) opens
# the pages that anim_viewer_page writes (tests/anim/viewer_page.cpp: only the marker of role
# "centre" moves) and, for the top view and the perspective view,
#   1. plays the page (?play=1) and records the console: any console message fails;
#   2. asks the page, by a script in a copy of it, where the marker is drawn at frames A and B
#      (window.blocksimViewer.project) and which frame ?t= selects;
#   3. takes two screenshots without the controls (?ui=0&frame=A, ?ui=0&frame=B) and compares
#      them: the canvas is not empty, the marker's colour is at its pixel in its frame, the
#      pictures differ around the marker's two positions and nowhere else;
#   4. checks that the comparison can fail: against a picture of a copy with the grid drawn in
#      black, it must report differences away from the marker;
#   5. zooms with a wheel event (step 2's probe), with three.js' OrbitControls and, in a copy
#      without OrbitControls.js, with the page's own controls.
# Exit 77 (ctest: skipped) when chromium or libjs-three is not installed.
# usage: viewer_check.sh ANIM_VIEWER_PAGE_EXE WORK_DIR
set -euo pipefail
exe=$1
mkdir -p "$2"
dir=$(realpath "$2")
chrome=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chrome" ]; then
  echo "viewer_check: skipped: chromium not found: install the Debian package chromium (scripts/install-deps.sh)"
  exit 77
fi
if [ ! -f /usr/share/javascript/three/three.min.js ] && [ ! -f /usr/share/javascript/three/build/three.min.js ]; then
  echo "viewer_check: skipped: three.js not found: install the Debian package libjs-three (scripts/install-deps.sh)"
  exit 77
fi
python=/usr/bin/python3
if ! "$python" -c 'import PIL' 2>/dev/null; then
  echo "viewer_check: skipped: the comparison needs Python's PIL: install the Debian package python3-pil"
  exit 77
fi
rm -rf "$dir"/*
"$exe" "$dir"
work=$(mktemp -d)
trap 'rm -rf "$work" "$dir"/.check_*.html' EXIT

W=1280 H=720
A=2 B=18
run_chrome() {  # run_chrome STDERR_FILE ARGS...
  local err=$1; shift
  timeout 120 "$chrome" --headless --no-sandbox --no-first-run --hide-scrollbars \
    --use-angle=swiftshader --enable-unsafe-swiftshader --window-size=$W,$H \
    --user-data-dir="$work/profile" --enable-logging=stderr --v=0 "$@" 2> "$err"
}

cat > "$work/probe.html" <<'EOF_SCRIPT'
<script>
window.addEventListener("load", function () {
  var out = [], v = window.blocksimViewer, p = new URLSearchParams(window.location.search);
  var A = JSON.parse(document.getElementById("blocksim-animation").textContent);
  var track = -1;
  for (var i = 0; i < A.markers.length; ++i) if (A.markers[i].role === "centre") track = i;
  function marker(k) {
    var ms = A.frames[k].markers;
    for (var i = 0; i < ms.length; ++i) if (ms[i][0] === track) return ms[i];
    return null;
  }
  // --dump-dom's viewport is smaller than --screenshot's: the view is given the screenshots'
  // size, so that project() answers for the pictures.
  var view = document.getElementById("view");
  view.style.width = "1280px"; view.style.height = "720px";
  window.dispatchEvent(new Event("resize"));
  if (!v || !v.ready) out.push("error the viewer did not draw");
  else if (track < 0) out.push("error no marker of role centre");
  else {
    var c = view.querySelector("canvas").getBoundingClientRect();
    out.push("canvas " + c.left + " " + c.top + " " + c.width + " " + c.height);
    out.push("frames " + v.frameCount + " " + v.frame() + " " + document.getElementById("slider").value);
    ["A", "B"].forEach(function (name) {
      var k = parseInt(p.get(name), 10), m = marker(k), q = v.project(m[1], m[2], m[3]);
      out.push("marker " + name + " " + q[0].toFixed(1) + " " + q[1].toFixed(1) + " " + m[4]);
    });
  }
  if (v && v.ready && track >= 0) {
    // Zoom: a wheel turn on the canvas (towards the screen) moves the marker away from the
    // canvas' centre.
    var m = marker(v.frame()), c0 = v.project(m[1], m[2], m[3]);
    view.querySelector("canvas").dispatchEvent(new WheelEvent("wheel", { deltaY: -120, bubbles: true, cancelable: true }));
    var c1 = v.project(m[1], m[2], m[3]);
    var d0 = Math.hypot(c0[0] - 640, c0[1] - 360), d1 = Math.hypot(c1[0] - 640, c1[1] - 360);
    out.push("zoom " + (d1 > d0 + 1 ? "in" : "none") + " " + d0.toFixed(1) + " " + d1.toFixed(1));
  }
  var pre = document.createElement("pre");
  pre.id = "viewer-check";
  var nl = String.fromCharCode(10), mark = "CHECK-";
  pre.textContent = mark + "BEGIN" + nl + out.join(nl) + nl + mark + "END";
  document.body.appendChild(pre);
});
</script>
EOF_SCRIPT
inject() {  # inject PAGE SCRIPT OUT: the page with SCRIPT before </body>, written to OUT
  awk -v sf="$2" '{ if ($0 == "</body>") { while ((getline l < sf) > 0) print l } print }' "$1" > "$3"
}

compare() {  # compare PNG_A PNG_B XA YA XB YB COLOUR: prints "ok ..." or the problems
  "$python" - "$@" <<'EOF_PY'
import sys
from PIL import Image, ImageChops
a_path, b_path = sys.argv[1], sys.argv[2]
xa, ya, xb, yb = (float(v) for v in sys.argv[3:7])
colour = tuple(int(sys.argv[7][i:i + 2], 16) for i in (1, 3, 5))
a = Image.open(a_path).convert("RGB")
b = Image.open(b_path).convert("RGB")
problems = []
if a.size != b.size:
    print("the screenshots differ in size: %s and %s" % (a.size, b.size)); sys.exit(0)
w, h = a.size
# The marker is a disc of radius 10 px (tests/anim/viewer_page.cpp); the boxes allow 6 px more
# for antialiasing and rounding.
R = 16
def in_box(x, y):
    return (abs(x - xa) <= R and abs(y - ya) <= R) or (abs(x - xb) <= R and abs(y - yb) <= R)
diff = ImageChops.difference(a, b).convert("L")
px = diff.load()
inside = {"A": 0, "B": 0}
outside = []
for y in range(h):
    for x in range(w):
        if px[x, y] == 0:
            continue
        if abs(x - xa) <= R and abs(y - ya) <= R: inside["A"] += 1
        elif abs(x - xb) <= R and abs(y - yb) <= R: inside["B"] += 1
        else: outside.append((x, y))
if outside:
    xs = [p[0] for p in outside]; ys = [p[1] for p in outside]
    problems.append("%d pixels differ away from the marker, in x %d..%d, y %d..%d" %
                    (len(outside), min(xs), max(xs), min(ys), max(ys)))
for name in ("A", "B"):
    if inside[name] < 100:
        problems.append("only %d pixels differ around the marker's position %s" % (inside[name], name))
def near(img, x, y, c, tol=40):
    p = img.getpixel((int(round(x)), int(round(y))))
    return all(abs(p[i] - c[i]) <= tol for i in range(3))
white = (255, 255, 255)
if not near(a, xa, ya, colour): problems.append("picture A at the marker (%.0f, %.0f) is %s, not the marker's %s" % (xa, ya, a.getpixel((int(xa), int(ya))), sys.argv[7]))
if not near(b, xb, yb, colour): problems.append("picture B at the marker (%.0f, %.0f) is %s, not the marker's %s" % (xb, yb, b.getpixel((int(xb), int(yb))), sys.argv[7]))
if near(b, xa, ya, colour): problems.append("picture B still shows the marker at A's position")
# Not empty: the fixed lines are drawn (pixels that are not white, away from both markers).
drawn = sum(1 for y in range(0, h, 2) for x in range(0, w, 2)
            if not in_box(x, y) and a.getpixel((x, y)) != white)
if drawn < 200:
    problems.append("the picture is nearly empty: %d drawn pixels (of every 4th) away from the marker" % drawn)
print("\n".join(problems) if problems else
      "ok: %d and %d pixels differ around the marker, none elsewhere; %d drawn pixels (of every 4th)" %
      (inside["A"], inside["B"], drawn))
EOF_PY
}

for name in top perspective; do
  page="$dir/$name.html"
  [ -f "$page" ] || { echo "viewer_check: anim_viewer_page wrote no $page"; exit 1; }
  # 1. loading and playing: no console message.
  run_chrome "$work/console.txt" --virtual-time-budget=4000 --screenshot="$dir/$name-playing.png" \
    "file://$page?play=1" > /dev/null
  [ -s "$dir/$name-playing.png" ] || { echo "viewer_check: no screenshot of $page"; cat "$work/console.txt"; exit 1; }
  if grep -q 'CONSOLE' "$work/console.txt"; then
    echo "viewer_check: console messages while loading and playing $page:"
    grep 'CONSOLE' "$work/console.txt"
    exit 1
  fi
  # 2. where the page draws the marker at frames A and B; ?t=1 selects frame 10 (t_k = k / 10).
  probe="$dir/.check_$name.html"
  inject "$page" "$work/probe.html" "$probe"
  run_chrome "$work/probe_err.txt" --virtual-time-budget=3000 --dump-dom \
    "file://$probe?ui=0&t=1&A=$A&B=$B" > "$work/dom.html"
  result=$(sed -n '/CHECK-BEGIN/,/CHECK-END/p' "$work/dom.html" | sed '1d;$d')
  [ -n "$result" ] || { echo "viewer_check: the probe did not run in $page"; cat "$work/probe_err.txt"; exit 1; }
  if echo "$result" | grep -q '^error'; then echo "viewer_check: $page: $result"; exit 1; fi
  echo "$result" | grep -qx "canvas 0 0 $W $H" || { echo "viewer_check: $page: $result (expected a $W x $H canvas at 0 0)"; exit 1; }
  echo "$result" | grep -qx "frames 21 10 10" || { echo "viewer_check: $page: ?t=1 should show frame 10 of 21: $result"; exit 1; }
  echo "$result" | grep -q "^zoom in" || { echo "viewer_check: $page: the wheel did not zoom: $result"; exit 1; }
  read -r _ _ xa ya colour <<< "$(echo "$result" | grep '^marker A')"
  read -r _ _ xb yb _ <<< "$(echo "$result" | grep '^marker B')"
  # 3. two pictures at two slider positions.
  for k in $A $B; do
    run_chrome "$work/shot_err.txt" --virtual-time-budget=3000 --screenshot="$dir/$name-$k.png" \
      "file://$page?ui=0&frame=$k" > /dev/null
    [ -s "$dir/$name-$k.png" ] || { echo "viewer_check: no screenshot of $page at frame $k"; exit 1; }
  done
  verdict=$(compare "$dir/$name-$A.png" "$dir/$name-$B.png" "$xa" "$ya" "$xb" "$yb" "$colour")
  echo "viewer_check: $name: $verdict"
  [[ "$verdict" == ok* ]] || exit 1
  # 4. the comparison sees a difference away from the marker: a copy with the grid drawn black.
  broken="$dir/.check_${name}_grid.html"
  sed -e 's/"#bbbbbb"/"#000000"/g' -e 's/"#cccccc"/"#000000"/g' "$page" > "$broken"
  cmp -s "$page" "$broken" && { echo "viewer_check: $page has no grid to recolour"; exit 1; }
  run_chrome "$work/shot_err.txt" --virtual-time-budget=3000 --screenshot="$dir/$name-grid.png" \
    "file://$broken?ui=0&frame=$B" > /dev/null
  verdict=$(compare "$dir/$name-$A.png" "$dir/$name-grid.png" "$xa" "$ya" "$xb" "$yb" "$colour")
  if ! echo "$verdict" | grep -q 'pixels differ away from the marker'; then
    echo "viewer_check: $name: the comparison did not see the grid's new colour: $verdict"; exit 1
  fi
  # 5. the page's own orbit/zoom, used where OrbitControls.js is not installed: the same page
  #    without it loads without a console message and zooms.
  own="$dir/.check_${name}_own.html"
  grep -v '^<script src="OrbitControls.js"></script>$' "$page" > "$work/own.html"
  cmp -s "$page" "$work/own.html" && { echo "viewer_check: $page does not load OrbitControls.js"; exit 1; }
  inject "$work/own.html" "$work/probe.html" "$own"
  run_chrome "$work/own_err.txt" --virtual-time-budget=3000 --dump-dom \
    "file://$own?ui=0&t=1&A=$A&B=$B" > "$work/dom.html"
  if grep -q 'CONSOLE' "$work/own_err.txt"; then
    echo "viewer_check: console messages in $page without OrbitControls.js:"; grep 'CONSOLE' "$work/own_err.txt"; exit 1
  fi
  result=$(sed -n '/CHECK-BEGIN/,/CHECK-END/p' "$work/dom.html" | sed '1d;$d')
  echo "$result" | grep -q "^zoom in" || { echo "viewer_check: $page without OrbitControls.js: the wheel did not zoom: $result"; exit 1; }
done
echo "viewer_check: ok (no console message while playing; the marker drawn where the page projects it; two frames differ only around it; the wheel zooms, with and without OrbitControls.js; pictures in $dir)"
