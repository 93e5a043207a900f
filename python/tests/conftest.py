import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("BLOCKSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def source():
    return SOURCE


@pytest.fixture
def vdp():
    return str(SOURCE / "diagrams" / "demo" / "van_der_pol.xml")


@pytest.fixture
def exe():
    path = os.environ.get("BLOCKSIM_EXE")
    if not path:
        pytest.skip("BLOCKSIM_EXE not set (run through ctest)")
    return path


# x' = sqrt(c - t), x(0) = 0: finite while t < c; c = 1 fails (NaN) at t = 1 of the 2 s run.
SQRT_FAIL = """<?xml version="1.0"?>
<diagram name="sqrt_fail" t_end="2" solver="rk4" step="0.01" output_step="0.1">
  <param name="c" value="3"/>
  <block id="clock" type="Clock"/>
  <block id="f" type="Fcn" inputs="1" expr="sqrt(c-u)"/>
  <block id="x" type="Integrator" x0="0"/>
  <connect from="clock.out" to="f.in"/>
  <connect from="f.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
"""


@pytest.fixture
def sqrt_fail(tmp_path):
    f = tmp_path / "sqrt_fail.xml"
    f.write_text(SQRT_FAIL)
    return f
