"""blocksim.Builder: a diagram built in code, saved as the XML the loader reads.

    b = blocksim.Builder("vdp", t_end=20, solver="cvode-bdf", rtol=1e-8, atol=1e-10, output_step=0.01)
    b.param("mu", 1)
    b.add("x1", "Integrator", x0=2)
    b.add("f", "Fcn", inputs=2, expr="mu*(1-u1^2)*u2-u1")
    b.connect("x1.out", "f.in1")
    b.log("x1.out", "x")
    inner = b.subsystem("amp", k=3)          # inline subsystem; or b.subsystem("k1", file="sub.xml", alpha=1)
    inner.param("k", 1).inport("u").add("g", "Gain", k="k").connect("u", "g.in").outport("y", "g.out")
    b.save("vdp.xml"); m = b.load()          # m is a blocksim.Model of the saved file

(help(blocksim.Builder) runs the same example.)

Names (the diagram's name, block and subsystem ids, param, port and attribute names) are
identifiers: letters, digits and '_', not starting with a digit. Attribute values: numbers are
written in their shortest round-trip form, sequences of numbers as "[a b c]" (rows of numbers
as "[a b; c d]"), strings as they are (expressions over the params); the XML is written by the
engine's XML library, which escapes every value. Every call returns the builder, except
subsystem(), which returns the inline subsystem's builder.

load() without a path writes the file into one temporary folder of this process; the file is
removed when the Model is no longer referenced, the folder when the process exits.
"""

from __future__ import annotations

import atexit
import builtins
import inspect
import os
import shutil
import tempfile
import threading
import typing as _t
import weakref

from . import _blocksim

if _t.TYPE_CHECKING:
    from . import Model

_SETTINGS = ("t_end", "solver", "rtol", "atol", "output_step", "max_step", "step")


def _identifier(what, name):
    if not isinstance(name, str):
        raise TypeError(f"{what}: expected an identifier (a string), got {type(name).__name__}")
    if not _blocksim.is_identifier(name):
        shown = name if len(name) <= 60 else name[:60] + "..."
        raise ValueError(f"{what} {shown!r} is not an identifier (letters, digits and '_', not "
                         f"starting with a digit)")
    return name


def _number(v):
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, int):
        return str(v)
    try:
        import numbers
        if isinstance(v, numbers.Integral):
            return str(int(v))
        if isinstance(v, numbers.Real):
            return repr(float(v))
    except TypeError:
        pass
    return None


def _text(what, v):
    """An attribute value as its text: a number, a string, numbers or rows of numbers."""
    n = _number(v)
    if n is not None:
        return n
    if isinstance(v, str):
        return v
    if hasattr(v, "tolist") and hasattr(v, "ndim"):  # numpy
        v = v.tolist()
        if not isinstance(v, list):
            return _text(what, v)
    expected = "a number, a string, a sequence of numbers or a sequence of rows of numbers"
    try:
        items = list(v)
    except TypeError:
        raise TypeError(f"{what}: expected {expected}, got {type(v).__name__}") from None
    nums = [_number(x) for x in items]
    if all(x is not None for x in nums):
        return "[" + " ".join(nums) + "]"
    rows = []
    for x in items:
        try:
            row = [_number(y) for y in x] if not isinstance(x, str) else [None]
        except TypeError:
            row = [None]
        if not row or any(y is None for y in row):
            raise TypeError(f"{what}: expected {expected}, got an element {x!r}")
        rows.append(" ".join(row))
    return "[" + "; ".join(rows) + "]"


def _attrs(tag, pairs):
    """[(name, value)] with None values left out, names checked, values as text."""
    out = []
    for k, v in pairs:
        if v is None:
            continue
        _identifier(f"attribute name of <{tag}>", k)
        out.append((k, _text(f"<{tag} {k}=...>", v)))
    return out


# --- The temporary folder of load() without a path: one per process ------------------------

_TMP_LOCK = threading.Lock()
_tmp = {"pid": None, "dir": None}


def _remove_tmp():
    # Only the process that made the folder removes it (a forked child inherits the record).
    with _TMP_LOCK:
        d, pid = _tmp["dir"], _tmp["pid"]
        if d is not None and pid == os.getpid():
            shutil.rmtree(d, ignore_errors=True)
            _tmp["dir"] = None


def _tmp_root():
    with _TMP_LOCK:
        if _tmp["dir"] is None or _tmp["pid"] != os.getpid() or not os.path.isdir(_tmp["dir"]):
            _tmp["dir"] = tempfile.mkdtemp(prefix="blocksim-builder-")
            _tmp["pid"] = os.getpid()
            try:  # multiprocessing children (Dask's worker processes) end without atexit
                import multiprocessing.util
                multiprocessing.util.Finalize(None, _remove_tmp, exitpriority=0)
            except ImportError:
                pass
        return _tmp["dir"]


atexit.register(_remove_tmp)


def _remove_file_folder(sub, pid):
    if os.getpid() == pid:  # not from a forked child that inherited the Model
        shutil.rmtree(sub, ignore_errors=True)


class Builder:
    """A diagram built in code: params, blocks, connections, logs and subsystems, written as
    the XML the loader reads (save, xml) or loaded as a Model (load).

    The settings are the diagram's run settings: t_end, solver, rtol, atol, output_step,
    max_step, step. Names are identifiers; a value is a number, an expression over the params
    (a string), a sequence of numbers (a vector) or rows of numbers (a matrix). Every call
    returns the builder, except subsystem() without a file, which returns the inline
    subsystem's builder::

        >>> b = blocksim.Builder("vdp", t_end=20, solver="cvode-bdf", rtol=1e-8, atol=1e-10,
        ...                      output_step=0.01)
        >>> b = b.param("mu", 1).add("x1", "Integrator", x0=2).add("x2", "Integrator", x0=0)
        >>> b = b.add("f", "Fcn", inputs=2, expr="mu*(1-u1^2)*u2-u1")
        >>> b = b.connect("x2.out", "x1.in").connect("x1.out", "f.in1").connect("x2.out", "f.in2")
        >>> b = b.connect("f.out", "x2.in").log("x1.out", "x")
        >>> r = b.load().run(t_end=1)
        >>> round(float(r["x"][-1]), 3)
        1.508
    """

    def __init__(self, name: str | None = None, title: str | None = None,
                 **settings: float | str) -> None:
        unknown = set(settings) - set(_SETTINGS)
        if unknown:
            raise TypeError(f"unknown run setting(s) {sorted(unknown)}; known: {', '.join(_SETTINGS)}")
        if name is not None:
            _identifier("Builder(name=...): the diagram name", name)
        if title is not None and not isinstance(title, str):
            raise TypeError(f"Builder(title=...): expected a string, got {type(title).__name__}")
        self._name = name
        self._head = [("name", name), ("title", title)] + [(k, settings.get(k)) for k in _SETTINGS]
        self._items = []   # (tag, [(attribute, text)]) or ("subsystem", child Builder), in order
        self._ids = set()
        self._tag = "diagram"
        self._head_attrs = _attrs("diagram", self._head)

    def _element(self, tag, pairs):
        self._items.append((tag, _attrs(tag, pairs)))
        return self

    def _new_id(self, id_):
        _identifier("a block or subsystem id", id_)
        if id_ in self._ids:
            raise ValueError(f"id {id_!r} is already used in this diagram")
        self._ids.add(id_)

    def param(self, name: str, value: float | str | _t.Sequence, unit: str | None = None) -> Builder:
        """<param name=... value=...>: an expression over the params before it::

            >>> print(blocksim.Builder("d").param("k", 2, unit="N/m").param("k2", "2*k").xml())
            <?xml version="1.0"?>
            <diagram name="d">
              <param name="k" value="2" unit="N/m" />
              <param name="k2" value="2*k" />
            </diagram>
            <BLANKLINE>
        """
        _identifier("a param name", name)
        return self._element("param", [("name", name), ("value", value), ("unit", unit)])

    def add(self, id: str, type: str | builtins.type, **attrs: float | str | _t.Sequence) -> Builder:
        """<block id=... type=... attrs...>; the types and their parameters are listed below.
        A subclass of blocksim.PythonBlock as `type` writes type="python"
        class="module:Class" and each of the class's parameters (its default unless given)::

            >>> b = blocksim.Builder("d").add("g", "Gain", k=[1, 2]).add("m", "Gain", k=[[1, 0], [0, 1]])
            >>> print(b.xml().splitlines()[2])
              <block id="g" type="Gain" k="[1 2]" />
        """
        self._new_id(id)
        if isinstance(type, builtins.type):
            from ._pyblock import PythonBlock, spec_of
            if issubclass(type, PythonBlock):
                if "class" in attrs:
                    raise TypeError("Builder.add: a PythonBlock class is named by `type`; "
                                    "drop class=...")
                # Every parameter is written (its default when not given), so that each is
                # settable by its path (Model.set("id.name", ...)) like a written attribute.
                params = type.parameters if isinstance(type.parameters, dict) else {}
                pairs = [(k, attrs.get(k, v)) for k, v in params.items()
                         if k in attrs or (isinstance(k, str) and k not in ("id", "type", "class"))]
                pairs += [(k, v) for k, v in attrs.items() if k not in params]
                return self._element("block", [("id", id), ("type", "python"),
                                               ("class", spec_of(type))] + pairs)
        if not isinstance(type, str):
            raise TypeError(f"Builder.add(type=...): expected a block type name, got {type.__class__.__name__}")
        return self._element("block", [("id", id), ("type", type)] + list(attrs.items()))

    def connect(self, src: str, dst: str) -> Builder:
        """<connect from="blk.port" to="blk.port">::

            >>> b = blocksim.Builder("d").add("c", "Constant", value=1).add("g", "Gain", k=2)
            >>> print(b.connect("c.out", "g.in").xml().splitlines()[4])
              <connect from="c.out" to="g.in" />
        """
        for what, a in (("src", src), ("dst", dst)):
            if not isinstance(a, str):
                raise TypeError(f"Builder.connect({what}=...): expected an address 'block.port', got {a.__class__.__name__}")
        return self._element("connect", [("from", src), ("to", dst)])

    def log(self, signal: str, name: str | None = None) -> Builder:
        """<log signal="blk.port" name=...>: a logged column (named after the signal when
        no name is given)::

            >>> b = blocksim.Builder("d", t_end=1, solver="rk4", step=0.1, output_step=0.1)
            >>> b = b.add("c", "Constant", value=3).log("c.out", "y")
            >>> b.load().run()["y"][-1]
            3.0
        """
        if not isinstance(signal, str):
            raise TypeError(f"Builder.log(signal=...): expected an address 'block.port', got {signal.__class__.__name__}")
        if name is not None and not isinstance(name, str):
            raise TypeError(f"Builder.log(name=...): expected a column name, got {name.__class__.__name__}")
        return self._element("log", [("signal", signal), ("name", name)])

    def inport(self, name: str) -> Builder:
        """<inport name=...>: an input of an inline subsystem, read as the address "name"::

            >>> b = blocksim.Builder("d")
            >>> sub = b.subsystem("amp").inport("u").add("g", "Gain", k=3).connect("u", "g.in")
            >>> print(sub.xml().splitlines()[1])
            <subsystem id="amp">
        """
        _identifier("an inport name", name)
        return self._element("inport", [("name", name)])

    def outport(self, name: str, src: str) -> Builder:
        """<outport name=... from="blk.port">: an output of an inline subsystem::

            >>> b = blocksim.Builder("d", t_end=1, solver="rk4", step=0.1, output_step=0.1)
            >>> amp = b.add("c", "Constant", value=2).subsystem("amp", k=3)
            >>> amp = amp.param("k", 1).inport("u").add("g", "Gain", k="k").connect("u", "g.in")
            >>> amp = amp.outport("y", "g.out")
            >>> b.connect("c.out", "amp.u").log("amp.y", "y").load().run()["y"][-1]
            6.0
        """
        _identifier("an outport name", name)
        if not isinstance(src, str):
            raise TypeError(f"Builder.outport(src=...): expected an address 'block.port', got {src.__class__.__name__}")
        return self._element("outport", [("name", name), ("from", src)])

    def subsystem(self, id: str, file: str | os.PathLike | None = None,
                  **attrs: float | str | _t.Sequence) -> Builder:
        """A subsystem instance: from `file` (returns this builder) or inline (returns its
        builder); attrs set the subsystem's params::

            >>> b = blocksim.Builder("d").subsystem("k1", file="sub.xml", alpha=1)
            >>> print(b.xml().splitlines()[2])
              <subsystem id="k1" file="sub.xml" alpha="1" />
        """
        self._new_id(id)
        if file is not None:
            if not isinstance(file, (str, os.PathLike)):
                raise TypeError(f"Builder.subsystem(file=...): expected a path, got {file.__class__.__name__}")
            return self._element("subsystem", [("id", id), ("file", os.fspath(file))] + list(attrs.items()))
        child = Builder()
        child._head_attrs = _attrs("subsystem", [("id", id)] + list(attrs.items()))
        child._tag = "subsystem"
        self._items.append(("subsystem", child))
        return child

    def _node(self):
        children = [p._node() if isinstance(p, Builder) else (tag, p, []) for tag, p in self._items]
        return (self._tag, self._head_attrs, children)

    def xml(self) -> str:
        """The diagram as XML text::

            >>> print(blocksim.Builder("d", t_end=2).add("c", "Constant", value=1).xml())
            <?xml version="1.0"?>
            <diagram name="d" t_end="2">
              <block id="c" type="Constant" value="1" />
            </diagram>
            <BLANKLINE>
        """
        return _blocksim._write_diagram(self._node())

    def save(self, path: str | os.PathLike) -> str:
        """Write the XML to `path` (atomically: a temporary file renamed); returns the path::

            >>> blocksim.Builder("d", t_end=1).add("c", "Constant", value=1).save("d.xml")
            'd.xml'
            >>> blocksim.load("d.xml").name
            'd'
        """
        if not isinstance(path, (str, os.PathLike)):
            raise TypeError(f"Builder.save(path=...): expected a path, got {type(path).__name__}")
        path = os.fspath(path)
        text = self.xml()
        d = os.path.dirname(os.path.abspath(path))
        fd, tmp = tempfile.mkstemp(dir=d, prefix=".builder-", suffix=".part")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(text)
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
        return path

    def load(self, path: str | os.PathLike | None = None,
             include_path: str | os.PathLike | _t.Sequence[str | os.PathLike] | None = None,
             plugins: str | os.PathLike | _t.Sequence[str | os.PathLike] | None = None) -> Model:
        """Save (to `path`, or a file in this process's temporary folder) and load it as a
        blocksim.Model. The temporary file lives as long as the Model (a set() may read it again).
        include_path and plugins as in blocksim.load::

            >>> m = blocksim.Builder("d", t_end=1).add("c", "Constant", value=1).load()
            >>> m.name, m.params["c.value"]
            ('d', 1.0)
        """
        from . import load
        if path is not None:
            return load(self.save(path), include_path=include_path, plugins=plugins)
        sub = tempfile.mkdtemp(dir=_tmp_root())
        try:
            m = load(self.save(os.path.join(sub, (self._name or "diagram") + ".xml")),
                     include_path=include_path, plugins=plugins)
        except BaseException:
            shutil.rmtree(sub, ignore_errors=True)
            raise
        weakref.finalize(m, _remove_file_folder, sub, os.getpid())
        return m


def _add_help():
    """Builder.add's help: every block type with its parameters and defaults, from the blocks'
    declarations (the datasheets `blocksim blocks TYPE` prints; blocksim.doc(TYPE) here)."""
    lines = [inspect.cleandoc(Builder.add.__doc__), "",
             "Block types (blocksim.doc(TYPE) gives the datasheet: ports, units, equation):", ""]
    for d in _blocksim.blocks():
        params = ", ".join(p["name"] + ("=" + p["default"] if p["default"] else "")
                           for p in d["params"])
        lines.append(f"  {d['type']}({params})")
        lines.append(f"      {d['summary']}")
    return "\n".join(lines) + "\n"


Builder.add.__doc__ = _add_help()
