#!/usr/bin/env python3
"""The doc-test: every fenced block of a Markdown page runs (tests/docs/README.md).

    doc_test.py --blocksim BUILD/blocksim [--pythonpath BUILD/python] [--python PY]
                --source REPO PAGE.md [--expect-fail]

Each page runs in a temporary folder holding copies of the repository's diagrams/ and
examples/, with the built `blocksim` first on PATH and the built module on PYTHONPATH.
Files written by one block stay for the next blocks of the same page.

  ```sh / ```bash / ```shell   run with `bash -e` (as a user's shell runs it, plus: stop at
                               the first failing command); must exit 0 (or the `exit N` of
                               its marker)
  ```python                    run as a script; a block with `>>>` lines runs as a doctest
                               (its shown output must match; ELLIPSIS, NORMALIZE_WHITESPACE)
  ```xml                       a whole diagram (root <diagram>) must pass `blocksim check`;
                               a fragment must be well-formed XML
  ```json                      must parse
  ```text                      with the marker `output`: the stdout of the block before it
                               must match (a line `...` stands for any number of lines)
  anything else (cpp, cmake, plain ```)   shown, not run

A marker is an HTML comment on the line before the opening fence (blank lines between are
allowed):  <!-- doc-test: skip REASON -->, <!-- doc-test: file NAME -->,
<!-- doc-test: exit N -->, <!-- doc-test: output -->; several may be joined with ';' (a skip
last: its reason is the rest of the marker).

Exit status 0 when every block passed, 1 otherwise (with --expect-fail: the other way round,
for the meta pages that hold broken examples on purpose).
"""

import argparse
import doctest
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

FENCE = re.compile(r"^(\s*)(```+|~~~+)\s*([A-Za-z0-9_+-]*)\s*$")
MARKER = re.compile(r"^\s*<!--\s*doc-test:\s*(.*?)\s*-->\s*$")
SHELL = {"sh", "bash", "shell"}
TIMEOUT = 120  # seconds per block; a page's examples are short runs


class Block:
    def __init__(self, page, line, lang, text, markers):
        self.page, self.line, self.lang, self.text, self.markers = page, line, lang, text, markers

    def where(self):
        return f"{self.page}:{self.line}"


def parse_markers(text, where):
    markers = {}
    parts = [p.strip() for p in text.split(";") if p.strip()]
    for n, part in enumerate(parts):
        word, _, rest = part.partition(" ")
        rest = rest.strip()
        if word == "skip":  # the reason is the rest of the marker, ';' included
            rest = "; ".join([rest] + parts[n + 1:]).strip("; ")
            if not rest:
                raise ValueError(f"{where}: 'doc-test: skip' needs a reason")
            markers["skip"] = rest
            break
        if word == "file":
            if not rest or "/" in rest or rest.startswith("."):
                raise ValueError(f"{where}: 'doc-test: file' needs a plain file name, got {rest!r}")
            markers["file"] = rest
        elif word == "exit":
            if not rest.isdigit():
                raise ValueError(f"{where}: 'doc-test: exit' needs a number, got {rest!r}")
            markers["exit"] = int(rest)
        elif word == "output":
            markers["output"] = True
        else:
            raise ValueError(f"{where}: unknown doc-test marker {word!r} "
                             "(known: skip REASON, file NAME, exit N, output)")
    return markers


def blocks_of(path, shown):
    """The fenced blocks of a page, with the markers before each."""
    lines = open(path, encoding="utf-8").read().split("\n")
    out, i, pending, pending_line = [], 0, None, 0
    while i < len(lines):
        m = MARKER.match(lines[i])
        if m:
            pending, pending_line = m.group(1), i + 1
            i += 1
            continue
        f = FENCE.match(lines[i])
        if not f:
            if lines[i].strip():
                if pending is not None:
                    raise ValueError(f"{shown}:{pending_line}: a doc-test marker must stand "
                                     "right before a fenced block")
            i += 1
            continue
        indent, fence, lang = f.group(1), f.group(2), f.group(3).lower()
        start = i + 1
        body = []
        i += 1
        while i < len(lines):
            c = FENCE.match(lines[i])
            if c and c.group(2)[0] == fence[0] and len(c.group(2)) >= len(fence) and not c.group(3):
                break
            line = lines[i]
            body.append(line[len(indent):] if line.startswith(indent) else line.lstrip())
            i += 1
        if i >= len(lines):
            raise ValueError(f"{shown}:{start}: fenced block not closed")
        markers = parse_markers(pending, f"{shown}:{pending_line}") if pending is not None else {}
        pending = None
        out.append(Block(shown, start, lang, "\n".join(body) + "\n", markers))
        i += 1
    if pending is not None:
        raise ValueError(f"{shown}:{pending_line}: a doc-test marker must stand right before a "
                         "fenced block")
    return out


def tail(text, n=40):
    lines = text.rstrip("\n").split("\n")
    return "\n".join(lines[-n:]) if len(lines) > n else "\n".join(lines)


def output_matches(expected, actual):
    """Lines equal up to trailing blanks; a line `...` matches any run of lines."""
    exp = [l.rstrip() for l in expected.rstrip("\n").split("\n")]
    act = [l.rstrip() for l in actual.rstrip("\n").split("\n")] if actual.strip() else []

    def match(i, j):
        if i == len(exp):
            return j == len(act)
        if exp[i] == "...":
            return any(match(i + 1, k) for k in range(j, len(act) + 1))
        return j < len(act) and exp[i] == act[j] and match(i + 1, j + 1)

    return match(0, 0)


class Page:
    def __init__(self, args, shown):
        self.args, self.shown = args, shown
        self.work = tempfile.mkdtemp(prefix="blocksim-doc-")
        for d in ("diagrams", "examples"):
            src = os.path.join(args.source, d)
            if os.path.isdir(src):
                shutil.copytree(src, os.path.join(self.work, d), symlinks=True)
        self.env = dict(os.environ)
        for k in ("BLOCKSIM_PATH", "PYTHONSTARTUP"):
            self.env.pop(k, None)
        bindir = os.path.join(self.work, ".bin")
        os.mkdir(bindir)
        os.symlink(os.path.abspath(args.blocksim), os.path.join(bindir, "blocksim"))
        self.pybin = args.python or sys.executable
        os.symlink(self.pybin, os.path.join(bindir, "python3"))
        self.env["PATH"] = bindir + os.pathsep + self.env.get("PATH", "")
        if args.pythonpath:
            self.env["PYTHONPATH"] = os.path.abspath(args.pythonpath)
        self.env["MPLBACKEND"] = "Agg"
        self.env["LC_COLLATE"] = "C"  # `ls` and `sort` in shown outputs: one order everywhere
        self.env.pop("LC_ALL", None)
        self.failures = []
        self.last_stdout = None
        self.counts = {"run": 0, "skipped": 0, "shown": 0}

    def fail(self, block, what, out=""):
        msg = f"{block.where()}: ```{block.lang} block: {what}"
        if out.strip():
            msg += "\n    " + tail(out).replace("\n", "\n    ")
        self.failures.append(msg)

    def run(self, block, argv, stdin=None):
        try:
            p = subprocess.run(argv, cwd=self.work, env=self.env, input=stdin, text=True,
                               capture_output=True, timeout=TIMEOUT)
        except subprocess.TimeoutExpired as e:
            return None, (e.stdout or "") if isinstance(e.stdout, str) else "", f"timed out after {TIMEOUT} s"
        return p.returncode, p.stdout, p.stderr

    def check_exit(self, block, code, out, err, expected):
        if code is None:
            self.fail(block, err, out)
            return False
        if code != expected:
            self.fail(block, f"exit status {code}, expected {expected}", out + err)
            return False
        return True

    def write_file(self, block):
        name = block.markers.get("file")
        if name:
            with open(os.path.join(self.work, name), "w", encoding="utf-8") as f:
                f.write(block.text)
        return name

    def shell(self, block):
        code, out, err = self.run(block, ["bash", "-e", "-c", block.text])
        self.last_stdout = out if code is not None else None
        self.check_exit(block, code, out, err, block.markers.get("exit", 0))

    def python(self, block):
        path = os.path.join(self.work, f".block_{block.line}.py")
        with open(path, "w", encoding="utf-8") as f:
            f.write(block.text)
        if re.search(r"^>>> ", block.text, re.M):
            argv = [self.pybin, os.path.abspath(__file__), "--run-doctest", path,
                    "--name", block.where()]
        else:
            argv = [self.pybin, path]
        code, out, err = self.run(block, argv)
        self.last_stdout = out if code is not None else None
        self.check_exit(block, code, out, err, block.markers.get("exit", 0))

    def xml(self, block):
        try:
            root = ET.fromstring(block.text)
            whole = root.tag == "diagram"
        except ET.ParseError:
            try:
                ET.fromstring("<fragment>" + block.text + "</fragment>")
            except ET.ParseError as e:
                self.fail(block, f"not well-formed XML: {e}")
                return
            whole = False
        name = self.write_file(block)
        if not whole:
            return
        if not name:
            name = f".block_{block.line}.xml"
            with open(os.path.join(self.work, name), "w", encoding="utf-8") as f:
                f.write(block.text)
        code, out, err = self.run(block, ["blocksim", "check", name])
        self.check_exit(block, code, out, err, block.markers.get("exit", 0))

    def output(self, block):
        if self.last_stdout is None:
            self.fail(block, "an output block must follow a block that ran")
            return
        if not output_matches(block.text, self.last_stdout):
            self.fail(block, "the output of the block before differs from the one shown; it was",
                      self.last_stdout)

    def do(self, block):
        if "skip" in block.markers:
            self.counts["skipped"] += 1
            return
        lang = block.lang
        if block.markers.get("output"):
            self.counts["run"] += 1
            self.output(block)
            return
        if lang in SHELL:
            self.shell(block)
        elif lang == "python":
            self.python(block)
        elif lang == "xml":
            self.xml(block)
        elif lang == "json":
            try:
                json.loads(block.text)
            except ValueError as e:
                self.fail(block, f"not valid JSON: {e}")
            self.write_file(block)
        else:
            self.write_file(block)
            self.counts["shown"] += 1
            return
        self.counts["run"] += 1


def run_doctest(path, name):
    text = open(path, encoding="utf-8").read()
    test = doctest.DocTestParser().get_doctest(text, {"__name__": "__main__"}, name, name, 0)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    return 1 if runner.failures else 0


def expected_failures(path):
    """The messages a meta page must produce: its <!-- meta-expect: TEXT --> lines."""
    rx = re.compile(r"^\s*<!--\s*meta-expect:\s*(.*?)\s*-->\s*$")
    return [m.group(1) for m in map(rx.match, open(path, encoding="utf-8")) if m]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--blocksim")
    ap.add_argument("--pythonpath")
    ap.add_argument("--python")
    ap.add_argument("--source")
    ap.add_argument("--expect-fail", action="store_true")
    ap.add_argument("--run-doctest")
    ap.add_argument("--name")
    ap.add_argument("page", nargs="?")
    args = ap.parse_args()
    if args.run_doctest:
        return run_doctest(args.run_doctest, args.name or args.run_doctest)
    if not (args.blocksim and args.source and args.page):
        ap.error("--blocksim, --source and PAGE are required")
    shown = os.path.relpath(args.page, args.source)
    if shown.startswith(".."):
        shown = args.page
    expect = expected_failures(args.page) if args.expect_fail else []
    if args.expect_fail and not expect:
        print(f"{shown}: a meta page needs <!-- meta-expect: TEXT --> lines")
        return 1
    try:
        blocks = blocks_of(args.page, shown)
    except ValueError as e:
        print(f"doc-test: {e}")
        return verdict(args, expect, [str(e)])
    page = Page(args, shown)
    try:
        for b in blocks:
            page.do(b)
    finally:
        shutil.rmtree(page.work, ignore_errors=True)
    c = page.counts
    print(f"{shown}: {c['run']} blocks run, {c['skipped']} skipped, {c['shown']} shown only, "
          f"{len(page.failures)} failed")
    for f in page.failures:
        print(f)
    return verdict(args, expect, page.failures)


def verdict(args, expect, failures):
    if not args.expect_fail:
        return 1 if failures else 0
    if not failures:
        print("every block passed, but this page's examples are broken on purpose")
        return 1
    report = "\n".join(failures)
    missing = [e for e in expect if e not in report]
    for e in missing:
        print(f"the failure report lacks the expected {e!r}")
    if not missing:
        print("(expected: this page holds a broken example on purpose)")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
