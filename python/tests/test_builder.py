"""Builder: diagrams built in code load back to the same compiled model as the hand-written XML."""
import gc
import multiprocessing
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import blocksim


def vdp_builder(x0=2):
    b = blocksim.Builder("van_der_pol", title="Van der Pol oscillator", t_end=20, solver="cvode-bdf",
                         rtol=1e-8, atol=1e-10, output_step=0.01)
    b.param("mu", 1)
    b.add("x1", "Integrator", x0=x0).add("x2", "Integrator", x0=0)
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
    b = vdp_builder(x0=2.5)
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


def test_builder_name_is_never_a_path(tmp_path):
    target = tmp_path / "escaped"
    for name in (str(target), "../x", "a/b", "a.b", "1st", "", "a b"):
        with pytest.raises(ValueError, match="not an identifier"):
            blocksim.Builder(name, t_end=1, solver="rk4", step=0.1, output_step=0.1)
    with pytest.raises(TypeError, match="Builder"):
        blocksim.Builder(target)
    assert not os.path.exists(str(target) + ".xml")


def test_names_must_be_identifiers_so_no_attribute_adds_a_block():
    b = blocksim.Builder("inj", t_end=1, solver="rk4", step=0.1, output_step=0.1)
    evil = 'k="1"/><block id="evil" type="Constant" value="1"/><x a'
    with pytest.raises(ValueError, match="not an identifier"):
        b.add("g", "Gain", **{evil: 1})
    for call in (lambda: b.add("g.h", "Gain"), lambda: b.add('g"', "Gain"),
                 lambda: b.param("a-b", 1), lambda: b.inport("u v"), lambda: b.outport("y<", "g.out"),
                 lambda: b.subsystem("s/t"), lambda: b.subsystem("k", file="x.xml", **{"a=": 1})):
        with pytest.raises(ValueError, match="not an identifier"):
            call()
    b.add("c", "Constant", value=1)
    assert "evil" not in b.xml() and [k for k in b.load().params if k.startswith("evil")] == []


def test_values_are_escaped_and_control_characters_refused(tmp_path):
    title = 'a "quoted" <title> & \'more\'\nsecond line'
    b = blocksim.Builder("esc", title=title, t_end=1, solver="rk4", step=0.1, output_step=0.5)
    b.param("lim", "1 < 2 && 3 > 2")  # an expression with the XML's special characters
    b.add("c", "Constant", value="lim").log("c.out", "c<out>&'")
    with pytest.raises(ValueError, match="control character"):
        blocksim.Builder("bad", title="bell\x07").xml()
    m = b.load(tmp_path / "esc.xml")
    assert m.params["lim"] == 1.0 and m.params.info("lim")["expression"] == "1 < 2 && 3 > 2"
    assert m.run()["c<out>&'"][0] == 1.0
    import xml.etree.ElementTree as ET
    root = ET.parse(tmp_path / "esc.xml").getroot()
    assert root.get("title") == title and len(root) == 3


def builder_folder(path):
    """The blocksim-builder-* folder `path` lies in."""
    for p in pathlib.Path(path).parents:
        if p.name.startswith("blocksim-builder-"):
            return p
    raise AssertionError(f"{path} is not in a blocksim-builder-* folder")


def builder_files_script():
    return (
        "import os, pathlib, blocksim\n"
        "def folder(p):\n"
        "    return [str(q) for q in pathlib.Path(p).parents if q.name.startswith('blocksim-builder-')][0]\n"
        "b = blocksim.Builder('t', t_end=1, solver='rk4', step=0.1, output_step=0.5)\n"
        "b.add('c', 'Constant', value=1).log('c.out', 'c')\n"
        "m1, m2 = b.load(), b.load()\n"
        "assert folder(m1.file) == folder(m2.file), (m1.file, m2.file)\n"
        "assert m1.file != m2.file and os.path.basename(m1.file) == 't.xml'\n"
        "m1.set('c.value', 2)  # reads the file again\n"
        "assert m1.run()['c'][0] == 2.0\n"
        "f = m2.file\n"
        "del m2\n"
        "import gc; gc.collect()\n"
        "assert not os.path.exists(f) and os.path.exists(m1.file)\n"
        "print(folder(m1.file))\n")


def test_builder_load_keeps_one_temporary_folder_removed_at_exit():
    out = subprocess.run([sys.executable, "-c", builder_files_script()], capture_output=True,
                         text=True, env=dict(os.environ), timeout=120)
    assert out.returncode == 0, out.stderr
    folder = out.stdout.strip()
    assert os.path.basename(folder).startswith("blocksim-builder-")
    assert not os.path.exists(folder)


def _child_load(q):
    b = blocksim.Builder("w", t_end=1, solver="rk4", step=0.1, output_step=0.5)
    m = b.add("c", "Constant", value=1).load()
    q.put(m.file)


def test_builder_temporary_folder_of_a_worker_process_is_removed():
    """A multiprocessing child (as Dask's worker processes are) ends without atexit."""
    ctx = multiprocessing.get_context("fork")
    q = ctx.Queue()
    p = ctx.Process(target=_child_load, args=(q,))
    p.start()
    f = q.get(timeout=60)
    p.join(60)
    assert p.exitcode == 0
    folder = builder_folder(f)
    assert not folder.exists()
    m = blocksim.Builder("here", t_end=1, solver="rk4", step=0.1, output_step=0.5).load()
    assert not pathlib.Path(m.file).is_relative_to(folder)  # this process has its own
    f = m.file
    del m
    gc.collect()
    assert not os.path.exists(f)


def test_builder_add_help_lists_every_block_type_with_its_documented_parameters():
    # help(Builder.add) comes from the block declarations: every type, each parameter with the
    # default its datasheet documents.
    import blocksim
    text = blocksim.Builder.add.__doc__
    for d in blocksim.blocks():
        assert f"  {d['type']}(" in text, d["type"]
    step = blocksim.doc("Step")
    assert [p["name"] for p in step["params"]] == ["time", "before", "after"]
    assert "  Step(time=1, before=0, after=1)" in text
    assert "  Constant(value)" in text  # required: no default shown
    # The datasheet text carries the ports declared by the block's constructor.
    assert "ports:" in step["text"] and "out" in step["text"]
