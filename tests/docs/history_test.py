#!/usr/bin/env python3
"""Product text speaks of the product: no development history in the tracked files.

    history_test.py REPO          # every file `git ls-files` lists; exit 1 listing file:line
    history_test.py --self-test   # the patterns against lines that must and must not match

Flagged: issue numbers ("issue 12", "issues 7", "issue #12", "(issue", a bare "#12"), ISO dates
(2026-12-24) and load averages, in the README, docs/, bench/README.md and every source file,
comment and message alike. Exit 77 when REPO is not a git checkout (nothing to list).
"""

import os
import re
import subprocess
import sys

PATTERNS = [
    ("issue number", re.compile(r"\bissues?\s*#?\s*[0-9]+", re.I)),
    ("issue reference", re.compile(r"\(issue\b", re.I)),
    ("issue number", re.compile(r"\(#[0-9]+\)|\b(?:PR|pull request|bug|ticket)\s*#[0-9]+", re.I)),
    ("ISO date", re.compile(r"(?<![0-9])(?:19|20)[0-9]{2}-(?:0[1-9]|1[0-2])-(?:0[1-9]|[12][0-9]|3[01])(?![0-9])")),
    ("load average", re.compile(r"\bload\s+averages?\b", re.I)),
]

# (path, kind, reason): hits of that kind ("*": any) in that file are not history.
ALLOWED = [
    ("tests/docs/history_test.py", "*", "the patterns' own examples, quoted on purpose"),
    ("tests/docs/README.md", "*", "describes the patterns with examples of what they flag"),
    ("bench/bench_threads.cpp", "load average",
     "the benchmark measures the machine's current load and prints it beside its figures"),
    ("bench/bench_sweep.sh", "load average",
     "the benchmark measures the machine's current load and prints it beside its figures"),
    ("bench/bench_python.py", "load average",
     "the benchmark measures the machine's current load and prints it beside its figures"),
]
# A release heading of the changelog may carry its date: "## 0.1.0 (2026-12-25)".
RELEASE_HEADING = re.compile(r"^#+\s.*\b\d+\.\d+\.\d+\b")


def hits_in_line(path, line):
    out = []
    for kind, rx in PATTERNS:
        if not rx.search(line):
            continue
        if any(path == p and k in (kind, "*") for p, k, _ in ALLOWED):
            continue
        if kind == "ISO date" and os.path.basename(path) == "CHANGELOG.md" and \
                RELEASE_HEADING.match(line):
            continue
        out.append(kind)
    return out


def scan(root):
    try:
        listed = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True,
                                check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        print(f"{root}: not a git checkout; nothing to check")
        return 77
    found = []
    for rel in listed.decode("utf-8", "surrogateescape").split("\0"):
        if not rel:
            continue
        path = os.path.join(root, rel)
        if not os.path.isfile(path) or os.path.getsize(path) > 4 << 20:
            continue
        data = open(path, "rb").read()
        if b"\0" in data[:8192]:
            continue  # binary
        text = data.decode("utf-8", "replace")
        for n, line in enumerate(text.split("\n"), 1):
            kinds = hits_in_line(rel, line)
            if kinds:
                kinds = sorted(set(kinds))
                found.append(f"{rel}:{n}: {', '.join(kinds)}: {line.strip()[:160]}")
    for f in found:
        print(f)
    if found:
        print(f"{len(found)} lines speak of development history (issue numbers, dates, load "
              "averages): say what the product does instead")
        return 1
    print("no issue numbers, dates or load averages in the tracked files")
    return 0


def self_test():
    must = ["// fixed in issue 12", "Issue 8, item 2", "see issue #12", "(issue 7)",
            "issues 7 and 8", "as of 2026-12-24", "(load average 2.1)", "Load Average: 9",
            "paths relative (#12)", "see PR #7.", "run at 2026-01-03T10:00:00Z"]
    must_not = ["color=\"#505050\"", "color: #222222;", "x[#]", "an issue with this",
                "2026 rows", "1e-12", "t = 12-14 s", "load averaged over", "#include <x>",
                "&#10;", "$#", "s/#1/", "color='#12345'", "#12 bins", "2026-13-45", "loading the average"]
    bad = [l for l in must if not hits_in_line("x.cpp", l)]
    bad += [l for l in must_not if hits_in_line("x.cpp", l)]
    # The allowances: a benchmark's load, a changelog's release heading; nothing else.
    if hits_in_line("bench/bench_threads.cpp", "load average (1 min)"):
        bad.append("bench_threads load average")
    if not hits_in_line("bench/bench_threads.cpp", "fixed in issue 9"):
        bad.append("bench_threads issue number")
    if hits_in_line("CHANGELOG.md", "## 0.1.0 (2026-12-25)"):
        bad.append("changelog release heading")
    if not hits_in_line("CHANGELOG.md", "- faster since 2026-12-21"):
        bad.append("changelog body date")
    for l in bad:
        print(f"self-test: wrong verdict on {l!r}")
    print("self-test:", "failed" if bad else "passed")
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) == 2 and sys.argv[1] == "--self-test":
        sys.exit(self_test())
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(scan(sys.argv[1]))
