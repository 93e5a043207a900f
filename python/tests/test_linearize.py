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


# ---- LinearModel's methods (through blocksim's C++ LTI numerics) ---------------------------

# (s + 3) / (s^2 + 3 s + 2) under e = r - 4 y: T = (s + 3) / (s^2 + 7 s + 14), poles
# -3.5 +- j sqrt(7)/2, zero -3, DC gain 3/14.
ZLOOP = LOOP.replace('num="[2]"', 'num="[1 3]"')
A_, B_, C_, D_ = [[-7.0, -14.0], [1.0, 0.0]], [[1.0], [0.0]], [[1.0, 3.0]], [[0.0]]
REL = 1e-10  # exact matrices: a few well-conditioned operations from the closed form


def T(s):
    return (s + 3) / (s * s + 7 * s + 14)


def step_closed_form(t):
    a, b = 3.5, np.sqrt(7.0) / 2
    c1 = -3.0 / 14
    c2 = (1.0 + a * c1) / b  # y(0) = 0, y'(0) = 1 (T ~ 1/s at infinity)
    return 3.0 / 14 + np.exp(-a * t) * (c1 * np.cos(b * t) + c2 * np.sin(b * t))


def rel_err(a, b):
    return np.max(np.abs(np.asarray(a) - np.asarray(b)) / np.maximum(np.abs(np.asarray(b)), 1e-300))


def test_methods_against_closed_forms():
    lin = blocksim.LinearModel.from_matrices(A_, B_, C_, D_)
    p = lin.poles()
    assert p.dtype == complex and p.shape == (2,)
    ref = np.array([-3.5 - 1j * np.sqrt(7) / 2, -3.5 + 1j * np.sqrt(7) / 2])  # negative imaginary first
    assert rel_err(p, ref) < REL
    _, zeta, wn = lin.damping()
    assert rel_err(wn, [np.sqrt(14.0)] * 2) < REL and rel_err(zeta, [3.5 / np.sqrt(14.0)] * 2) < REL
    assert rel_err(lin.zeros(), [-3.0 + 0j]) < REL
    assert abs(lin.dcgain() - 3.0 / 14) < REL * 3.0 / 14
    w = np.logspace(-2, 2, 9)
    G = lin.freqresp(w)
    assert G.shape == (9,) and G.dtype == complex
    assert rel_err(G, T(1j * w)) < REL
    t = np.linspace(0.0, 3.0, 31)
    y = lin.step(t)
    assert y.shape == (31,)
    # y(0) = 0: absolute there; relative elsewhere (y is O(0.2), well away from zero after t = 0).
    assert abs(y[0]) < 1e-15 and rel_err(y[1:], step_closed_form(t[1:])) < REL


# scipy goes through a transfer function whose numerator has a leading ~0, and warns of it
@pytest.mark.filterwarnings("ignore:Badly conditioned filter coefficients")
def test_methods_against_scipy():
    signal = pytest.importorskip("scipy.signal")
    lin = blocksim.LinearModel.from_matrices(A_, B_, C_, D_)
    w = np.logspace(-2, 2, 17)
    _, H = signal.freqresp((np.array(A_), np.array(B_), np.array(C_), np.array(D_)), w)
    assert rel_err(lin.freqresp(w), H) < REL
    z, p, k = signal.ss2zpk(np.array(A_), np.array(B_), np.array(C_), np.array(D_))
    assert rel_err(np.sort_complex(lin.poles()), np.sort_complex(p)) < REL
    assert rel_err(lin.zeros(), z) < REL
    t = np.linspace(0.0, 3.0, 31)
    _, ys = signal.step((np.array(A_), np.array(B_), np.array(C_), np.array(D_)), T=t)
    # lsim's step is exact for a constant input (matrix exponential); from t > 0, relative.
    assert rel_err(lin.step(t)[1:], ys[1:]) < REL
    # A discrete model: cont2discrete (ZOH) at h = 0.1, its response at z = e^{jwh}.
    h = 0.1
    Ad, Bd, Cd, Dd, _ = signal.cont2discrete((np.array(A_), np.array(B_), np.array(C_), np.array(D_)), h)
    dlin = blocksim.LinearModel.from_matrices(Ad, Bd, Cd, Dd, sample_time=h)
    wd = np.linspace(0.1, np.pi / h, 7)
    _, Hd = signal.dfreqresp((Ad, Bd, Cd, Dd, h), wd * h)
    assert rel_err(dlin.freqresp(wd), Hd) < REL
    assert abs(dlin.dcgain() - 3.0 / 14) < REL


def test_mimo_shapes_and_siso_only_zeros():
    lin = blocksim.LinearModel.from_matrices([[-1.0, 0.0], [0.0, -2.0]], np.eye(2), np.eye(2),
                                             np.zeros((2, 2)))
    w = [0.0, 1.0, 10.0]
    G = lin.freqresp(w)
    assert G.shape == (3, 2, 2)
    assert rel_err(G[:, 0, 0], 1 / (1j * np.array(w) + 1)) < REL
    assert np.all(G[:, 0, 1] == 0)
    assert lin.step([0.0, 1.0]).shape == (2, 2, 2)
    g = lin.dcgain()
    assert g.shape == (2, 2) and rel_err(np.diag(g), [1.0, 0.5]) < REL
    with pytest.raises(ValueError, match=r"single-input single-output model; this one has 2 inputs and 2 outputs"):
        lin.zeros()


def test_methods_of_a_linearized_diagram(tmp_path):
    # Central differences of a linear map (TOL above): the model's numbers carry ~1e-10
    # relative error, so 1e-8 here.
    lin = load(tmp_path, ZLOOP).linearize(inputs=["r.out"], outputs=["g.out"])
    ref = np.array([-3.5 - 1j * np.sqrt(7) / 2, -3.5 + 1j * np.sqrt(7) / 2])
    assert rel_err(lin.poles(), ref) < TOL
    assert rel_err(lin.zeros(), [-3.0 + 0j]) < TOL
    assert abs(lin.dcgain() - 3.0 / 14) < TOL
    w = np.logspace(-1, 1, 5)
    assert rel_err(lin.freqresp(w), T(1j * w)) < TOL


def test_docstring_examples_run():
    import doctest
    finder, runner = doctest.DocTestFinder(), doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(blocksim.LinearModel, "LinearModel", globs={"blocksim": blocksim, "np": np}):
        runner.run(test)
    assert runner.failures == 0 and runner.tries >= 6


def test_linearize_format_mat_reads_back(tmp_path, exe, source):
    sio = pytest.importorskip("scipy.io")
    import json
    import subprocess
    if not blocksim._blocksim.has_mat:
        pytest.skip("built without matio")
    diagram = source / "tests" / "data" / "linearize" / "mass_spring.xml"
    subprocess.run([exe, "linearize", str(diagram), "--input", "f.out", "--output", "x.out",
                    "--output", "acc.out", "--format", "both", "--out", str(tmp_path), "--quiet"],
                   check=True)
    j = json.loads((tmp_path / "mass_spring.linear.json").read_text())
    m = sio.loadmat(str(tmp_path / "mass_spring.linear.mat"))
    for k in ("A", "B", "C", "D"):
        assert m[k].shape == np.array(j[k]).shape
        assert np.array_equal(m[k], np.array(j[k]))  # the same doubles: no rounding on the way
    for k in ("states", "inputs", "outputs"):
        assert m[k].shape == (len(j[k]), 1)
        assert [str(c[0]) for c in m[k][:, 0]] == j[k]
    for k in ("t", "sample_time", "error_estimate"):
        assert m[k].shape == (1, 1) and m[k][0, 0] == j[k]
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


def test_sample_time_gives_the_model_the_cli_writes(tmp_path, exe, source):
    # A continuous plant under a zero-order hold and a discrete PI controller (h = 0.1 s):
    # Model.linearize(..., sample_time=0.1) and `blocksim linearize --sample-time 0.1` are one
    # discrete model, the same names and sample time, the same matrices (the JSON holds
    # shortest round-trip decimals: equal to 1e-14 relative, a margin for the two processes'
    # identical arithmetic).
    import json
    import subprocess
    diagram = source / "tests" / "data" / "bode" / "sampled_pi.xml"
    subprocess.run([exe, "linearize", str(diagram), "--input", "r.out", "--output", "plant.out",
                    "--sample-time", "0.1", "--out", str(tmp_path), "--quiet"], check=True)
    j = json.loads((tmp_path / "sampled_pi.linear.json").read_text())
    assert j["sample_time"] == 0.1
    assert j["states"] == ["plant.x", "c.x"]
    m = blocksim.load(str(diagram))
    for lin in (m.linearize(inputs=["r.out"], outputs=["plant.out"], sample_time=0.1),
                m.linearize(inputs=["r.out"], outputs=["plant.out"])):  # default: the period
        assert lin.sample_time == 0.1
        assert lin.state_names == j["states"]
        assert lin.input_names == ["r.out"] and lin.output_names == ["plant.out"]
        for k in ("A", "B", "C", "D"):
            ref = np.array(j[k])
            got = np.asarray(getattr(lin, k))
            assert got.shape == ref.shape
            assert np.abs(got - ref).max() <= 1e-14 * max(1.0, np.abs(ref).max())
        # Its poles are the roots of the hand characteristic polynomial
        # (z - 1)(z - a) + (1 - a)(0.8 z - 0.6), a = exp(-h).
        a = np.exp(-0.1)
        ref = np.sort_complex(np.roots([1.0, -(1 + a) + 0.8 * (1 - a), a - 0.6 * (1 - a)]))
        assert rel_err(np.sort_complex(lin.poles()), ref) < 1e-10
