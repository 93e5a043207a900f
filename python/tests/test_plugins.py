"""Block plugins from Python: load(..., plugins=[...]) for that model only, blocks() and doc()
with plugins=, and sweeps on threads and on Dask workers, which load the base model's plugins.
The test plugins are built in the build tree (tests/package/plugins/): TestThrower integrates
its input, x' = u, so a Constant c feeding it gives x(t) = c t exactly (rk4 is exact on it)."""
import os

import numpy as np
import pytest

import blocksim

BUILD = os.environ.get("BLOCKSIM_BUILD_DIR", "build")
PLUGIN = os.path.join(BUILD, "tests", "plugins", "libblocksim_test_throwing.so")
pytestmark = pytest.mark.skipif(not os.path.exists(PLUGIN), reason="test plugins not built")


@pytest.fixture
def thrower(tmp_path):
    f = tmp_path / "thrower.xml"
    f.write_text('<diagram name="thrower" t_end="1" solver="rk4" step="0.25" output_step="0.25">\n'
                 '  <block id="c" type="Constant" value="2"/>\n'
                 '  <block id="t" type="TestThrower"/>\n'
                 '  <connect from="c.out" to="t.in"/>\n'
                 '  <log signal="t.out" name="x"/>\n'
                 '</diagram>\n')
    return str(f)


def test_load_with_plugins_knows_the_types_for_that_model_only(thrower):
    m = blocksim.load(thrower, plugins=[PLUGIN])
    assert m.plugins == [os.path.abspath(PLUGIN)]
    np.testing.assert_allclose(m.run()["x"], [0, 0.5, 1, 1.5, 2], rtol=0, atol=1e-15)
    with pytest.raises(blocksim.DiagramError, match="unknown block type 'TestThrower'"):
        blocksim.load(thrower)
    assert "TestThrower" in [d["type"] for d in blocksim.blocks(plugins=PLUGIN)]
    assert "TestThrower" not in [d["type"] for d in blocksim.blocks()]
    assert "x' = u" in blocksim.doc("TestThrower", plugins=[PLUGIN])["text"]


def test_a_bad_plugin_is_a_located_diagram_error(thrower, tmp_path):
    bad = tmp_path / "libnot.so"
    bad.write_text("not a shared object\n" * 8)
    with pytest.raises(blocksim.DiagramError, match="plugins: plugin '.*libnot.so': not a whole ELF"):
        blocksim.load(thrower, plugins=[str(bad)])


def test_a_plugin_block_that_throws_in_calc_is_a_simulation_error(thrower):
    m = blocksim.load(thrower, plugins=[PLUGIN])
    m.set("t.throw_in", "calc")
    m.set("t.at", 0.5)
    with pytest.raises(blocksim.SimulationError, match="TestThrower.*calc throws"):
        m.run()


def test_sweep_on_threads_loads_the_plugins_of_the_model(thrower):
    m = blocksim.load(thrower, plugins=[PLUGIN])
    t = blocksim.sweep(m, {"c.value": [1, 3]}, metrics={"xf": "final(x)"}, jobs=2, as_frame=False)
    assert list(t["status"]) == ["completed", "completed"]
    np.testing.assert_allclose(t["xf"], [1, 3], rtol=0, atol=1e-15)


def test_sweep_on_dask_workers_loads_the_plugins_of_the_model(thrower):
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=1, processes=True, threads_per_worker=1,
                                       host="127.0.0.1", dashboard_address=None)
    try:
        with distributed.Client(cluster) as client:
            m = blocksim.load(thrower, plugins=[PLUGIN])
            t = blocksim.sweep(m, {"c.value": [1, 3]}, metrics={"xf": "final(x)"},
                               client=client, as_frame=False)
    finally:
        cluster.close()
    assert list(t["status"]) == ["completed", "completed"], list(t["message"])
    np.testing.assert_allclose(t["xf"], [1, 3], rtol=0, atol=1e-15)


def test_builder_load_passes_the_plugins():
    b = blocksim.Builder("built", t_end=1, solver="rk4", step=0.25, output_step=0.25)
    b.add("c", "Constant", value=2).add("t", "TestThrower").connect("c.out", "t.in")
    b.log("t.out", "x")
    with pytest.raises(blocksim.DiagramError, match="unknown block type 'TestThrower'"):
        b.load()
    # x' = 2 from x = 0: exact in rk4 (a polynomial of degree 1), so 1e-15 is rounding only
    np.testing.assert_allclose(b.load(plugins=[PLUGIN]).run()["x"], [0, 0.5, 1, 1.5, 2],
                               rtol=0, atol=1e-15)
