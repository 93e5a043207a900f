#!/usr/bin/env python3
"""Write docs/python.md, the reference of the Python API, from the blocksim package itself.

    PYTHONPATH=build/python python3 python/tools/gen_api_docs.py [OUTPUT]   (default docs/python.md)

The public API is every name of ``blocksim.__all__`` and every other name the package exports
that is a function or class defined in blocksim (so a new public function is documented even
before it is added to ``__all__``); for each class, the methods and properties it defines
(names without a leading underscore, and the container protocol: ``__getitem__``,
``__setitem__``, ``__contains__``, ``__iter__``, ``__len__``). Each gets its signature, with
the types of its annotations (or of the pybind11 signature line of a compiled function), and
its docstring, whose ``>>>`` examples become ``pycon`` blocks.

python/tests/test_docstrings.py uses public_api() to run every example and render() to check
that docs/python.md is current (BLOCKSIM_UPDATE_DOCS=1 rewrites it).
"""

import dataclasses
import inspect
import pathlib
import re
import sys

# The container protocol is part of a class's API (r["l"], "mu" in m.params).
PROTOCOL = ("__getitem__", "__setitem__", "__contains__", "__iter__", "__len__", "__call__")

# Names that are values, not functions or classes: no docstring of their own.
DATA_DOCS = {
    "__version__": "The version of blocksim (the project version, as `blocksim --version` "
                   "prints it).",
}

# Builder.add's help lists every block type; the reference links the block table instead.
BLOCK_LIST_START = "Block types (blocksim.doc(TYPE)"

# The package's own aliases in annotations, as the names a user knows.
ALIASES = ((r"\b_os\.", "os."), (r"\b_np\.", "numpy."), (r"\b_t\.", ""), (r"\btyping\.", ""),
           (r"\bbuiltins\.", ""), (r"\bNoneType\b", "None"))

HEAD = """# Python API

The `blocksim` package: load a diagram, set its parameters by dotted path, run it and read its
log as numpy arrays, sweep parameters, linearize, trim, build diagrams in code and write blocks
in Python. This page is generated from the package's docstrings and type annotations by
`python/tools/gen_api_docs.py`; `python/tests/test_docstrings.py` runs every example on it and
checks that the page is current (`BLOCKSIM_UPDATE_DOCS=1` rewrites it). `help(blocksim)` and
`help(blocksim.NAME)` show the same text.

The examples assume `import blocksim` (and `import numpy as np` where they use `np`) and run
in the folder that holds the thesis diagrams (`diagrams/` in the source tree), so that paths
such as `cobot/exp_7_3_line.xml` and `demo/van_der_pol.xml` are found; the files they write
go to the current directory.
"""


@dataclasses.dataclass
class Entry:
    name: str         # "load", "Model", "Model.run", "Model.file"
    obj: object
    kind: str         # module, function, class, exception, method, property, data
    doc: str          # the cleaned docstring ("" when there is none)
    signature: str    # "load(path: str | os.PathLike, ...) -> Model", "class Model", ...
    annotated: bool   # every parameter and the result have a type


def _clean(text):
    for pattern, repl in ALIASES:
        text = re.sub(pattern, repl, text)
    return text


def _annotation(a):
    if isinstance(a, str):
        return _clean(a)
    return _clean(inspect.formatannotation(a))


def _format(sig, drop_first):
    """(text of a signature, whether every parameter and the result are annotated)."""
    params = list(sig.parameters.values())
    if drop_first and params:
        params = params[1:]
    parts, annotated, star = [], True, False
    for p in params:
        if p.kind == p.KEYWORD_ONLY and not star:
            parts.append("*")
            star = True
        text = p.name
        if p.kind == p.VAR_POSITIONAL:
            text, star = "*" + text, True
        elif p.kind == p.VAR_KEYWORD:
            text = "**" + text
        if p.annotation is not p.empty:
            text += ": " + _annotation(p.annotation)
        else:
            annotated = False
        if p.default is not p.empty:
            text += (" = " if p.annotation is not p.empty else "=") + repr(p.default)
        parts.append(text)
    out = "(" + ", ".join(parts) + ")"
    if sig.return_annotation is not sig.empty:
        out += " -> " + _annotation(sig.return_annotation)
    else:
        annotated = False
    return out, annotated


def _doc(obj):
    doc = inspect.cleandoc(obj.__doc__) if isinstance(getattr(obj, "__doc__", None), str) else ""
    return doc


def _callable_entry(name, func, kind, drop_first):
    """A function or method: its signature from inspect, or from the first line of a pybind11
    docstring ("name(x: float) -> str")."""
    doc = _doc(func)
    try:
        sig, annotated = _format(inspect.signature(func), drop_first)
    except (TypeError, ValueError):
        first, _, rest = doc.partition("\n")
        short = name.rsplit(".", 1)[-1]
        m = re.match(re.escape(short) + r"(\(.*\).*)$", first.strip())
        if not m:
            return Entry(name, func, kind, doc, name + "(...)", False)
        text = m.group(1)
        if drop_first:
            text = re.sub(r"^\(self(: [^,)]*)?(, )?", "(", text)
        # Typed when it has a result type, every parameter a type and a name (py::arg;
        # pybind11 calls an unnamed one arg0).
        typed = "->" in text and not re.search(r"[(,] *\w+ *[,)=]|\barg\d+:", text)
        return Entry(name, func, kind, inspect.cleandoc(rest), name + _clean(text), typed)
    return Entry(name, func, kind, doc, name + sig, annotated)


def _constructor(cls):
    """The constructor's signature when users call it: every parameter annotated (a class the
    package makes for the user, such as Model or Result, has an unannotated __init__)."""
    init = cls.__dict__.get("__init__")
    if init is None or not inspect.isfunction(init):
        return None
    sig = inspect.signature(init)
    text, annotated = _format(sig.replace(return_annotation=None), True)
    if len(sig.parameters) > 1 and not annotated:
        return None
    return text.rsplit(" -> ", 1)[0]


def _members(cls, qual):
    out = []
    for name, attr in cls.__dict__.items():
        if name.startswith("_") and name not in PROTOCOL:
            continue
        full = f"{qual}.{name}"
        if isinstance(attr, property):
            fget = attr.fget
            ret = inspect.signature(fget).return_annotation if fget else inspect.Signature.empty
            typed = ret is not inspect.Signature.empty
            sig = full + (": " + _annotation(ret) if typed else "")
            out.append(Entry(full, attr, "property", _doc(attr), sig, typed))
        elif isinstance(attr, (classmethod, staticmethod)):
            out.append(_callable_entry(full, attr.__func__, "method",
                                       isinstance(attr, classmethod)))
        elif inspect.isfunction(attr) or inspect.isbuiltin(attr) or inspect.ismethoddescriptor(attr):
            out.append(_callable_entry(full, attr, "method", True))
    return out


def public_names(pkg):
    """__all__, then the other functions and classes the package defines and exports."""
    names = list(getattr(pkg, "__all__", []))
    extra = []
    for name, obj in vars(pkg).items():
        if name.startswith("_") or name in names:
            continue
        if (inspect.isclass(obj) or inspect.isfunction(obj) or inspect.isbuiltin(obj)) and \
                (getattr(obj, "__module__", "") or "").split(".")[0] == pkg.__name__:
            extra.append(name)
    return names + sorted(extra)


def public_api(pkg):
    """Every documented name, in the order of the page: the module, functions, classes with
    their members, exceptions, values."""
    groups = {"function": [], "class": [], "exception": [], "data": []}
    for name in public_names(pkg):
        obj = getattr(pkg, name)
        if inspect.isclass(obj) and issubclass(obj, BaseException):
            base = obj.__bases__[0].__name__
            groups["exception"].append(
                Entry(name, obj, "exception", _doc(obj), f"class {name}({base})", True))
        elif inspect.isclass(obj):
            ctor = _constructor(obj)
            groups["class"].append(Entry(name, obj, "class", _doc(obj),
                                         f"class {name}" + (ctor or ""), True))
            groups["class"] += _members(obj, name)
        elif callable(obj):
            groups["function"].append(_callable_entry(name, obj, "function", False))
        else:
            groups["data"].append(Entry(name, obj, "data", DATA_DOCS.get(name, ""),
                                        f"{name}: {type(obj).__name__}", True))
    head = Entry(pkg.__name__, pkg, "module", _doc(pkg), f"import {pkg.__name__}", True)
    return [head] + groups["function"] + groups["class"] + groups["exception"] + groups["data"]


# --- Markdown ---------------------------------------------------------------------------

def _prose(lines):
    text = " ".join(line.strip() for line in lines)
    if text.endswith("::"):
        text = text[:-1]
    out = []
    for i, part in enumerate(re.split(r"(``.+?``|`[^`]+`)", text)):
        if i % 2:
            out.append("`" + part.strip("`") + "`")
        else:
            out.append(part.replace("&", "&amp;").replace("<", "&lt;").replace("*", r"\*"))
    return "".join(out)


def _fence(lang, lines):
    body = inspect.cleandoc("\n".join(lines))
    if lang == "text" and body.endswith("::"):
        body = body[:-1]
    return f"```{lang}\n{body}\n```"


def markdown(doc):
    """A docstring as Markdown: paragraphs as prose; indented lines and tables (columns apart
    by runs of spaces) as text blocks; >>> examples as pycon blocks."""
    if BLOCK_LIST_START in doc:
        doc = doc[:doc.index(BLOCK_LIST_START)].rstrip() + \
            "\n\nThe block types and their parameters: [blocks.md](blocks.md)."
    paragraphs, cur = [], []
    for line in doc.splitlines():
        if line.strip():
            cur.append(line)
        elif cur:
            paragraphs.append(cur)
            cur = []
    if cur:
        paragraphs.append(cur)
    out = []
    for para in paragraphs:
        if para[0].lstrip().startswith(">>>"):
            out.append(_fence("pycon", para))
            continue
        lead = []  # the prose before the first line of a table or an indented block
        for line in para:
            if line[:1].isspace() or re.search(r"\S {2,}\S", line):
                break
            lead.append(line)
        if lead:
            out.append(_prose(lead))
        if len(lead) < len(para):
            out.append(_fence("text", para[len(lead):]))
    return "\n\n".join(out)


WIDTH = 88  # a longer signature is written one parameter a line


def wrap(signature):
    """A signature longer than WIDTH with one parameter a line (split at the top-level commas
    of its outermost parentheses)."""
    open_ = signature.find("(")
    if len(signature) <= WIDTH or open_ < 0:
        return signature
    depth, parts, start = 0, [], open_ + 1
    for i in range(open_, len(signature)):
        c = signature[i]
        if c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
            if depth == 0:
                parts.append(signature[start:i].strip())
                close = i
                break
        elif c == "," and depth == 1:
            parts.append(signature[start:i].strip())
            start = i + 1
    else:
        return signature
    lines = [signature[:open_ + 1]] + [f"    {p}," for p in parts if p] + [signature[close:]]
    return "\n".join(lines)


def _slug(heading):
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def render(pkg):
    """docs/python.md for the package `pkg`."""
    entries = public_api(pkg)
    titles = {"function": "Functions", "class": "Classes", "exception": "Exceptions",
              "data": "Values"}
    body, index, section = [], [], None
    for e in entries:
        if e.kind == "module":
            body.append(f"## The module\n\n```python\n{e.signature}\n```\n\n{markdown(e.doc)}")
            continue
        top = {"method": "class", "property": "class"}.get(e.kind, e.kind)
        if top != section:
            section = top
            body.append(f"## {titles[top]}")
            index.append(f"\n- **{titles[top]}:** ")
        if e.kind in ("method", "property"):
            heading = f"#### `{e.name}`"  # in backticks: __getitem__ is not bold
        else:
            heading = f"### {'class ' if e.kind in ('class', 'exception') else ''}`blocksim.{e.name}`"
            index.append(f"[`{e.name}`](#{_slug(heading.lstrip('#'))}) ")
        text = markdown(e.doc) if e.doc else ""
        body.append(f"{heading}\n\n```python\n{wrap(e.signature)}\n```" + (f"\n\n{text}" if text else ""))
    contents = "".join(index).strip().replace(") \n", ")\n").replace(") [", "), [")
    contents = "\n".join(line.rstrip() for line in contents.splitlines())
    return HEAD + "\n" + contents + "\n\n" + "\n\n".join(body) + "\n"


def main(argv):
    out = pathlib.Path(argv[1] if len(argv) > 1 else
                       pathlib.Path(__file__).resolve().parents[2] / "docs" / "python.md")
    import blocksim
    out.write_text(render(blocksim), encoding="utf-8")
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv)
