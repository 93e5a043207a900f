"""blocksim run --format both, then read the .mat with scipy.io.loadmat and compare it with the
CSV of the same run: t, every signal variable, the run struct, and a state log.
Usage: mat_roundtrip.py BLOCKSIM SOURCE_DIR WORK_DIR"""
import csv, os, shutil, subprocess, sys

import numpy as np
import scipy.io

exe, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
diagram = os.path.join(src, "diagrams/demo/van_der_pol.xml")
subprocess.run([exe, "run", diagram, "--out", work, "--format", "both", "--quiet", "--t-end", "2",
                "--log-state", "x1", "--run-name", "vdp"], check=True)
m = scipy.io.loadmat(os.path.join(work, "vdp.mat"))
with open(os.path.join(work, "vdp.csv")) as f:
    rows = list(csv.reader(f))
header, data = rows[0], np.array(rows[1:], dtype=float)
assert header == ["t", "x", "v", "x1.x"], header
# The CSV holds shortest round-trip decimals: both files carry the same doubles (tolerance 0).
assert m["t"].shape == (data.shape[0], 1), m["t"].shape
assert np.array_equal(m["t"][:, 0], data[:, 0])
assert np.allclose(np.diff(m["t"][:, 0]), 0.01, rtol=0, atol=1e-12)  # output_step of the file
assert np.array_equal(m["x"][:, 0], data[:, 1])
assert np.array_equal(m["v"][:, 0], data[:, 2])
# The state of integrator x1 is its output x (Integrator: y = x).
assert np.array_equal(m["x1_x"][:, 0], m["x"][:, 0])
run = m["run"][0, 0]
assert str(run["diagram"][0]).endswith("van_der_pol.xml"), run["diagram"]
assert str(run["run_name"][0]) == "vdp"
assert str(run["completed"][0]) == "true"
assert '"files"' in str(run["json"][0])
print("mat round trip ok:", data.shape[0], "rows")
