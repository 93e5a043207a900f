"""blocksim.sweep and blocksim.Metric: the table, the metrics against numpy over the returned
runs, failed points, errors before any run, threads, Ctrl-C, the CLI's manifest."""
import csv
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import blocksim

GRID = {"mu": [0, 0.5, 1], "x1.x0": [1, 2]}
METRICS = {"xf": "final(x)", "xmax": "max(abs(x))", "xint": "integral(x)", "vat": "at(1.25, v)"}


def test_table_order_columns_and_metrics_against_numpy(vdp):
    table, runs = blocksim.sweep(vdp, GRID, metrics=METRICS, t_end=3, runs=True, as_frame=False)
    assert table.dtype.names == ("index", "run", "mu", "x1.x0", "status", "wall_s",
                                 "xf", "xmax", "xint", "vat", "message")
    # Cartesian product, the last axis varying fastest.
    assert list(table["mu"]) == [0, 0, 0.5, 0.5, 1, 1]
    assert list(table["x1.x0"]) == [1, 2, 1, 2, 1, 2]
    assert list(table["index"]) == list(range(6))
    assert all(table["status"] == "completed") and all(table["message"] == "")
    assert table["run"][3] == "van_der_pol__mu=0.5__x1.x0=2"
    for row, r in zip(table, runs):
        x, v, t = r["x"], r["v"], r.t
        assert x[0] == row["x1.x0"]  # the point's value reached the run
        assert row["xf"] == x[-1] and row["xmax"] == np.max(np.abs(x))
        # The trapezoid rule in t, summed in another order: equal to rounding.
        assert row["xint"] == pytest.approx(np.trapz(x, t), rel=1e-12, abs=1e-12)
        k = np.searchsorted(t, 1.25)  # output_step 0.01: 1.25 is a logged time (to rounding)
        assert row["vat"] == pytest.approx(np.interp(1.25, t, v), rel=1e-9, abs=1e-12)
        assert abs(t[k] - 1.25) < 1e-9
    # mu = 0, x0 = 1: x = cos t, so the metrics have closed forms (rtol 1e-8: 1e-6 is ample).
    assert table["xf"][0] == pytest.approx(np.cos(3.0), abs=1e-6)
    assert table["xint"][0] == pytest.approx(np.sin(3.0), abs=1e-4)  # trapezoid at h = 0.01


def test_a_point_runs_as_a_single_run_with_the_same_values(vdp):
    table, runs = blocksim.sweep(vdp, GRID, metrics=METRICS, t_end=2, runs=True, as_frame=False)
    single = blocksim.load(vdp).run(t_end=2, set={"mu": 0.5, "x1.x0": 2})
    np.testing.assert_array_equal(runs[3].data(), single.data())
    assert runs[3].run_name == single.run_name == table["run"][3]
    assert runs[3].record["overrides"] == single.record["overrides"]


def test_threads_give_the_same_table(vdp):
    one = blocksim.sweep(vdp, GRID, metrics=METRICS, t_end=2, jobs=1, as_frame=False)
    two = blocksim.sweep(vdp, GRID, metrics=METRICS, t_end=2, jobs=2, as_frame=False)
    for name in one.dtype.names:
        if name != "wall_s":
            np.testing.assert_array_equal(one[name], two[name])


def test_model_values_zip_and_range_strings(vdp):
    m = blocksim.load(vdp).set("mu", 0)
    t = blocksim.sweep(m, {"x1.x0": "1:1:3", "x2.x0": [0, 0, 1]}, zip=True,
                       metrics={"x0": "initial(x)", "v0": "initial(v)"}, t_end=0.5, as_frame=False)
    assert list(t["x0"]) == [1, 2, 3] and list(t["v0"]) == [0, 0, 1]
    _, runs = blocksim.sweep(m, {"x1.x0": [2]}, t_end=1, runs=True, as_frame=False)
    np.testing.assert_allclose(runs[0]["x"], 2 * np.cos(runs[0].t), atol=1e-5)  # mu = 0 kept


def test_failed_run_is_a_row_and_the_sweep_goes_on(sqrt_fail):
    f = sqrt_fail
    t = blocksim.sweep(f, {"c": [3, 1, 4]}, metrics={"xf": "final(x)", "tf": "final(t)"},
                       as_frame=False)
    assert list(t["status"]) == ["completed", "failed", "completed"]
    msg = t["message"][1]
    assert "is NaN" in msg and "block 'x' (Integrator)" in msg
    # The failed run's metrics are evaluated over its partial log (sqrt(1 - t) is real to t = 1).
    assert 0.9 <= t["tf"][1] <= 1.0
    assert t["xf"][1] == pytest.approx(2 / 3 * (1 - (1 - t["tf"][1]) ** 1.5), abs=1e-3)
    # The others completed: x(2) = 2/3 (c^1.5 - (c - 2)^1.5).
    for i, c in ((0, 3), (2, 4)):
        assert t["xf"][i] == pytest.approx(2 / 3 * (c ** 1.5 - (c - 2) ** 1.5), abs=1e-6)


def test_errors_before_any_run(vdp):
    with pytest.raises(blocksim.SweepError, match="did you mean.*mu"):
        blocksim.sweep(vdp, {"muu": [1, 2]})
    with pytest.raises(blocksim.SweepError, match="unknown column 'xx'"):
        blocksim.sweep(vdp, {"mu": [1]}, metrics={"m": "final(xx)"})
    with pytest.raises(blocksim.SweepError, match="at character"):
        blocksim.sweep(vdp, {"mu": [1]}, metrics={"m": "final(x"})
    with pytest.raises(blocksim.SweepError, match="same length"):
        blocksim.sweep(vdp, {"mu": [1, 2], "x1.x0": [1]}, zip=True)
    with pytest.raises(blocksim.SweepError, match="two columns named 'mu'"):
        blocksim.sweep(vdp, {"mu": [1]}, metrics={"mu": "final(x)"})
    with pytest.raises(TypeError, match="t_edn"):
        blocksim.load(vdp)._m.run(settings={"t_edn": 1})


def test_metric_object(vdp):
    r = blocksim.load(vdp).run(t_end=2)
    m = blocksim.Metric("max(abs(x)) * 1000")
    assert m.columns == ["x"] and m.text == "max(abs(x)) * 1000"
    assert m.evaluate(r) == np.max(np.abs(r["x"])) * 1000
    assert r.metric("settle(x - 2, 10)") == 0.0  # |x - 2| <= 10 from the first row
    with pytest.raises(blocksim.MetricError, match="did you mean 'x'"):
        blocksim.Metric("final(xx)").evaluate(r)
    with pytest.raises(blocksim.MetricError, match="outside"):
        r.metric("at(5, x)")


def test_same_model_on_python_threads(vdp):
    m = blocksim.load(vdp)
    serial = [m.run(t_end=20, set={"mu": mu}).data().copy() for mu in (0.5, 2)]
    out = {}

    def work(mu):
        out[mu] = m.run(t_end=20, set={"mu": mu}).data()

    ths = [threading.Thread(target=work, args=(mu,)) for mu in (0.5, 2)]
    for th in ths:
        th.start()
    for th in ths:
        th.join()
    np.testing.assert_array_equal(out[0.5], serial[0])
    np.testing.assert_array_equal(out[2], serial[1])


def test_sigint_stops_a_sweep_with_the_finished_rows(vdp):
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            blocksim.sweep(vdp, {"mu": [1] * 40}, t_end=2e4, output_step=1, jobs=2, as_frame=False)
    finally:
        timer.cancel()
    t = e.value.table
    assert len(t) < 40
    assert all(s in ("completed", "failed") for s in t["status"])


def test_table_matches_the_cli_manifest(vdp, exe, tmp_path):
    t = blocksim.sweep(vdp, GRID, metrics=METRICS, t_end=2, as_frame=False)
    args = [exe, "sweep", vdp, "--vary", "mu=0,0.5,1", "--vary", "x1.x0=1,2", "--t-end", "2",
            "--out", str(tmp_path)]
    for k, v in METRICS.items():
        args += ["--metric", f"{k}={v}"]
    out = subprocess.run(args, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    with open(tmp_path / "sweep.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["run"] for r in rows] == list(t["run"])
    for k in METRICS:
        np.testing.assert_array_equal([float(r[k]) for r in rows], t[k])


def test_pandas_frame_when_available(vdp):
    pd = pytest.importorskip("pandas")
    df = blocksim.sweep(vdp, {"mu": [0, 1]}, metrics={"xf": "final(x)"}, t_end=1)
    assert isinstance(df, pd.DataFrame) and list(df["mu"]) == [0, 1]


def test_sweep_runs_are_views_of_their_logs(vdp):
    _, runs = blocksim.sweep(vdp, {"mu": [0, 1]}, t_end=1, runs=True, as_frame=False)
    r = runs[1]
    x = r["x"]
    assert np.shares_memory(x, r.data()) and not x.flags.owndata
    assert x.base is r._r  # the base chain ends at the run, which owns the log
    assert not np.shares_memory(x, runs[0]["x"])
