"""The Python API's arguments: include paths, extra logs, wrong types as TypeError naming the
argument, scalars where lists are expected, suggestions for unknown parameters, and messages
that speak of keyword arguments rather than command-line flags."""
import json
import re
import subprocess

import numpy as np
import pytest

import blocksim

AMP = """<?xml version="1.0"?>
<diagram name="amp">
  <param name="k" value="1"/>
  <inport name="u"/>
  <block id="g" type="Gain" k="k"/>
  <connect from="u" to="g.in"/>
  <outport name="y" from="g.out"/>
</diagram>
"""

TOP = """<?xml version="1.0"?>
<diagram name="top" t_end="1" solver="rk4" step="0.01" output_step="0.5">
  <block id="c" type="Constant" value="2"/>
  <subsystem id="a" file="amp.xml" k="3"/>
  <connect from="c.out" to="a.u"/>
  <log signal="a.y" name="y"/>
</diagram>
"""


@pytest.fixture
def split(tmp_path):
    """top.xml in one directory including amp.xml of another (found through an include path)."""
    (tmp_path / "lib").mkdir()
    (tmp_path / "top").mkdir()
    (tmp_path / "lib" / "amp.xml").write_text(AMP)
    (tmp_path / "top" / "top.xml").write_text(TOP)
    return tmp_path / "top" / "top.xml", tmp_path / "lib"


def test_load_takes_include_paths(split, exe, tmp_path):
    top, lib = split
    with pytest.raises(blocksim.DiagramError) as e:
        blocksim.load(top)
    assert "--" not in str(e.value) and "include_path" in str(e.value)
    for inc in (lib, str(lib), [lib], (str(lib),)):  # one path or a list of them
        m = blocksim.load(top, include_path=inc)
        assert m.include_path == [str(lib)]
        np.testing.assert_array_equal(m.run()["y"], [6.0, 6.0, 6.0])
    m = blocksim.load(top, include_path=lib).set("a.k", 4)  # a set() that reads the files again
    r = m.run()
    np.testing.assert_array_equal(r["y"], [8.0, 8.0, 8.0])
    # The record repeats the run on the command line.
    assert r.record["argv"][2:6] == ["--set", "a.k=4", "--include-path", str(lib)]
    r.to_json(tmp_path / "r.json")
    out = subprocess.run([exe, "rerun", str(tmp_path / "r.json"), "--out", str(tmp_path / "again")],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    # A sweep of the model reads the include path too.
    t = blocksim.sweep(m, {"c.value": [1, 5]}, metrics={"yf": "final(y)"}, as_frame=False)
    assert list(t["status"]) == ["completed", "completed"] and list(t["yf"]) == [4.0, 20.0]


def test_run_logs_extra_signals_and_states(vdp, exe, tmp_path):
    m = blocksim.load(vdp)
    r = m.run(t_end=1, log={"f.out": "force"}, log_state="x1")
    states = [c for c in r.columns if c.startswith("x1.")]
    assert r.columns[:4] == ["t", "x", "v", "force"] and len(states) == 1
    # f = mu (1 - x^2) v - x with mu = 1, evaluated by the engine on the logged rows; the
    # integrator's state is its output. Same arithmetic in another order: 1e-12.
    x, v = r["x"], r["v"]
    np.testing.assert_allclose(r["force"], (1 - x * x) * v - x, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(r[states[0]], x)
    # The same columns as `blocksim run --log f.out=force --log-state x1`.
    cli = subprocess.run([exe, "run", vdp, "--t-end", "1", "--log", "f.out=force", "--log-state",
                          "x1", "--out", str(tmp_path / "cli"), "-q"], capture_output=True, text=True)
    assert cli.returncode == 0, cli.stderr
    csv = np.loadtxt(tmp_path / "cli" / "van_der_pol.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(csv, r.data())
    assert "--log" in r.record["argv"] and "--log-state" in r.record["argv"]
    # Other forms of log=: an address (named after itself), "ADDR=NAME", pairs, lists.
    assert "f.out" in m.run(t_end=0.1, log="f.out").columns
    assert m.run(t_end=0.1, log=["f.out=g", ("x1.out", "xx")]).columns[3:] == ["g", "xx"]
    assert m.run(t_end=0.1, log_state=["x1", "x2"]).columns[3:] == ["x1." + states[0][3:],
                                                                     "x2." + states[0][3:]]
    # Per run: the model itself logs what its file says.
    assert m.run(t_end=0.1).columns == ["t", "x", "v"]
    with pytest.raises(blocksim.DiagramError, match=r"^Model\.run\(log=\.\.\.\): .*'nope'"):
        m.run(t_end=0.1, log="nope.out")
    with pytest.raises(blocksim.DiagramError, match=r"^Model\.run\(log_state=\.\.\.\): .*'nope'"):
        m.run(t_end=0.1, log_state="nope")


def test_unknown_parameter_key_suggests_like_set(vdp):
    m = blocksim.load(vdp)
    with pytest.raises(blocksim.DiagramError) as by_set:
        m.set("muu", 1)
    with pytest.raises(KeyError) as by_key:
        m.params["muu"]
    msg = by_key.value.args[0]
    assert "did you mean 'mu'" in msg and "(parameters: mu)" in msg
    assert msg in str(by_set.value)
    with pytest.raises(KeyError, match=r"parameters: mu"):
        m.params.info("nope")
    with pytest.raises(KeyError, match=r"x1\.x0"):
        m.params["x1.x00"]


def wrong_calls(vdp):
    m = blocksim.load(vdp)
    r = m.run(t_end=0.1)
    return [
        (lambda: blocksim.load(None), r"load\(path=\.\.\.\): expected a path.*NoneType"),
        (lambda: blocksim.load(vdp, include_path=3), r"load\(include_path=\.\.\.\).*int"),
        (lambda: m.run(t_end="3"), r"Model\.run\(t_end=\.\.\.\): expected a number, got str"),
        (lambda: m.run(rtol=[1e-6]), r"Model\.run\(rtol=\.\.\.\): expected a number, got list"),
        (lambda: m.run(solver=3), r"Model\.run\(solver=\.\.\.\): expected a string, got int"),
        (lambda: m.run(set=[("mu", 1)]), r"Model\.run\(set=\.\.\.\): expected a dict"),
        (lambda: m.run(set={"mu": object()}), r"Model\.run\(set=\{'mu': \.\.\.\}\)"),
        (lambda: m.run(set={1: 2}), r"Model\.run\(set=\{\.\.\.\}\)"),
        (lambda: m.run(raise_on_error="no"), r"raise_on_error"),
        (lambda: m.run(log=3), r"Model\.run\(log=\.\.\.\)"),
        (lambda: m.run(log_state=3), r"Model\.run\(log_state=\.\.\.\)"),
        (lambda: m.set(3, 1), r"Model\.set\(path=\.\.\.\): expected a string, got int"),
        (lambda: m.set("mu", {"a": 1}), r"Model\.set\(value=\.\.\.\).*got dict"),
        (lambda: m.set("mu", [[1, 2], [3]]), r"Model\.set\(value=\.\.\.\): expected rows of the same length"),
        (lambda: m.params.__setitem__("mu", None), r"Model\.set\(value=\.\.\.\).*NoneType"),
        (lambda: m.params[3], r"Model\.params\[\.\.\.\].*int"),
        (lambda: r[3], r"Result\[\.\.\.\].*int"),
        (lambda: r.to_csv(None), r"Result\.to_csv\(path=\.\.\.\)"),
        (lambda: r.metric(3), r"Result\.metric\(text=\.\.\.\)"),
        (lambda: blocksim.Metric(3), r"Metric\(text=\.\.\.\)"),
        (lambda: blocksim.Metric("final(x)").evaluate("r"), r"Metric\.evaluate\(result=\.\.\.\)"),
        (lambda: blocksim.sweep(3, {"mu": [1]}), r"sweep\(model_or_file=\.\.\.\)"),
        (lambda: blocksim.sweep(vdp, 3), r"sweep\(grid=\.\.\.\)"),
        (lambda: blocksim.sweep(vdp, {"mu": object()}), r"sweep\(grid=\{'mu': \.\.\.\}\)"),
        (lambda: blocksim.sweep(vdp, {"mu": [object()]}), r"sweep\(grid=\{'mu': \[\.\.\.\]\}\)"),
        (lambda: blocksim.sweep(vdp, {"mu": [1]}, jobs="2"), r"sweep\(jobs=\.\.\.\)"),
        (lambda: blocksim.sweep(vdp, {"mu": [1]}, metrics=3), r"sweep\(metrics=\.\.\.\)"),
        (lambda: blocksim.sweep(vdp, {"mu": [1]}, t_end="1"), r"sweep\(t_end=\.\.\.\)"),
        (lambda: blocksim.sweep(vdp, {"mu": [1]}, set=[1]), r"sweep\(set=\.\.\.\)"),
        (lambda: blocksim.doc(3), r"doc\(type_name=\.\.\.\)"),
        (lambda: blocksim.sweep(vdp, {"mu": [1]}, zip="no"), r"sweep\(zip=\.\.\.\)"),
        (lambda: blocksim.sweep(vdp, {"mu": [1]}, runs=1), r"sweep\(runs=\.\.\.\)"),
        (lambda: blocksim.sweep(vdp, {"mu": [1]}, as_frame="yes"), r"sweep\(as_frame=\.\.\.\)"),
        (lambda: blocksim.Builder("b", title=3), r"Builder\(title=\.\.\.\)"),
        (lambda: blocksim.Builder("b").add("g", "Gain", k=object()), r"<block k=\.\.\.>"),
        (lambda: blocksim.Builder("b").save(None), r"Builder\.save\(path=\.\.\.\)"),
    ]


def test_wrong_types_raise_type_error_naming_the_argument(vdp):
    for call, pattern in wrong_calls(vdp):
        with pytest.raises(TypeError) as e:
            call()
        msg = str(e.value)
        assert re.search(pattern, msg), (pattern, msg)
        assert "PYBIND11" not in msg and "C++" not in msg, msg


def test_scalars_and_numpy_values_where_lists_or_numbers_are_expected(vdp):
    m = blocksim.load(vdp)
    m.set("mu", np.float32(0.5)).set("x1.x0", np.int64(1))
    assert m.params["mu"] == 0.5 and m.params["x1.x0"] == 1.0
    r = m.run(t_end=np.float64(1.0), output_step=np.float32(0.5))
    assert list(r.t) == [0.0, 0.5, 1.0]
    t = blocksim.sweep(vdp, {"mu": 0.5, "x1.x0": [1, 2]}, t_end=1, as_frame=False)  # one value
    assert list(t["mu"]) == [0.5, 0.5] and list(t["x1.x0"]) == [1.0, 2.0]
    t = blocksim.sweep(vdp, {"mu": np.array([0, 1])}, t_end=1, jobs=np.int64(1), as_frame=False)
    assert list(t["mu"]) == [0.0, 1.0]


def test_python_errors_do_not_speak_of_command_line_flags(vdp, split):
    m = blocksim.load(vdp)
    errors = []

    def catch(call, kind):
        with pytest.raises(kind) as e:
            call()
        errors.append(str(e.value))

    catch(lambda: m.set("nope", 1), blocksim.DiagramError)
    catch(lambda: m.set("x1.nope", 1), blocksim.DiagramError)
    catch(lambda: m.run(t_end=-1), blocksim.DiagramError)
    catch(lambda: m.run(solver="rk9"), blocksim.DiagramError)
    catch(lambda: m.run(solver="rk4", step=0), blocksim.DiagramError)
    catch(lambda: m.run(rtol=0, atol=-1, max_step=float("inf")), blocksim.DiagramError)
    catch(lambda: m.run(t_end=1, set={"nope": 1}), blocksim.DiagramError)
    catch(lambda: blocksim.Builder("b").load().run(), blocksim.DiagramError)  # no t_end, solver
    catch(lambda: blocksim.load(split[0]), blocksim.DiagramError)
    catch(lambda: blocksim.sweep(vdp, {"mu": "1:0:3"}), blocksim.SweepError)
    catch(lambda: blocksim.sweep(vdp, {}), blocksim.SweepError)
    catch(lambda: blocksim.sweep(vdp, {"mu": [1, 2], "x1.x0": [1]}, zip=True), blocksim.SweepError)
    catch(lambda: blocksim.sweep(vdp, {"mu": [1]}, metrics={"e": "final(nope)"}), blocksim.SweepError)
    catch(lambda: blocksim.sweep(vdp, {"mu": [1]}, metrics=["e=final(x)", "e=max(x)"]), blocksim.SweepError)
    catch(lambda: blocksim.sweep(vdp, {"nope": [1]}), (blocksim.SweepError, blocksim.DiagramError))
    for msg in errors:
        assert not re.search(r"(^|[\s(`'\"])--[a-z]", msg), msg
        assert "blocksim params" not in msg and "LoadOptions" not in msg, msg
    # Where a flag stood, the keyword argument is named.
    assert "t_end=" in errors[2] and "solver=" in errors[3] and "step=" in errors[4]
    assert "include_path" in errors[8] and "grid" in errors[9] and "zip=True" in errors[11]
    assert "Model.params" in errors[0]


def test_record_of_a_python_run_still_names_the_flags(vdp):
    """The record's argv repeats the run on the command line, so it keeps the flags."""
    r = blocksim.load(vdp).run(t_end=1, set={"mu": 2}, log="f.out")
    assert r.record["argv"][2:] == ["--set", "mu=2", "--log", "f.out", "--t-end", "1"]
    assert json.loads(json.dumps(r.record)) == r.record
