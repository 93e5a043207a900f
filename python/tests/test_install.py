"""cmake --install puts the package where the interpreter finds it (a temporary prefix here)."""
import os
import subprocess
import sys

import pytest


def test_install_tree_imports_and_runs(tmp_path, source):
    build = os.environ.get("BLOCKSIM_BUILD_DIR")
    rel = os.environ.get("BLOCKSIM_PYTHON_INSTALL_DIR")
    if not build or not rel:
        pytest.skip("run through ctest")
    prefix = tmp_path / "prefix"
    out = subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    site = prefix / rel
    assert (site / "blocksim" / "__init__.py").exists()
    # to_mat loads the .mat plugin installed next to the module (when built with matio).
    code = ("import blocksim, sys; r = blocksim.load(sys.argv[1]).run(t_end=1); "
            "print(blocksim.__file__); print(r['x'][0]); "
            "blocksim._blocksim.has_mat and r.to_mat(sys.argv[2])")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    run = subprocess.run([sys.executable, "-c", code, str(source / "diagrams/demo/van_der_pol.xml"),
                          str(tmp_path / "r.mat")],
                         capture_output=True, text=True, env=env)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.split()
    assert lines[0].startswith(str(site)) and float(lines[1]) == 2.0
    import blocksim as built  # the build tree's (PYTHONPATH of the ctest)
    assert (tmp_path / "r.mat").exists() == built._blocksim.has_mat
