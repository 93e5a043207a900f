#!/usr/bin/env bash
# pip_test.sh SOURCE_DIR BUILD_DIR WORK_DIR PYTHON
# What a user does: a virtual environment over Debian's packages, `pip install .` from the
# checkout, offline (--no-build-isolation: the backend is Debian's setuptools; --no-index: no
# package index at all), then the installed module from an unrelated directory: the thesis
# diagram found by its path relative to the installed diagrams, a run, a column checked, a .mat
# written through the installed plugin. The wheel is built too (`pip wheel`), to check its name.
# BLOCKSIM_PIP_BUILD_DIR=BUILD_DIR: setup.py builds the module's targets in this build tree
# (already built by the suite's build) instead of a second tree from scratch.
set -euo pipefail
SRC=$1 BUILD=$2 WORK=$3 PY=$4
rm -rf "$WORK"
mkdir -p "$WORK/elsewhere"
unset BLOCKSIM_PATH PYTHONPATH PIP_INDEX_URL PIP_EXTRA_INDEX_URL || true
export PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_INPUT=1 BLOCKSIM_PIP_BUILD_DIR="$BUILD"

"$PY" -m venv --system-site-packages "$WORK/venv"
VPY="$WORK/venv/bin/python"
cd "$SRC"
start=$(date +%s)
"$VPY" -m pip install --no-build-isolation --no-index --no-cache-dir . >"$WORK/pip-install.log" 2>&1 ||
  { cat "$WORK/pip-install.log"; echo "pip install . failed"; exit 1; }
echo "pip install . took $(($(date +%s) - start)) s"
"$VPY" -m pip wheel --no-build-isolation --no-index --no-cache-dir --no-deps -w "$WORK/wheel" . \
  >"$WORK/pip-wheel.log" 2>&1 || { cat "$WORK/pip-wheel.log"; echo "pip wheel . failed"; exit 1; }
ls "$WORK/wheel"
# The source tree is left as it was: setuptools' files go to the build tree.
for f in "$SRC"/*.egg-info "$SRC"/python/*.egg-info "$SRC"/build/lib.* "$SRC"/build/bdist.*; do
  [ -e "$f" ] && { echo "pip install left $f in the checkout"; exit 1; }
done
unzip -l "$WORK"/wheel/*.whl >"$WORK/wheel.txt"
for f in "blocksim/__init__.py" "blocksim/lib[^ ]*/libblocksim\.so\." "blocksim/lib[^ ]*/blocksim_mat\.so" \
         "blocksim/share/blocksim/diagrams/cobot/exp_7_3_line\.xml"; do
  grep -Eq "$f" "$WORK/wheel.txt" || { cat "$WORK/wheel.txt"; echo "the wheel lacks $f"; exit 1; }
done
# One copy of the library, under the name the module links (a wheel keeps no symbolic link).
[ "$(grep -c 'libblocksim\.so' "$WORK/wheel.txt")" = 1 ] ||
  { grep libblocksim "$WORK/wheel.txt"; echo "the wheel holds libblocksim.so more than once"; exit 1; }

cd "$WORK/elsewhere"
"$BUILD/blocksim" run "$SRC/diagrams/cobot/exp_7_3_line.xml" --out "$WORK/ref" --run-name ref --quiet
cp "$WORK/ref/ref.csv" ref.csv
"$VPY" - "$WORK" <<'EOF'
import os, sys
work = sys.argv[1]
import blocksim
here = os.path.dirname(os.path.realpath(blocksim.__file__))
venv = os.path.realpath(os.path.join(work, "venv"))
assert here.startswith(venv + os.sep), f"blocksim imported from {here}, not from the venv {venv}"
# The thesis diagram by its path relative to the installed diagrams (the module's default path).
m = blocksim.load("cobot/exp_7_3_line.xml")
r = m.run()
assert r.completed, r.record
l = r["l"]
# exp_7_3_line: l starts at l0 = 0.226 m (q0) and is steered towards l_ref = 0.2 m, within
# 0.01 m of it at t = 4 s; 401 rows (output_step 0.01 over 4 s).
assert len(l) == 401 and abs(l[0] - 0.226) < 1e-12 and 0.2 < l[-1] < 0.21, (len(l), l[0], l[-1])
# The same numbers as the build tree's `blocksim run` of the source tree's file (ref.csv):
# one engine, so equal to the CSV's 17 significant digits.
import csv
with open("ref.csv") as f:
    rows = list(csv.DictReader(f))
assert len(rows) == len(l) and abs(float(rows[-1]["l"]) - l[-1]) < 1e-12, (rows[-1]["l"], l[-1])
diagram = r.record["diagram"]
assert os.path.realpath(diagram).startswith(here + os.sep), f"loaded {diagram}, not the installed one"
r.to_mat("line.mat")
assert os.path.getsize("line.mat") > 0
try:
    import scipy.io
except ImportError:
    pass
else:
    mat = scipy.io.loadmat("line.mat")
    assert abs(float(mat["l"].ravel()[-1]) - l[-1]) < 1e-12
print(f"blocksim {blocksim.__version__} from {here}: {len(l)} rows, l(end) = {l[-1]:.9f}; line.mat")
EOF
