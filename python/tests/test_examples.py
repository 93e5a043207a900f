"""Each script of examples/python runs (matplotlib's Agg backend) and writes its PNGs."""
import os
import re
import subprocess
import sys

import pytest

pytest.importorskip("matplotlib")

# What each prints, checked: Fig 5.22's integrated wheel paths coincide with the reference (RK4
# at 1 ms reproduces them to ~1e-11 m, SPEC P-11; 1e-9 m is the bound); the printed law (6.5)
# never settles within 1 mm while G3 = 40, G4 = 10 (overdamped, slow root ~5/m) does within
# the 1.2 m push; on the figure eight the curvature jumps between the loops, so RK4 steps
# across a kink: the wheels still stay within 0.1 mm of their reference paths.
EXAMPLES = [
    ("fig_5_22_helix_free_resize.py", [], ["fig_5_22.png"],
     [(r"max \|r_i - r_i,ref\| = (\S+) m", lambda v: float(v) < 1e-9)]),
    ("resize_law_damping.py", ["--quick"], ["resize_law_heatmap.png", "resize_law_curves.png"],
     [(r"G3 =\s+40  G4 =\s+10  settles after (\S+) m", lambda v: 0.1 < float(v) < 1.2),
      (r"G3 =\s+40  G4 =\s+0  settles after (\S+) m", lambda v: v == "nan")]),
    ("figure_eight_free_resize.py", [], ["figure_eight.png", "figure_eight_free_resize.xml"],
     [(r"wheel 2: max \|r - r_ref\| = (\S+) m", lambda v: float(v) < 1e-4),
      (r"wheel 1: .* largest size (\S+) m", lambda v: abs(float(v) - 0.28) < 1e-4)]),
]


@pytest.mark.parametrize("script,extra,outputs,says", EXAMPLES, ids=[e[0] for e in EXAMPLES])
def test_example_runs(source, tmp_path, script, extra, outputs, says):
    env = dict(os.environ, MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, str(source / "examples" / "python" / script),
                          "--out", str(tmp_path)] + extra, capture_output=True, text=True, env=env,
                         timeout=600)
    assert out.returncode == 0, out.stderr
    for pattern, ok in says:
        found = re.search(pattern, out.stdout)
        assert found and ok(found.group(1)), (pattern, out.stdout)
    for name in outputs:
        f = tmp_path / name
        assert f.exists() and f.stat().st_size > 10000 or name.endswith(".xml"), name
        if name.endswith(".png"):
            assert f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
