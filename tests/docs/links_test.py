#!/usr/bin/env python3
"""Every relative link of the documentation leads somewhere.

    links_test.py REPO          # exit 1 listing page:line -> link for each broken one
    links_test.py --self-test   # a page with broken links must be flagged, a good one not

Pages: README.md, docs/*.md, bench/README.md, tests/docs/README.md. A link `[text](path)` or
`[text](path#anchor)` must name an existing file or folder (relative to the page), and an
anchor must be a heading of the target page (GitHub's rule: lower case, punctuation dropped,
spaces as '-'). Links with a scheme (https:, mailto:) are not followed.
"""

import os
import re
import sys
import tempfile

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^\s*(```|~~~)")


def slug(heading):
    t = heading.strip().lower()
    t = re.sub(r"[^\w\- ]", "", t)
    return t.replace(" ", "-")


def anchors(path):
    out, fenced = set(), False
    for line in open(path, encoding="utf-8"):
        if FENCE.match(line):
            fenced = not fenced
        m = None if fenced else re.match(r"^#+\s+(.*)", line)
        if m:
            out.add(slug(m.group(1)))
    return out


def broken_links(page, shown):
    out, fenced = [], False
    for n, line in enumerate(open(page, encoding="utf-8"), 1):
        if FENCE.match(line):
            fenced = not fenced
        if fenced:
            continue
        for m in LINK.finditer(re.sub(r"`[^`]*`", "", line)):
            link = m.group(1)
            if re.match(r"^[a-z][a-z0-9+.-]*:", link):
                continue
            path, _, anchor = link.partition("#")
            target = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
            if not os.path.exists(target):
                out.append(f"{shown}:{n}: -> {link}: no such file")
            elif anchor and target.endswith(".md") and anchor not in anchors(target):
                out.append(f"{shown}:{n}: -> {link}: no heading '#{anchor}' in {path or shown}")
    return out


def pages(root):
    out = [os.path.join(root, "README.md"), os.path.join(root, "bench", "README.md"),
           os.path.join(root, "tests", "docs", "README.md")]
    docs = os.path.join(root, "docs")
    out += sorted(os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
    return [p for p in out if os.path.exists(p)]


def scan(root):
    bad = []
    for p in pages(root):
        bad += broken_links(p, os.path.relpath(p, root))
    for b in bad:
        print(b)
    print(f"{len(bad)} broken links" if bad else "every link leads somewhere")
    return 1 if bad else 0


def self_test():
    with tempfile.TemporaryDirectory() as d:
        os.mkdir(os.path.join(d, "docs"))
        open(os.path.join(d, "docs", "a.md"), "w").write(
            "# Page A\n\n## Limits and include policy\n\n```sh\n# not a heading\n```\n")
        open(os.path.join(d, "README.md"), "w").write(
            "[ok](docs/a.md) [ok](docs/a.md#limits-and-include-policy) [web](https://x.org/y)\n"
            "[missing](docs/b.md)\n[bad anchor](docs/a.md#not-a-heading)\n"
            "`[in code](docs/c.md)`\n```\n[in a fence](docs/d.md)\n```\n")
        found = broken_links(os.path.join(d, "README.md"), "README.md")
    expect = ["README.md:2: -> docs/b.md: no such file",
              "README.md:3: -> docs/a.md#not-a-heading: no heading '#not-a-heading' in docs/a.md"]
    ok = found == expect
    if not ok:
        print("self-test: expected", expect, "got", found)
    print("self-test:", "passed" if ok else "failed")
    return 0 if ok else 1


if __name__ == "__main__":
    if len(sys.argv) == 2 and sys.argv[1] == "--self-test":
        sys.exit(self_test())
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(scan(sys.argv[1]))
