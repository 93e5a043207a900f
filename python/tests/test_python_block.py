"""Blocks written in Python (blocksim.PythonBlock, <block type="python" class="module:Class">)."""

import math
import re
import subprocess
import sys
import threading

import numpy as np
import pytest

import blocksim

SOLVERS = ["cvode-bdf", "cvode-adams", "rk4", "euler"]


def settings(solver):
    """Run settings per solver: fixed-step ones on a 1 ms grid, CVODE at tight tolerances."""
    if solver in ("rk4", "euler"):
        return dict(solver=solver, step=1e-3)
    return dict(solver=solver, rtol=1e-10, atol=1e-12)


# --- The blocks -----------------------------------------------------------------------------

class Friction(blocksim.PythonBlock):
    """Coulomb + viscous friction, f = Fc tanh(v / v0) + b v (smoothed at v = 0)."""
    input_ports = {"v": 1}
    output_ports = {"f": 1}
    parameters = {"Fc": 1.0, "b": 0.1, "v0": 0.05}

    def outputs(self, t, x, u, p):
        v = u["v"][0]
        return {"f": p["Fc"] * math.tanh(v / p["v0"]) + p["b"] * v}


class MassSpringActuator(blocksim.PythonBlock):
    """Mass-spring-damper driven through a first-order actuator: states (position, velocity,
    force); m x'' = F - k x - c x', tau F' = u - F."""
    input_ports = {"u": 1}
    output_ports = {"x": 3}
    parameters = {"m": 1.0, "k": 4.0, "c": 0.4, "tau": 0.2, "x0": [0.5, 0.0, 0.0]}
    continuous_states = 3
    initial_state = "x0"
    feedthrough = []

    def outputs(self, t, x, u, p):
        return {"x": x}

    def derivatives(self, t, x, u, p):
        pos, vel, force = x
        return [vel, (force - p["k"] * pos - p["c"] * vel) / p["m"], (u["u"][0] - force) / p["tau"]]


class FirstOrderFilter(blocksim.PythonBlock):
    """x[k+1] = a x[k] + (1 - a) u[k], y = x."""
    input_ports = {"u": 1}
    output_ports = {"y": 1}
    parameters = {"a": 0.8, "dt": 0.1, "x0": 2.0}
    discrete_states = 1
    initial_state = "x0"
    sample_time = "dt"
    feedthrough = []

    def outputs(self, t, x, u, p):
        return {"y": x[0]}

    def update(self, t, x, u, p):
        return p["a"] * x[0] + (1 - p["a"]) * u["u"][0]


class BouncingBall(blocksim.PythonBlock):
    """Height and velocity under gravity; at h = 0 falling, v -> -e v."""
    output_ports = {"h": 1}
    parameters = {"g": 9.81, "e": 0.5, "h0": 1.0}
    continuous_states = 2
    initial_state = 0.0
    feedthrough = []

    def __init__(self):
        self.note = "made at load"  # allowed: the instance never changes afterwards

    def outputs(self, t, x, u, p):
        return {"h": x[0]}

    def derivatives(self, t, x, u, p):
        return [x[1], -p["g"]]

    def zero_crossings(self, t, x, u, p):
        return [x[0]]

    def on_zero_crossing(self, t, x, u, p, fired):
        if fired[0] < 0:
            return [0.0, -p["e"] * x[1]]
        return None


class Lift(BouncingBall):
    """The ball dropped from h0 (the initial state from a parameter)."""
    parameters = {"g": 9.81, "e": 0.5, "h0": 1.0, "start": [1.0, 0.0]}
    initial_state = "start"


def friction_loop(friction, solver, builtin=False):
    """m v' = sin(t) - f(v), m = 1: a stateless friction block in a loop with an Integrator."""
    b = blocksim.Builder("fric", t_end=4, output_step=0.05, **settings(solver))
    b.param("mu", 0.3)
    b.add("clk", "Clock")
    b.add("drive", "Fcn", expr="sin(u)")
    if builtin:
        b.add("fr", "Fcn", expr="2*mu*tanh(u/0.05) + 0.1*u")
    else:
        b.add("fr", friction, Fc="2*mu")
    b.add("net", "Sum", signs="+-")
    b.add("v", "Integrator", x0=0)
    b.connect("clk.out", "drive.in")
    b.connect("drive.out", "net.in1")
    b.connect("fr.out" if builtin else "fr.f", "net.in2")
    b.connect("net.out", "v.in")
    b.connect("v.out", "fr.in" if builtin else "fr.v")
    b.log("v.out", "v")
    b.log("fr.out" if builtin else "fr.f", "f")
    return b


# --- Against built-in blocks ------------------------------------------------------------------

# Tolerances. Fixed-step solvers take the same steps on the same grid, and the Python block and
# the built-in blocks compute the same formulas in another order: the runs differ by rounding
# only (1e-12). CVODE chooses its steps from error estimates that rounding differences can tip,
# so its runs agree to its tolerances (rtol 1e-10, atol 1e-12): 1e-7 absolute over these runs.
def tol(solver):
    return 1e-12 if solver in ("rk4", "euler") else 1e-7


@pytest.mark.parametrize("solver", SOLVERS)
def test_friction_block_equals_the_same_law_in_builtin_blocks(solver):
    ours = friction_loop(Friction, solver).load().run()
    ref = friction_loop(None, solver, builtin=True).load().run()
    assert ours.columns == ref.columns and ours.rows == ref.rows == 81
    np.testing.assert_allclose(ours.data(), ref.data(), rtol=0, atol=tol(solver))
    assert np.max(np.abs(ours["v"])) > 0.1  # the loop moved


def msd_diagram(solver, python):
    b = blocksim.Builder("msd", t_end=5, output_step=0.05, **settings(solver))
    b.add("u", "Step", time=0.5, after=2)
    if python:
        b.add("plant", MassSpringActuator, tau=0.25)
        b.connect("u.out", "plant.u")
        b.log("plant.x", "x")
    else:  # the same system as a StateSpace: states (x, v, F)
        b.add("plant", "StateSpace", A=[[0, 1, 0], [-4, -0.4, 1], [0, 0, -4]], B=[[0], [0], [4]],
              C=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], D=0, x0=[0.5, 0, 0])
        b.connect("u.out", "plant.in")
        b.log("plant.out", "x")
    return b


@pytest.mark.parametrize("solver", SOLVERS)
def test_three_state_block_equals_the_same_system_in_builtin_blocks(solver):
    ours = msd_diagram(solver, True).load().run()
    ref = msd_diagram(solver, False).load().run()
    assert ours.columns == ref.columns == ["t", "x[1]", "x[2]", "x[3]"]
    np.testing.assert_allclose(ours.data(), ref.data(), rtol=0, atol=tol(solver))
    assert ours["x"][-1, 2] == pytest.approx(2.0, abs=1e-3)  # the actuator reached the step


def test_discrete_block_against_its_closed_form():
    # x[k] = a^k x0 + (1 - a^k) u for a constant u: y held between the hits at k dt.
    b = blocksim.Builder("filt", t_end=2, solver="rk4", step=0.01, output_step=0.1)
    b.add("u", "Constant", value=1)
    b.add("f", FirstOrderFilter, a=0.5)
    b.connect("u.out", "f.u")
    b.log("f.y", "y")
    r = b.load().run()
    k = np.rint(r.t / 0.1)
    expected = 0.5 ** k * 2.0 + (1 - 0.5 ** k) * 1.0
    np.testing.assert_allclose(r["y"], expected, rtol=0, atol=1e-14)  # rounding of 20 products
    assert r.stats["discrete_hits"] >= 20


def test_discrete_states_need_a_sample_time():
    class NoRate(blocksim.PythonBlock):
        output_ports = {"y": 1}
        discrete_states = 1

        def outputs(self, t, x, u, p):
            return {"y": x[0]}

        def update(self, t, x, u, p):
            return x

    b = blocksim.Builder("d", t_end=1)
    b.add("n", NoRate)
    with pytest.raises(blocksim.DiagramError, match=r"\.xml:\d+: block 'n' \(python\).*"
                                                    r"discrete_states = 1 needs a sample_time"):
        b.load()


@pytest.mark.parametrize("solver", ["cvode-bdf", "cvode-adams", "rk4", "euler"])
def test_zero_crossing_is_located_and_resets_the_state(solver):
    # Dropped from h0 = 1: the bounce at t1 = sqrt(2 h0 / g), then h = e g t1 s - g s^2 / 2
    # (s = t - t1) until the next bounce at s = 2 e t1.
    g, e = 9.81, 0.5
    step = 1e-4
    run = dict(settings(solver), step=step) if solver in ("rk4", "euler") else settings(solver)
    b = blocksim.Builder("ball", t_end=0.8, output_step=0.01, **run)
    b.add("ball", Lift)
    b.log("ball.h", "h")
    r = b.load().run()
    t1 = math.sqrt(2 / g)
    s = r.t - t1
    expected = np.where(s < 0, 1 - g * r.t ** 2 / 2, e * g * t1 * s - g * s ** 2 / 2)
    # CVODE locates the root to its precision and the state is reset there: the trajectory
    # is within the solver's tolerances (1e-7). A fixed-step solver sees the crossing at the
    # end of the step it happens in (no location inside a step), so the bounce is late by less
    # than one step h and the trajectory after it is off by at most (1 + e) v1 h, v1 = g t1;
    # euler's own error, g h t / 2 ~ 4e-4, comes on top of that.
    if solver in ("rk4", "euler"):
        atol = (1 + e) * g * t1 * step + (g * step * 0.8 / 2 if solver == "euler" else 0)
    else:
        atol = 1e-7
    np.testing.assert_allclose(r["h"], expected, rtol=0, atol=atol)
    assert r.stats["zero_crossing_events"] == 1
    assert r.t[-1] < t1 + 2 * e * t1  # one bounce only in the run


def test_zero_crossing_without_reset_is_an_event_at_its_root():
    class Threshold(blocksim.PythonBlock):
        input_ports = {"u": 1}
        output_ports = {"y": 1}

        def outputs(self, t, x, u, p):
            return {"y": 1.0 if u["u"][0] > 0.3 else 0.0}

        def zero_crossings(self, t, x, u, p):
            return u["u"][0] - 0.3

    b = blocksim.Builder("thr", t_end=1, output_step=0.1, **settings("cvode-bdf"))
    b.add("clk", "Clock")
    b.add("th", Threshold)
    b.add("x", "Integrator")  # x = integral of y = t - 0.3 after the event
    b.connect("clk.out", "th.u")
    b.connect("th.y", "x.in")
    b.log("x.out", "x")
    r = b.load().run()
    assert r.stats["zero_crossing_events"] == 1
    np.testing.assert_allclose(r["x"], np.maximum(r.t - 0.3, 0), rtol=0, atol=1e-6)


# --- Parameters -------------------------------------------------------------------------------

def test_parameters_are_attributes_with_expressions_and_settable_by_path():
    m = friction_loop(Friction, "rk4").load()
    assert m.params["fr.Fc"] == pytest.approx(0.6)  # "2*mu", mu = 0.3
    f0 = m.run()["f"][-1]
    m.set("mu", 0.5)
    assert m.params["fr.Fc"] == pytest.approx(1.0)
    ref = friction_loop(None, "rk4", builtin=True).load().set("mu", 0.5).run()
    r = m.run()
    assert r["f"][-1] != f0
    np.testing.assert_allclose(r.data(), ref.data(), rtol=0, atol=1e-12)


def test_an_attribute_that_is_no_parameter_is_located_with_a_suggestion():
    b = blocksim.Builder("x", t_end=1)
    b.add("c", "Constant", value=1)
    b.add("fr", Friction, Fcc=2)
    b.connect("c.out", "fr.v")
    with pytest.raises(blocksim.DiagramError,
                       match=r"\.xml:\d+: block 'fr' \(python\): unknown attribute 'Fcc' "
                             r"\(known: class, Fc, b, v0\); did you mean 'Fc'\?"):
        b.load()


def test_a_parameter_of_the_wrong_kind_is_located():
    b = blocksim.Builder("x", t_end=1)
    b.add("c", "Constant", value=1)
    b.add("fr", Friction, Fc=[1, 2])
    b.connect("c.out", "fr.v")
    with pytest.raises(blocksim.DiagramError, match=r"block 'fr' \(python\): attribute 'Fc'"):
        b.load()


def test_feedthrough_is_what_the_compiler_orders_by():
    # u = -x(position): a loop through the block. With feedthrough = [] its output reads only
    # the state, so the loop has a state in it; declared as reading u (the default: all
    # inputs), the same loop is algebraic.
    def loop(cls):
        b = blocksim.Builder("loop", t_end=1, solver="rk4", step=0.01, output_step=0.5)
        b.add("plant", cls)
        b.add("pick", "Selector", indices=[1])
        b.add("neg", "Gain", k=-1)
        b.connect("plant.x", "pick.in")
        b.connect("pick.out", "neg.in")
        b.connect("neg.out", "plant.u")
        b.log("plant.x", "x")
        return b.load()

    assert loop(MassSpringActuator).run().completed

    class ReadsU(MassSpringActuator):
        feedthrough = None

    with pytest.raises(blocksim.DiagramError, match=r"algebraic loop"):
        loop(ReadsU)


# --- Bad declarations and bad values ----------------------------------------------------------

def loaded(cls, t_end=1, **attrs):
    b = blocksim.Builder("bad", t_end=t_end, solver="rk4", step=0.01, output_step=0.1)
    b.add("c", "Clock")
    b.add("blk", cls, **attrs)
    if cls.input_ports:
        b.connect("c.out", "blk." + next(iter(cls.input_ports)))
    for name in cls.output_ports:
        b.log("blk." + name, name)
    return b.load()


def test_unknown_port_in_feedthrough_is_located():
    class Bad(Friction):
        feedthrough = ["vv"]

    with pytest.raises(blocksim.DiagramError,
                       match=r"\.xml:\d+: block 'blk' \(python\): class .*Bad: feedthrough: 'vv' "
                             r"is not an input \(inputs: v\); did you mean 'v'\?"):
        loaded(Bad)


@pytest.mark.parametrize("value, message", [
    ([1.0, 2.0, 3.0], r"outputs\(\)\['f'\]: expected a number, got 3 values"),
    (float("nan"), r"outputs\(\)\['f'\]: element 1 is nan \(expected finite values\)"),
    ("abc", r"outputs\(\)\['f'\]: expected a number, got str"),
])
def test_a_wrong_output_value_stops_the_run_with_the_port_and_what_was_expected(value, message):
    class Bad(Friction):
        def outputs(self, t, x, u, p):
            return {"f": value if t >= 0.5 else 0.0}

    with pytest.raises(blocksim.SimulationError, match=r"block 'blk'.*" + message) as info:
        loaded(Bad).run()
    partial = info.value.result
    assert not partial.completed and partial.rows == 5  # rows t = 0 .. 0.4 kept
    assert partial.t_reached == pytest.approx(0.5)


def test_wrong_output_keys_are_named():
    class Misspelt(Friction):
        def outputs(self, t, x, u, p):
            return {"f": 0.0, "ff": 1.0}

    class Missing(Friction):
        def outputs(self, t, x, u, p):
            return {}

    class NotADict(Friction):
        def outputs(self, t, x, u, p):
            return 0.0

    with pytest.raises(blocksim.SimulationError,
                       match=r"returned 'ff', which is not an output \(outputs: f\); did you mean 'f'\?"):
        loaded(Misspelt).run()
    with pytest.raises(blocksim.SimulationError, match=r"returned no value for output 'f'"):
        loaded(Missing).run()
    with pytest.raises(blocksim.SimulationError, match=r"returned float; expected a dict"):
        loaded(NotADict).run()


def test_a_wrong_derivative_size_is_named():
    class Short(MassSpringActuator):
        def derivatives(self, t, x, u, p):
            return [0.0, 0.0]

    with pytest.raises(blocksim.SimulationError,
                       match=r"Short\.derivatives\(\): expected 3 values, got 2 values"):
        loaded(Short).run()


@pytest.mark.parametrize("attrs, message", [
    (dict(input_ports={"v": 0}), r"input_ports\['v'\]: expected a size >= 1, got 0"),
    (dict(input_ports={"v": "2y3"}), r"input_ports\['v'\]: expected a size"),
    (dict(output_ports={"v": 1}), r"port name 'v' is both an input and an output"),
    (dict(continuous_states=2), r"continuous_states = 2 needs derivatives"),
    (dict(initial_state="x00"), r"initial_state: 'x00' is not a parameter"),
    (dict(sample_time=0.1), r"sample_time is for update\(\)"),
    (dict(parameters={"class": 1}), r"parameters: 'class' is the block's own attribute"),
])
def test_bad_declarations_are_located(attrs, message):
    Bad = type("Bad", (Friction,), attrs)
    with pytest.raises(blocksim.DiagramError, match=r"\.xml:\d+: block 'blk' \(python\).*" + message):
        loaded(Bad)


def test_wrong_initial_state_size_names_the_parameter():
    with pytest.raises(blocksim.DiagramError,
                       match=r"block 'blk' \(python\): attribute 'x0': expected 3 initial values "
                             r"\(3 continuous \+ 0 discrete states\), got 2"):
        loaded(MassSpringActuator, x0=[1, 2])


# --- Exceptions -------------------------------------------------------------------------------

class Fails(blocksim.PythonBlock):
    input_ports = {"v": 1}
    output_ports = {"f": 1}

    def outputs(self, t, x, u, p):
        if t >= 0.3:
            return {"f": helper_that_divides(u["v"][0])}
        return {"f": 0.0}


def helper_that_divides(v):
    return float(v) / 0.0


def test_a_python_exception_is_a_simulation_error_with_block_time_and_traceback():
    with pytest.raises(blocksim.SimulationError) as info:
        loaded(Fails).run()
    msg = str(info.value)
    assert "block 'blk'" in msg and "t = 0.3" in msg, msg
    assert "Fails.outputs() raised Traceback (most recent call last):" in msg
    assert "in helper_that_divides" in msg and "return float(v) / 0.0" in msg
    assert "ZeroDivisionError: float division by zero" in msg
    r = info.value.result
    assert r.rows == 3 and not r.completed  # t = 0, 0.1, 0.2 kept
    again = loaded(Fails).run(raise_on_error=False)
    assert not again.completed and "ZeroDivisionError" in again.error


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("method", ["derivatives", "zero_crossings"])
def test_an_exception_in_any_method_under_any_solver_names_the_method(solver, method):
    class Raises(BouncingBall):
        def derivatives(self, t, x, u, p):
            if method == "derivatives" and t > 0.2:
                raise KeyError("from derivatives")
            return [x[1], -p["g"]]

        def zero_crossings(self, t, x, u, p):
            if method == "zero_crossings" and t > 0.2:
                raise KeyError("from zero_crossings")
            return [x[0] + 1]

    b = blocksim.Builder("r", t_end=1, output_step=0.1, **settings(solver))
    b.add("blk", Raises)
    b.log("blk.h", "h")
    with pytest.raises(blocksim.SimulationError) as info:
        b.load().run()
    msg = str(info.value)
    assert re.search(rf"block 'blk' \(python\) \S*Raises\.{method}\(\) raised Traceback", msg), msg
    assert f"KeyError: 'from {method}'" in msg
    # The time named is the call's (CVODE's trial point may lie past its last accepted step).
    assert float(re.search(r"failed at t = (\S+) s", msg).group(1)) > 0.2
    assert not info.value.result.completed


def test_the_class_is_imported_by_module_and_name(tmp_path, monkeypatch):
    (tmp_path / "userblocks_gain.py").write_text(
        "import blocksim\n"
        "class Gain(blocksim.PythonBlock):\n"
        "    input_ports = {'u': 1}\n"
        "    output_ports = {'y': 1}\n"
        "    parameters = {'k': 1.0}\n"
        "    def outputs(self, t, x, u, p):\n"
        "        return {'y': p['k'] * u['u'][0]}\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    xml = tmp_path / "g.xml"
    xml.write_text("""<?xml version="1.0"?>
<diagram name="g" t_end="1" solver="rk4" step="0.1" output_step="0.5">
  <param name="K" value="3"/>
  <block id="clk" type="Clock"/>
  <block id="g" type="python" class="userblocks_gain:Gain" k="K + 1"/>
  <connect from="clk.out" to="g.u"/>
  <log signal="g.y" name="y"/>
</diagram>
""")
    r = blocksim.load(xml).run()
    np.testing.assert_array_equal(r["y"], 4 * r.t)
    bad = tmp_path / "bad.xml"
    bad.write_text(xml.read_text().replace("userblocks_gain:Gain", "userblocks_gain:Gian"))
    with pytest.raises(blocksim.DiagramError,
                       match=r"bad\.xml:5: block 'g' \(python\): attribute 'class': module 'userblocks_gain' has no "
                             r"'Gian' \(its PythonBlock classes: Gain\)"):
        blocksim.load(bad)
    missing = tmp_path / "missing.xml"
    missing.write_text(xml.read_text().replace("userblocks_gain:Gain", "no_such_module_x:Gain"))
    with pytest.raises(blocksim.DiagramError, match=r"missing\.xml:5: .*cannot import module "
                                                    r"'no_such_module_x'"):
        blocksim.load(missing)


def test_the_command_line_says_the_block_needs_python(exe, tmp_path):
    xml = tmp_path / "py.xml"
    xml.write_text("""<?xml version="1.0"?>
<diagram name="py" t_end="1">
  <block id="g" type="python" class="mod:Gain"/>
</diagram>
""")
    p = subprocess.run([exe, "run", str(xml), "--out", str(tmp_path / "o"), "--quiet"],
                       capture_output=True, text=True)
    assert p.returncode == 1
    assert f"{xml}:3: block 'g': block type 'python' (class 'mod:Gain') is a block written in " \
           "Python: it runs only when the diagram is loaded from Python (blocksim.load)" in p.stderr


# --- Run state stays out of the block: several runs at once -----------------------------------

def test_one_model_runs_on_two_threads_at_once_as_it_runs_serially():
    m = msd_diagram("cvode-bdf", True).load()
    serial = [m.run(set={"plant.k": k}).data().copy() for k in (2, 6)]
    out = [None, None]

    def work(i, k):
        out[i] = m.run(set={"plant.k": k}).data().copy()

    for _ in range(3):
        threads = [threading.Thread(target=work, args=(i, k)) for i, k in enumerate((2, 6))]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        for i in range(2):
            np.testing.assert_array_equal(out[i], serial[i])  # bit for bit


def test_a_sweep_on_two_threads_equals_serial_runs():
    m = friction_loop(Friction, "rk4").load()
    values = [0.1, 0.2, 0.3, 0.4]
    table, runs = blocksim.sweep(m, {"mu": values}, metrics={"v": "final(v)"}, jobs=2,
                                 runs=True, as_frame=False)
    for mu, run in zip(values, runs):
        np.testing.assert_array_equal(run.data(), m.run(set={"mu": mu}).data())
    assert len(set(table["v"])) == 4



def test_a_sweep_on_dask_workers_imports_the_class_by_its_module(tmp_path, monkeypatch):
    # The workers are other processes: they import the class's module like any Python code,
    # from their own sys.path (a LocalCluster's worker processes start with the client's).
    distributed = pytest.importorskip("distributed")
    (tmp_path / "userblocks_dask_gain.py").write_text(
        "import blocksim\n"
        "class Gain(blocksim.PythonBlock):\n"
        "    input_ports = {'u': 1}\n"
        "    output_ports = {'y': 1}\n"
        "    parameters = {'k': 1.0}\n"
        "    def outputs(self, t, x, u, p):\n"
        "        return {'y': p['k'] * u['u'][0]}\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import userblocks_dask_gain
    b = blocksim.Builder("dask_gain", t_end=1, solver="rk4", step=0.1, output_step=0.5)
    b.add("clk", "Clock").add("g", userblocks_dask_gain.Gain, k=1).connect("clk.out", "g.u")
    b.log("g.y", "y")
    m = b.load(tmp_path / "dask_gain.xml")
    cluster = distributed.LocalCluster(n_workers=1, processes=True, threads_per_worker=1,
                                       host="127.0.0.1", dashboard_address=None)
    try:
        with distributed.Client(cluster) as client:
            t = blocksim.sweep(m, {"g.k": [2, 5]}, metrics={"yf": "final(y)"}, client=client,
                               as_frame=False)
    finally:
        cluster.close()
    assert list(t["status"]) == ["completed", "completed"], list(t["message"])
    # y = k t at t = 1: k * 1.0 exactly (Clock's t is the grid time 1.0)
    np.testing.assert_array_equal(t["yf"], [2.0, 5.0])

# --- Datasheet, docs --------------------------------------------------------------------------

def test_doc_of_a_python_block_comes_from_its_docstring_and_attributes():
    d = blocksim.doc(MassSpringActuator)
    assert d["type"] == "python" and d["class"].endswith(":MassSpringActuator")
    assert d["inputs"] == {"u": "1"} and d["outputs"] == {"x": "3"}
    assert [p["name"] for p in d["params"]] == ["m", "k", "c", "tau", "x0"]
    assert d["summary"].startswith("Mass-spring-damper driven")
    assert "States: 3 continuous, 0 discrete" in d["text"] and "Feedthrough: none" in d["text"]
    assert "python" in [b["type"] for b in blocksim.blocks()]


def test_matrix_ports():
    class Transpose(blocksim.PythonBlock):
        input_ports = {"A": "2x3"}
        output_ports = {"At": (3, 2)}

        def outputs(self, t, x, u, p):
            assert u["A"].shape == (2, 3)
            return {"At": u["A"].T}

    b = blocksim.Builder("m", t_end=0.2, solver="rk4", step=0.1, output_step=0.1)
    b.add("c", "Constant", value=[[1, 2, 3], [4, 5, 6]])
    b.add("tr", Transpose)
    b.connect("c.out", "tr.A")
    b.log("tr.At", "At")
    r = b.load().run()
    # Logged column-major: At = [[1, 4], [2, 5], [3, 6]] -> 1 2 3 4 5 6.
    assert r.columns[1:] == ["At[1][1]", "At[2][1]", "At[3][1]", "At[1][2]", "At[2][2]", "At[3][2]"]
    np.testing.assert_array_equal(r.data()[0, 1:], [1, 2, 3, 4, 5, 6])


def test_inputs_and_state_are_read_only_views_of_this_call():
    class Writes(Friction):
        def outputs(self, t, x, u, p):
            u["v"][0] = 1.0
            return {"f": 0.0}

    with pytest.raises(blocksim.SimulationError, match=r"ValueError: assignment destination is read-only"):
        loaded(Writes).run()


# --- The page's example, and the cost of a call ----------------------------------------------

def test_the_example_of_docs_adding_a_block_runs_as_the_page_says():
    import pathlib
    import re
    page = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "adding-a-block.md").read_text()
    section = page[page.index("## Blocks in Python"):]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    scope = {"__name__": "adding_a_block_example"}
    exec(compile(code, "docs/adding-a-block.md", "exec"), scope)
    r = scope["r"]
    # y = 1 - exp(-t / tau), tau = 2 T = 0.5; CVODE at rtol 1e-9, atol 1e-12.
    np.testing.assert_allclose(r["y"], 1 - np.exp(-r.t / 0.5), rtol=0, atol=1e-8)
    assert blocksim.doc(scope["Lag"])["summary"] == "First-order lag: tau dx/dt = u - x, y = x."


def test_a_python_block_call_costs_microseconds_not_tens():
    # 40k outputs() calls (1 s of rk4 at 1e-4, four stages a step). Without the run's thread
    # running inside a Python frame, each call mapped and unmapped the thread's frame stack:
    # about 20 us a call. The bound, 5 us, leaves room for a loaded machine (0.25 us measured).
    class Pass(blocksim.PythonBlock):
        input_ports = {"u": 1}
        output_ports = {"y": 1}

        def outputs(self, t, x, u, p):
            return {"y": u["u"][0]}

    b = blocksim.Builder("pass", t_end=1, solver="rk4", step=1e-4, output_step=0.1)
    b.add("clk", "Clock")
    b.add("blk", Pass)
    b.add("x", "Integrator")
    b.connect("clk.out", "blk.u")
    b.connect("blk.y", "x.in")
    b.log("x.out", "x")
    b.param("k", 1)
    m = b.load()
    m.run()
    best = min(_cpu_of(m.run) for _ in range(3))
    assert best / 40000 < 5e-6, f"{best / 40000 * 1e9:.0f} ns per call"
    # The same on a sweep's two worker threads: 4 runs, 160k calls.
    sweep = min(_cpu_of(lambda: blocksim.sweep(m, {"k": [1, 2, 3, 4]}, jobs=2, as_frame=False))
                for _ in range(2))
    assert sweep / 160000 < 5e-6, f"{sweep / 160000 * 1e9:.0f} ns per call in a sweep"


def _cpu_of(f):
    import time
    c0 = time.process_time()
    f()
    return time.process_time() - c0


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-q"]))
