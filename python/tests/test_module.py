"""The Python module against the engine: load, params, run, views, errors, interrupt, datasheets."""
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import blocksim


def test_load_and_run_van_der_pol(vdp):
    m = blocksim.load(vdp)
    r = m.run()
    assert r.completed and r.error is None
    assert r.columns == ["t", "x", "v"]
    # The file says t_end 20, output_step 0.01: 2001 rows from t = 0.
    assert r.t.shape == (2001,)
    assert r.t[0] == 0.0 and r.t[-1] == pytest.approx(20.0, abs=1e-12)
    assert r["x"][0] == 2.0 and r["v"][0] == 0.0
    assert r.stats["steps"] > 0 and r.stats["rhs_evals"] > 0


def test_params_read_and_set_harmonic_limit(vdp):
    m = blocksim.load(vdp)
    assert "mu" in m.params and "x1.x0" in m.params
    assert m.params["mu"] == 1.0
    assert m.params.info("mu")["defined"].endswith("van_der_pol.xml:5")
    m.params["mu"] = 0  # x'' + x = 0, x(0) = 2, x'(0) = 0: x = 2 cos t
    assert m.params["mu"] == 0.0
    r = m.run(t_end=10)
    # rtol 1e-8, atol 1e-10 over 10 s of a unit-frequency oscillator: global error well below 1e-5.
    np.testing.assert_allclose(r["x"], 2 * np.cos(r.t), atol=1e-5)
    np.testing.assert_allclose(r["v"], -2 * np.sin(r.t), atol=1e-5)


def test_run_set_applies_to_that_run_only(vdp):
    m = blocksim.load(vdp)
    a = m.run(t_end=5, set={"mu": 0})
    b = m.run(t_end=5)
    assert m.params["mu"] == 1.0
    np.testing.assert_allclose(a["x"], 2 * np.cos(a.t), atol=1e-5)
    assert np.max(np.abs(b["x"] - 2 * np.cos(b.t))) > 0.1  # mu = 1 is not the harmonic one
    assert "mu" in str(a.record["overrides"]) and "mu" not in str(b.record["overrides"])
    assert "mu=0" in a.run_name


def test_run_settings_override(vdp):
    r = blocksim.load(vdp).run(t_end=2, output_step=0.5, solver="rk4", step=1e-3)
    assert list(r.t) == [0.0, 0.5, 1.0, 1.5, 2.0]
    assert "rk4" in r.record["argv"]


def test_unknown_parameter_is_a_diagram_error_with_suggestion(vdp):
    m = blocksim.load(vdp)
    with pytest.raises(blocksim.DiagramError, match="mu"):
        m.set("muu", 3)
    assert m.params["mu"] == 1.0  # left as it was


def test_columns_are_views_without_copy(vdp):
    r = blocksim.load(vdp).run(t_end=1)
    x, v, whole = r["x"], r["v"], r.data()
    assert whole.shape == (r.rows, 3)
    assert np.shares_memory(x, whole) and np.shares_memory(v, whole)
    assert x.strides == (3 * 8,)  # row-major log: a column is strided, not copied
    assert not x.flags.owndata and not x.flags.writeable
    # Values through the view equal the CSV the engine writes from the same log.
    del r  # the arrays keep the result alive
    import gc
    gc.collect()
    assert x[0] == 2.0 and np.all(np.isfinite(x))


def test_view_values_match_csv_and_json(vdp, tmp_path):
    r = blocksim.load(vdp).run(t_end=1)
    r.to_csv(tmp_path / "r.csv")
    r.to_json(tmp_path / "r.json")
    csv = np.loadtxt(tmp_path / "r.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(csv[:, 1], r["x"])
    np.testing.assert_array_equal(csv[:, 0], r.t)
    import json
    rec = json.loads((tmp_path / "r.json").read_text())
    assert rec == r.record
    assert rec["argv"][0] == "run" and rec["argv"][1].endswith("van_der_pol.xml")


def test_record_reruns_from_cli(vdp, exe, tmp_path):
    r = blocksim.load(vdp).run(t_end=1, set={"mu": 0.5})
    r.to_json(tmp_path / "py.json")
    out = subprocess.run([exe, "rerun", str(tmp_path / "py.json"), "--out", str(tmp_path / "again")],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    csv = np.loadtxt(tmp_path / "again" / (r.run_name + ".csv"), delimiter=",", skiprows=1)
    np.testing.assert_array_equal(csv[:, 1], r["x"])


def test_to_mat_round_trip(vdp, tmp_path):
    if not blocksim._blocksim.has_mat:
        pytest.skip("built without matio")
    scipy_io = pytest.importorskip("scipy.io")
    r = blocksim.load(vdp).run(t_end=1)
    r.to_mat(tmp_path / "r.mat")
    mat = scipy_io.loadmat(tmp_path / "r.mat")
    np.testing.assert_array_equal(mat["x"].ravel(), r["x"])


def test_unknown_column_names_the_columns(vdp):
    r = blocksim.load(vdp).run(t_end=0.1)
    with pytest.raises(KeyError, match="columns: t, x, v"):
        r["y"]


BAD = """<?xml version="1.0"?>
<diagram name="bad" t_end="1" solver="rk4" step="0.01" output_step="0.1">
  <block id="x1" type="Integrator" x0="0"/>
  <connect from="x1.out" to="x1.inn"/>
</diagram>
"""


def test_diagram_error_carries_the_cli_message(tmp_path, exe):
    f = tmp_path / "bad.xml"
    f.write_text(BAD)
    with pytest.raises(blocksim.DiagramError) as e:
        blocksim.load(f)
    msg = str(e.value)
    assert "bad.xml:4" in msg and "inn" in msg
    cli = subprocess.run([exe, "check", str(f)], capture_output=True, text=True)
    assert cli.returncode != 0
    assert msg in cli.stderr


NAN = """<?xml version="1.0"?>
<diagram name="nan" t_end="2" solver="rk4" step="0.01" output_step="0.1">
  <block id="clock" type="Clock"/>
  <block id="f" type="Fcn" inputs="1" expr="sqrt(1-u)"/>
  <block id="x" type="Integrator" x0="0"/>
  <connect from="clock.out" to="f.in"/>
  <connect from="f.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
"""


def test_simulation_error_keeps_the_partial_log(tmp_path, exe):
    f = tmp_path / "nan.xml"
    f.write_text(NAN)
    m = blocksim.load(f)
    with pytest.raises(blocksim.SimulationError) as e:
        m.run()
    r = e.value.result
    assert not r.completed and r.error == str(e.value)
    assert "is NaN" in str(e.value) and "block 'x' (Integrator)" in str(e.value)  # blamed
    # x' = sqrt(1 - t) is finite up to t = 1: those rows are kept, x = 2/3 (1 - (1 - t)^1.5).
    assert 0.9 <= r.t_reached <= 1.01 and r.rows >= 10
    # RK4 at h = 0.01 loses order near the sqrt's singular derivative at t = 1: 1e-3 is ample.
    np.testing.assert_allclose(r["x"], 2 / 3 * (1 - (1 - r.t) ** 1.5), atol=1e-3)
    cli = subprocess.run([exe, "run", str(f), "--out", str(tmp_path / "out"), "-q"],
                         capture_output=True, text=True)
    assert cli.returncode == 3 and str(e.value) in cli.stderr
    # raise_on_error=False returns the same partial result.
    r2 = m.run(raise_on_error=False)
    assert not r2.completed and r2.rows == r.rows


def long_run():
    import pathlib
    src = pathlib.Path(__file__).resolve().parents[2]
    return blocksim.load(src / "diagrams" / "demo" / "van_der_pol.xml")


def test_sigint_interrupts_a_run_with_the_partial_log():
    m = long_run()
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            m.run(t_end=1e5, output_step=1.0)  # tens of seconds if not interrupted
    finally:
        timer.cancel()
    assert time.monotonic() - t0 < 30
    r = e.value.result
    assert not r.completed and r.interrupted
    assert 0 < r.t_reached < 1e5 and r.rows > 0
    assert r.t[-1] <= r.t_reached


def test_gil_released_while_integrating():
    m = long_run()
    done = threading.Event()

    def work():
        m.run(t_end=2000, output_step=1.0)
        done.set()

    th = threading.Thread(target=work)
    th.start()
    spins = 0
    while not done.is_set():
        spins += 1
        time.sleep(0.001)
    th.join()
    # Holding the GIL for the whole run would leave this loop a handful of turns.
    assert spins > 50


def test_blocks_and_doc(exe):
    types = [b["type"] for b in blocksim.blocks()]
    assert "Integrator" in types and "Pid" in types and len(types) == len(set(types))
    d = blocksim.doc("Pid")
    assert d["type"] == "Pid" and d["category"] == "control"
    cli = subprocess.run([exe, "blocks", "Pid"], capture_output=True, text=True)
    assert cli.returncode == 0 and cli.stdout.strip() == d["text"].strip()
    with pytest.raises(KeyError, match="Pid"):
        blocksim.doc("Pdi")
