"""blocksim run --format both with log names that are no MATLAB identifiers (a keyword, `run`,
"a.b" beside "a_b", names longer than 63 characters sharing their first 63, a leading digit or
'_'): read the .mat back with scipy.io and check every variable name is a valid, unique MATLAB
identifier, that run.variables maps each variable to its signal, and that each variable holds
that signal's CSV column (the same doubles: tolerance 0).
Usage: mat_names.py BLOCKSIM SOURCE_DIR WORK_DIR"""
import csv, json, os, re, shutil, subprocess, sys

import numpy as np
import scipy.io

# MATLAB's iskeyword list.
KEYWORDS = {"break", "case", "catch", "classdef", "continue", "else", "elseif", "end", "for",
            "function", "global", "if", "otherwise", "parfor", "persistent", "return", "spmd",
            "switch", "try", "while"}
IDENT = re.compile(r"[A-Za-z][A-Za-z0-9_]{0,62}\Z")

exe, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
long = "a" * 70
names = ["end", "run", "a.b", "a_b", long, long + "b", "1x", "_y", "s_1x", "function", "x y"]
args = [exe, "run", os.path.join(src, "diagrams/demo/van_der_pol.xml"), "--out", work,
        "--format", "both", "--quiet", "--t-end", "0.2", "--run-name", "names"]
for i, n in enumerate(names):
    args += ["--log", ("x1.out" if i % 2 == 0 else "x2.out") + "=" + n]
subprocess.run(args, check=True)

path = os.path.join(work, "names.mat")
with open(os.path.join(work, "names.csv")) as f:
    rows = list(csv.reader(f))
header, data = rows[0], np.array(rows[1:], dtype=float)
assert header == ["t", "x", "v"] + names, header

listed = [n for n, _, _ in scipy.io.whosmat(path)]  # every variable, duplicates too
assert len(listed) == len(set(listed)), "duplicate variable names: %s" % listed
for n in listed:
    assert IDENT.match(n), "not a MATLAB identifier (letter first, <= 63 characters): %r" % n
    assert n not in KEYWORDS, "a MATLAB keyword: %r" % n

m = scipy.io.loadmat(path)
run = m["run"][0, 0]
for field in run.dtype.names:
    assert IDENT.match(field) and field not in KEYWORDS, "run field %r" % field
variables = json.loads(str(run["variables"][0]))
# Every variable but `run` is in the mapping, and every CSV column is mapped exactly once.
assert sorted(variables) == sorted(n for n in listed if n != "run"), (variables, listed)
assert sorted(variables.values()) == sorted(header), (variables, header)
for var, signal in variables.items():
    col = header.index(signal)
    assert m[var].shape == (data.shape[0], 1), (var, m[var].shape)
    assert np.array_equal(m[var][:, 0], data[:, col]), "%s does not hold %s" % (var, signal)
assert variables["end_"] == "end" and variables["a_b"] == "a.b" and variables["a_b_2"] == "a_b"
print("mat names ok:", len(listed), "variables")
