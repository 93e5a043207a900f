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


def chain(n):
    """x_i' = -x_i + x_{i-1} (x_0 = r): n Integrators, a bidiagonal A."""
    x = ['<diagram name="chain" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">',
         '  <block id="r" type="Constant" value="1"/>']
    prev = "r.out"
    for i in range(1, n + 1):
        x.append(f'  <block id="e{i}" type="Sum" signs="+-"/>')
        x.append(f'  <block id="x{i}" type="Integrator" x0="0"/>')
        x.append(f'  <connect from="{prev}" to="e{i}.in1"/>')
        x.append(f'  <connect from="x{i}.out" to="e{i}.in2"/>')
        x.append(f'  <connect from="e{i}.out" to="x{i}.in"/>')
        prev = f"x{i}.out"
    x.append("</diagram>")
    return "\n".join(x)


def test_small_models_are_numpy_large_ones_scipy_sparse(tmp_path):
    # 998 states + 1 input + 1 output = 1000: numpy arrays; 999 states: scipy.sparse (CSC)
    expected = lambda n: (np.diag(-np.ones(n)) + np.diag(np.ones(n - 1), -1))
    small = load(tmp_path, chain(998)).linearize(inputs=["r.out"], outputs=["x998.out"])
    assert isinstance(small.A, np.ndarray) and small.A.shape == (998, 998)
    assert np.abs(small.A - expected(998)).max() < TOL
    sparse = pytest.importorskip("scipy.sparse")
    big = load(tmp_path, chain(999)).linearize(inputs=["r.out"], outputs=["x999.out"])
    for M, shape in ((big.A, (999, 999)), (big.B, (999, 1)), (big.C, (1, 999)), (big.D, (1, 1))):
        assert sparse.isspmatrix_csc(M) and M.shape == shape
    assert big.A.nnz == 999 + 998
    assert np.abs(big.A.toarray() - expected(999)).max() < TOL
    assert abs(big.B[0, 0] - 1) < TOL and big.B.nnz == 1
    assert abs(big.C[0, 998] - 1) < TOL and big.D.nnz == 0


def test_large_model_without_scipy_is_a_clear_error(tmp_path, monkeypatch):
    import sys
    m = load(tmp_path, chain(999))
    monkeypatch.setitem(sys.modules, "scipy.sparse", None)  # import scipy.sparse fails
    with pytest.raises(ImportError, match=r"1001 states, inputs and outputs .*scipy\.sparse "
                                          r"matrices, but scipy cannot be imported"):
        m.linearize(inputs=["r.out"], outputs=["x999.out"])
