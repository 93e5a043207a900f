"""Builder: diagrams built in code load back to the same compiled model as the hand-written XML."""
import re

import numpy as np
import pytest

import blocksim


def vdp_builder():
    b = blocksim.Builder("van_der_pol", title="Van der Pol oscillator", t_end=20, solver="cvode-bdf",
                         rtol=1e-8, atol=1e-10, output_step=0.01)
    b.param("mu", 1)
    b.add("x1", "Integrator", x0=2).add("x2", "Integrator", x0=0)
    b.add("f", "Fcn", inputs=2, expr="mu*(1-u1^2)*u2-u1")
    b.connect("x2.out", "x1.in").connect("x1.out", "f.in1").connect("x2.out", "f.in2")
    b.connect("f.out", "x2.in")
    b.log("x1.out", "x").log("x2.out", "v")
    return b


def normalized(model):
    """check's description without the file name and line numbers (the only allowed difference)."""
    return re.sub(r"\(FILE:\d+\)", "(FILE)", model.describe().replace(model.file, "FILE"))


def test_builder_reproduces_van_der_pol(vdp, tmp_path):
    built = vdp_builder().load(tmp_path / "van_der_pol.xml")
    ref = blocksim.load(vdp)
    assert normalized(built) == normalized(ref)
    assert sorted(built.params) == sorted(ref.params)
    a, b = built.run(t_end=3), ref.run(t_end=3)
    assert a.columns == b.columns
    np.testing.assert_array_equal(a.data(), b.data())  # same model, same solver: bit-identical


def test_comparison_sees_a_different_model(vdp, tmp_path):
    b = vdp_builder()
    b._items = [(k, p.replace('x0="2"', 'x0="2.5"')) for k, p in b._items]
    a, ref = b.load(tmp_path / "x.xml").run(t_end=3), blocksim.load(vdp).run(t_end=3)
    assert not np.array_equal(a.data(), ref.data())


def test_inline_and_file_subsystems(tmp_path):
    sub = blocksim.Builder()
    sub.param("k", 1).inport("u").add("g", "Gain", k="k").connect("u", "g.in").outport("y", "g.out")
    sub.save(tmp_path / "amp.xml")

    b = blocksim.Builder("subs", t_end=1, solver="rk4", step=0.01, output_step=0.1)
    b.add("c", "Constant", value=2)
    inner = b.subsystem("inl")
    inner.inport("u").add("g", "Gain", k=3).connect("u", "g.in").outport("y", "g.out")
    b.subsystem("fil", file="amp.xml", k=5)
    b.connect("c.out", "inl.u").connect("c.out", "fil.u")
    b.log("inl.y", "a").log("fil.y", "b")
    m = b.load(tmp_path / "subs.xml")
    assert m.params["fil.k"] == 5.0
    r = m.run()
    np.testing.assert_array_equal(r["a"], np.full(r.rows, 6.0))
    np.testing.assert_array_equal(r["b"], np.full(r.rows, 10.0))


def test_builder_rejects_duplicate_ids_and_bad_settings():
    b = blocksim.Builder("d")
    b.add("x", "Integrator")
    with pytest.raises(ValueError, match="already used"):
        b.add("x", "Gain")
    with pytest.raises(TypeError, match="t_edn"):
        blocksim.Builder("d", t_edn=1)


def test_builder_errors_are_located_in_the_saved_file(tmp_path):
    b = blocksim.Builder("e", t_end=1, solver="rk4", step=0.01, output_step=0.1)
    b.add("x", "Integrator").connect("x.out", "x.nope")
    with pytest.raises(blocksim.DiagramError, match=r"e\.xml:3"):
        b.load(tmp_path / "e.xml")
