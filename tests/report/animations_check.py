#!/usr/bin/env python3
"""The animation viewers of the conformance report (ctest report.animations), checked against
the experiments' own files, not against the code that wrote them:

  1. every experiment of the page's experiment table whose file declares <animation> elements
     has, for each of them, an iframe and an "open" link to animations/<run>/<id>.html, and the
     page has no other iframe;
  2. each viewer file exists, loads the shared ../three.min.js (present in animations/), and its
     frames (the JSON of <script id="blocksim-animation">) number floor((t1 - t0) fps / speed)
     + 1, with t0, t1 the first and last time of runs/<run>.csv and fps, speed as declared
     (defaults 30 and 1);
  3. the checker can fail: a copy of the page without its first iframe, and a viewer with one
     frame less than declared, must be flagged.

usage: animations_check.py REPORT_DIR   (from the repository root: the experiment paths of the
page are relative to it)
"""
import html
import json
import math
import os
import re
import sys
import tempfile
import xml.etree.ElementTree as ET


def declared(path):
    """(id, fps, speed) of every <animation> of the experiment file."""
    root = ET.parse(path).getroot()
    return [(a.get("id"), float(a.get("fps", "30")), float(a.get("speed", "1")))
            for a in root.findall("animation")]


def run_times(csv_path):
    with open(csv_path) as f:
        lines = [l for l in f.read().splitlines() if l]
    return float(lines[1].split(",")[0]), float(lines[-1].split(",")[0])


def viewer_frames(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    m = re.search(r'<script type="application/json" id="blocksim-animation">(.*?)</script>', text, re.S)
    if not m:
        return None, text
    return len(json.loads(m.group(1))["frames"]), text


def check(report_dir, page_text, viewer_override=None):
    problems = []
    experiments = [html.unescape(p) for p in
                   re.findall(r'<tr class="experiment [a-z]+"><td><code>(.*?)</code>', page_text)]
    if not experiments:
        problems.append("the page lists no experiments")
    iframes = [html.unescape(s) for s in re.findall(r'<iframe class="viewer" src="([^"]*)"', page_text)]
    opens = set(html.unescape(s) for s in re.findall(r'<a href="([^"]*)" target="_blank">open</a>', page_text))
    expected = []
    for exp in experiments:
        stem = os.path.splitext(os.path.basename(exp))[0]
        for anim_id, fps, speed in declared(exp):
            rel = "animations/%s/%s.html" % (stem, anim_id)
            expected.append(rel)
            if rel not in iframes:
                problems.append("%s declares animation %s: the page has no viewer %s" % (exp, anim_id, rel))
            if rel not in opens:
                problems.append("%s: no open link to %s" % (exp, rel))
            path = (viewer_override or {}).get(rel, os.path.join(report_dir, rel))
            if not os.path.isfile(path):
                problems.append("no viewer file %s" % path)
                continue
            n, text = viewer_frames(path)
            if '<script src="../three.min.js"></script>' not in text:
                problems.append("%s does not load ../three.min.js" % rel)
            t0, t1 = run_times(os.path.join(report_dir, "runs", stem + ".csv"))
            want = math.floor((t1 - t0) * fps / speed + 1e-9) + 1
            if n != want:
                problems.append("%s: %s frames, expected %d (t = %g .. %g s at %g fps, speed %g)"
                                % (rel, n, want, t0, t1, fps, speed))
    extra = sorted(set(iframes) - set(expected))
    if extra:
        problems.append("iframes of no declared animation: " + ", ".join(extra))
    if len(iframes) != len(set(iframes)):
        problems.append("a viewer is shown twice")
    if expected and not os.path.isfile(os.path.join(report_dir, "animations", "three.min.js")):
        problems.append("no shared animations/three.min.js")
    return problems, expected


def main():
    report_dir = sys.argv[1]
    with open(os.path.join(report_dir, "index.html"), encoding="utf-8") as f:
        page = f.read()
    problems, expected = check(report_dir, page)
    if problems:
        print("animations_check: " + "\n  ".join(["problems:"] + problems))
        return 1
    if not expected:
        print("animations_check: no experiment declares an animation")
        return 1
    # 3. the checker can fail
    first = re.search(r'<iframe class="viewer" [^>]*></iframe>', page)
    p1, _ = check(report_dir, page[:first.start()] + page[first.end():])
    rel = expected[0]
    with open(os.path.join(report_dir, rel), encoding="utf-8") as f:
        text = f.read()
    m = re.search(r'(<script type="application/json" id="blocksim-animation">)(.*?)(</script>)', text, re.S)
    data = json.loads(m.group(2))
    data["frames"].pop()  # the last frame gone
    short = text[:m.start(2)] + json.dumps(data) + text[m.end(2):]
    with tempfile.TemporaryDirectory() as tmp:
        copy = os.path.join(tmp, "short.html")
        with open(copy, "w", encoding="utf-8") as f:
            f.write(short)
        p2, _ = check(report_dir, page, {rel: copy})
    if not any("has no viewer" in p for p in p1) or not any("frames, expected" in p for p in p2):
        print("animations_check: the checker did not flag a missing iframe or a short viewer:",
              p1, p2)
        return 1
    print("animations_check: ok (%d viewers, frame counts as declared)" % len(expected))
    return 0


if __name__ == "__main__":
    sys.exit(main())
