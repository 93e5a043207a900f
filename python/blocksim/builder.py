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

Attribute values: numbers are written in their shortest round-trip form, sequences of numbers
as "[a b c]", strings as they are (expressions over the params). Every call returns the
builder, except subsystem(), which returns the inline subsystem's builder.
"""

import os
import tempfile
from xml.sax.saxutils import quoteattr

_SETTINGS = ("t_end", "solver", "rtol", "atol", "output_step", "max_step", "step")


def _text(v):
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, (int, float)):
        return repr(float(v)) if isinstance(v, float) else str(v)
    if isinstance(v, str):
        return v
    try:
        return "[" + " ".join(_text(x) for x in v) + "]"
    except TypeError:
        raise TypeError(f"an attribute value is a number, a string or a sequence of numbers, got {type(v).__name__}")


def _attrs(pairs):
    return "".join(f" {k}={quoteattr(_text(v))}" for k, v in pairs if v is not None)


class Builder:
    def __init__(self, name=None, title=None, **settings):
        unknown = set(settings) - set(_SETTINGS)
        if unknown:
            raise TypeError(f"unknown run setting(s) {sorted(unknown)}; known: {', '.join(_SETTINGS)}")
        self._head = [("name", name), ("title", title)] + [(k, settings.get(k)) for k in _SETTINGS]
        self._items = []   # (kind, payload) in the order written
        self._ids = set()
        self._tag = "diagram"

    def _element(self, kind, payload):
        self._items.append((kind, payload))
        return self

    def _new_id(self, id_):
        if not id_ or "." in id_:
            raise ValueError(f"a block or subsystem id is a non-empty name without '.', got {id_!r}")
        if id_ in self._ids:
            raise ValueError(f"id {id_!r} is already used in this diagram")
        self._ids.add(id_)

    def param(self, name, value, unit=None):
        """<param name=... value=...>: an expression over the params before it."""
        return self._element("raw", f"<param{_attrs([('name', name), ('value', value), ('unit', unit)])}/>")

    def add(self, id, type, **attrs):
        """<block id=... type=... attrs...>."""
        self._new_id(id)
        return self._element("raw", f"<block{_attrs([('id', id), ('type', type)] + list(attrs.items()))}/>")

    def connect(self, src, dst):
        """<connect from="blk.port" to="blk.port">."""
        return self._element("raw", f"<connect{_attrs([('from', src), ('to', dst)])}/>")

    def log(self, signal, name=None):
        """<log signal="blk.port" name=...>: a logged column."""
        return self._element("raw", f"<log{_attrs([('signal', signal), ('name', name)])}/>")

    def inport(self, name):
        return self._element("raw", f"<inport{_attrs([('name', name)])}/>")

    def outport(self, name, src):
        return self._element("raw", f"<outport{_attrs([('name', name), ('from', src)])}/>")

    def subsystem(self, id, file=None, **attrs):
        """A subsystem instance: from `file` (returns this builder) or inline (returns its builder)."""
        self._new_id(id)
        if file is not None:
            return self._element("raw", f"<subsystem{_attrs([('id', id), ('file', os.fspath(file))] + list(attrs.items()))}/>")
        child = Builder()
        child._head = [("id", id)] + list(attrs.items())
        child._tag = "subsystem"
        self._items.append(("child", child))
        return child

    def _lines(self, indent):
        pad = "  " * indent
        out = [f"{pad}<{self._tag}{_attrs(self._head)}>"]
        for kind, p in self._items:
            out.extend(p._lines(indent + 1) if kind == "child" else [f"{pad}  {p}"])
        out.append(f"{pad}</{self._tag}>")
        return out

    def xml(self):
        """The diagram as XML text."""
        return '<?xml version="1.0"?>\n' + "\n".join(self._lines(0)) + "\n"

    def save(self, path):
        """Write the XML to `path` (atomically: a temporary file renamed)."""
        path = os.fspath(path)
        d = os.path.dirname(os.path.abspath(path))
        fd, tmp = tempfile.mkstemp(dir=d, prefix=".builder-", suffix=".part")
        try:
            with os.fdopen(fd, "w") as f:
                f.write(self.xml())
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
        return path

    def load(self, path=None):
        """Save (to `path`, or a temporary file) and load it as a blocksim.Model."""
        from . import load
        if path is not None:
            return load(self.save(path))
        d = tempfile.mkdtemp(prefix="blocksim-builder-")
        p = os.path.join(d, (dict(self._head).get("name") or "diagram") + ".xml")
        return load(self.save(p))
