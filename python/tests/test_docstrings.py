"""The docstrings of the public API: every example runs, every public name has one and a type,
and docs/python.md is what python/tools/gen_api_docs.py makes of them.

The public names are those gen_api_docs.public_api() walks (blocksim.__all__ and the other
functions and classes the package exports, with their methods and properties), so a name added
to the package is checked without changing this file. Each docstring's examples run as a
doctest (ELLIPSIS, NORMALIZE_WHITESPACE) with `blocksim` and `np` defined, in a temporary
directory that holds the repository's diagram folders (cobot/, demo/, arm/), as the examples
say: from the folder of the thesis diagrams.

After changing a docstring: BLOCKSIM_UPDATE_DOCS=1 python3 -m pytest python/tests/test_docstrings.py
"""

import doctest
import importlib.util
import inspect
import os
import pathlib

import numpy as np
import pytest

import blocksim

SOURCE = pathlib.Path(os.environ.get("BLOCKSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def _generator():
    spec = importlib.util.spec_from_file_location("gen_api_docs", SOURCE / "python" / "tools" / "gen_api_docs.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


GEN = _generator()
ENTRIES = GEN.public_api(blocksim)
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def _examples(entry):
    return doctest.DocTestParser().get_examples(entry.doc)


@pytest.fixture
def diagrams_cwd(tmp_path, monkeypatch):
    for d in sorted((SOURCE / "diagrams").iterdir()):
        if d.is_dir():
            (tmp_path / d.name).symlink_to(d, target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def run_examples(name, doc):
    """(failures, tries, the runner's report) of the examples in `doc`."""
    globs = {"blocksim": blocksim, "np": np, "__name__": "__main__"}
    test = doctest.DocTestParser().get_doctest(doc, globs, name, f"<docstring of {name}>", 0)
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    report = []
    runner.run(test, out=report.append, clear_globs=True)
    return runner.failures, runner.tries, "".join(report)


@pytest.mark.parametrize("entry", [e for e in ENTRIES if e.kind != "data"], ids=lambda e: e.name)
def test_the_examples_of_a_docstring_run(entry, diagrams_cwd):
    failures, tries, report = run_examples(entry.name, entry.doc)
    assert failures == 0, f"an example of {entry.name}'s docstring fails:\n{report}"


def test_every_public_name_has_an_example():
    missing = [e.name for e in ENTRIES if e.kind != "data" and not _examples(e)]
    assert not missing, f"public names whose docstring has no >>> example: {missing}"


def test_every_public_value_is_described():
    bare = [e.name for e in ENTRIES if e.kind == "data" and not e.doc]
    assert not bare, f"public values without a description (gen_api_docs.DATA_DOCS): {bare}"


def test_every_public_signature_has_types():
    untyped = [e.signature for e in ENTRIES if not e.annotated]
    assert not untyped, "public functions, methods and properties without types:\n" + "\n".join(untyped)


def test_the_walk_covers_all_and_the_other_exports():
    names = {e.name for e in ENTRIES}
    assert set(blocksim.__all__) <= names
    assert {"LinearModel", "LinearModel.poles", "Model.run", "Result.__getitem__", "Result.t"} <= names
    assert not any(e.name.startswith("_") and e.kind != "data" for e in ENTRIES)
    # A package's own function or class is public without being in __all__; what it
    # imports from elsewhere and its private names are not.
    import types
    pkg = types.ModuleType("fakepkg")
    exec("import os\nfrom os.path import join\n__all__ = ['a']\n"
         "def a(): pass\ndef b(): pass\nclass C: pass\ndef _d(): pass\n", pkg.__dict__)
    assert GEN.public_names(pkg) == ["a", "C", "b"]


def test_a_broken_example_fails(diagrams_cwd):
    # The check above can fail: an example whose output is wrong, and one that raises.
    doc = blocksim.Metric.__doc__.replace("780", "781")
    assert doc != blocksim.Metric.__doc__
    failures, tries, report = run_examples("Metric", inspect.cleandoc(doc))
    assert failures == 1 and "781" in report
    failures, _, report = run_examples("x", ">>> blocksim.load('no/such.xml').name\n'x'\n")
    assert failures == 1 and "DiagramError" in report


def test_the_module_example_reads_a_logged_column():
    # exp_7_3_line logs the size as "l" (there is no "l1").
    assert 'r["l"]' in blocksim.__doc__ and 'r["l1"]' not in blocksim.__doc__


def test_docs_python_md_is_generated_from_the_docstrings():
    path = SOURCE / "docs" / "python.md"
    expected = GEN.render(blocksim)
    if os.environ.get("BLOCKSIM_UPDATE_DOCS") == "1":
        path.write_text(expected, encoding="utf-8")
    assert path.exists(), f"{path} is missing: BLOCKSIM_UPDATE_DOCS=1 writes it"
    assert path.read_text(encoding="utf-8") == expected, (
        "docs/python.md is stale: regenerate it with BLOCKSIM_UPDATE_DOCS=1 "
        "python3 -m pytest python/tests/test_docstrings.py")


def test_the_reference_has_each_signature_and_example():
    text = GEN.render(blocksim)
    for e in ENTRIES:
        if e.kind != "module":
            assert e.signature.split("(")[0] in text, e.name
    assert '>>> m = blocksim.load("cobot/exp_7_3_line.xml")' in text
    # Builder.add's list of block types is replaced by a link to the block table.
    assert "[blocks.md](blocks.md)" in text and "  Integrator(" not in text
