"""Model.linearize: A, B, C, D of continuous diagrams against matrices written by hand and,
where scipy is installed, the transfer function of scipy.signal.ss2tf."""
import numpy as np
import pytest

import blocksim

# Central differences of a linear map: rounding only (eps |f| / cbrt(eps) ~ 1e-10): 1e-8.
TOL = 1e-8

LOOP = """<diagram name="loop" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r"  type="Constant" value="1"/>
  <block id="e"  type="Sum" signs="+-"/>
  <block id="g"  type="TransferFcn" num="[2]" den="[1 3 2]"/>
  <block id="k"  type="Gain" k="4"/>
  <connect from="r.out" to="e.in1"/>
  <connect from="k.out" to="e.in2"/>
  <connect from="e.out" to="g.in"/>
  <connect from="g.out" to="k.in"/>
</diagram>"""


def load(tmp_path, text):
    p = tmp_path / "lin.xml"
    p.write_text(text)
    return blocksim.load(str(p))


def test_feedback_loop_against_its_closed_loop(tmp_path):
    # G = 2 / (s^2 + 3 s + 2) in controllable canonical form (x1' = -3 x1 - 2 x2 + e, x2' = x1,
    # y = 2 x2) under e = r - 4 y: the closed loop 2 / (s^2 + 3 s + 10).
    lin = load(tmp_path, LOOP).linearize(inputs=["r.out"], outputs=["g.out"])
    A = np.array([[-3.0, -2.0 - 8.0], [1.0, 0.0]])
    assert lin.A.shape == (2, 2)
    assert np.abs(lin.A - A).max() < TOL
    assert np.abs(lin.B - np.array([[1.0], [0.0]])).max() < TOL
    assert np.abs(lin.C - np.array([[0.0, 2.0]])).max() < TOL
    assert np.abs(lin.D).max() < TOL
    assert lin.input_names == ["r.out"]
    assert lin.output_names == ["g.out"]
    assert len(lin.state_names) == 2
    assert lin.t == 0.0 and lin.sample_time == 0.0
    assert lin.error_estimate < TOL
    signal = pytest.importorskip("scipy.signal")
    num, den = signal.ss2tf(lin.A, lin.B, lin.C, lin.D)
    assert np.allclose(den, [1.0, 3.0, 10.0], atol=1e-7)
    assert np.allclose(num[0][-1], 2.0, atol=1e-7)


def test_bad_address_is_a_located_diagram_error(tmp_path):
    m = load(tmp_path, LOOP)
    with pytest.raises(blocksim.DiagramError, match=r"--input 'r\.nope': no such signal"):
        m.linearize(inputs=["r.nope"], outputs=["g.out"])
    with pytest.raises(blocksim.DiagramError, match=r"must lie in \[0, 1\]"):
        m.linearize(inputs=["r.out"], outputs=["g.out"], at=2)
