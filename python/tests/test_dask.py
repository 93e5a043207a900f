"""blocksim.sweep(client=...) on a Dask LocalCluster of 2 worker processes (loopback only)."""
import numpy as np
import pytest

import blocksim

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                       host="127.0.0.1", dashboard_address=None)
    c = distributed.Client(cluster)
    c.wait_for_workers(2, timeout=120)
    yield c
    c.close()
    cluster.close()


GRID = {"mu": [0, 0.5, 1, 2], "x1.x0": [1, 2]}
METRICS = {"xf": "final(x)", "xmax": "max(abs(x))"}


def test_dask_table_equals_the_threads_table(vdp, client):
    local = blocksim.sweep(vdp, GRID, metrics=METRICS, t_end=2, as_frame=False)
    remote = blocksim.sweep(vdp, GRID, metrics=METRICS, t_end=2, client=client, as_frame=False)
    for name in local.dtype.names:
        if name != "wall_s":
            np.testing.assert_array_equal(local[name], remote[name])
    info = client.run(blocksim._sweep.worker_info)
    pids = {pid for pid, _ in info.values()}
    assert len(pids) == 2 and blocksim._sweep.worker_info()[0] not in pids  # other processes
    # Each worker compiled the model at most once for 8 tasks.
    assert all(n <= 1 for _, n in info.values()) and sum(n for _, n in info.values()) >= 1
    again = blocksim.sweep(vdp, GRID, metrics=METRICS, t_end=2, client=client, as_frame=False)
    np.testing.assert_array_equal(again["xf"], remote["xf"])
    assert client.run(blocksim._sweep.worker_info) == info  # the cache served the second sweep


def test_dask_failed_point_is_a_row(sqrt_fail, client):
    f = sqrt_fail
    t = blocksim.sweep(f, {"c": [3, 1]}, metrics={"xf": "final(x)"}, client=client, as_frame=False)
    assert list(t["status"]) == ["completed", "failed"]
    assert "is NaN" in t["message"][1]


def _builder_load_folder():
    m = blocksim.Builder("w", t_end=1, solver="rk4", step=0.1, output_step=0.5).add(
        "c", "Constant", value=1).load()
    import pathlib
    return [str(p) for p in pathlib.Path(m.file).parents if p.name.startswith("blocksim-builder-")][0]


def test_builder_models_on_workers_leave_no_folder():
    import os
    cluster = distributed.LocalCluster(n_workers=1, processes=True, threads_per_worker=1,
                                       host="127.0.0.1", dashboard_address=None)
    c = distributed.Client(cluster)
    try:
        c.wait_for_workers(1, timeout=120)
        folders = list(c.run(_builder_load_folder).values())
        assert len(folders) == 1 and os.path.isdir(folders[0])
    finally:
        c.close()
        cluster.close()
    assert not os.path.exists(folders[0])


def test_dask_sweep_of_a_built_model_with_an_include_path(tmp_path, client):
    (tmp_path / "lib").mkdir()
    sub = blocksim.Builder("amp").param("k", 1).inport("u").add("g", "Gain", k="k")
    sub.connect("u", "g.in").outport("y", "g.out").save(tmp_path / "lib" / "amp.xml")
    b = blocksim.Builder("top", t_end=1, solver="rk4", step=0.1, output_step=0.5)
    b.add("c", "Constant", value=2).subsystem("a", file="amp.xml", k=3)
    b.connect("c.out", "a.u").log("a.y", "y")
    m = b.load(include_path=tmp_path / "lib")  # in this process's temporary folder
    t = blocksim.sweep(m, {"a.k": [1, 4]}, metrics={"yf": "final(y)"}, client=client, as_frame=False)
    assert list(t["status"]) == ["completed", "completed"] and list(t["yf"]) == [2.0, 8.0]
