"""Blocks written in Python: the base class blocksim.PythonBlock and the reading of a class's
declaration for the engine's block of type "python" (python/python_block.cpp).

    class Friction(blocksim.PythonBlock):
        '''Coulomb + viscous friction, f = Fc tanh(v / v0) + b v.'''
        input_ports = {"v": 1}
        output_ports = {"f": 1}
        parameters = {"Fc": 1.0, "b": 0.1, "v0": 1e-3}

        def outputs(self, t, x, u, p):
            v = u["v"][0]
            return {"f": p["Fc"] * math.tanh(v / p["v0"]) + p["b"] * v}

The class is named in a diagram as <block type="python" class="module:Class" Fc="2"/> and by
Builder.add("fr", Friction, Fc=2). Each run's values (states, inputs) go through the engine;
the instance, made once when the diagram is loaded, is shared by every run of the model (on
any thread), so it holds nothing that changes.
"""

import importlib
import numbers
import threading

import numpy as _np

__all__ = ["PythonBlock"]


class PythonBlock:
    """Base class of a block written in Python (see docs/adding-a-block.md, "Blocks in Python").

    Class attributes (all optional):
      input_ports        {name: size}: size an int n (an n-vector), "RxC" or (R, C) (a matrix)
      output_ports       {name: size}
      parameters         {name: default}: a number, a sequence of numbers (a vector), rows of
                         numbers (a matrix) or a string; a block attribute of that name
                         overrides the default (an expression over the diagram's params)
      continuous_states  number of continuous states (derivatives() gives their rates)
      discrete_states    number of discrete states (update() gives their next value)
      initial_state      the initial state: a parameter name or a value (a number is
                         broadcast); default 0
      feedthrough        the input names outputs() reads at the same instant; default: all
      sample_time        period of update(): a number, (period, offset) or a parameter name;
                         required with discrete states
      zero_crossing_count  number of functions zero_crossings() returns; default 1 when the
                         class defines zero_crossings

    Methods, each called with t (float), x (the state: the continuous states, then the
    discrete ones), u ({input name: numpy array}) and p ({name: value}, read-only); arrays
    handed to the methods are read-only and valid during the call only:
      outputs(t, x, u, p)         {output name: value}; required when the block has outputs
      derivatives(t, x, u, p)     dx/dt of the continuous states
      update(t, x, u, p)          the discrete states after a sample hit
      zero_crossings(t, x, u, p)  functions whose sign changes are events located in time
      on_zero_crossing(t, x, u, p, fired)  at such an event (fired: the direction, +1, -1
                         or 0, of each function): a new state, or None to keep it

    A first-order lag y' = (u - y) / tau, run from Python::

        >>> class Lag(blocksim.PythonBlock):
        ...     '''A first-order lag.'''
        ...     input_ports = {"u": 1}
        ...     output_ports = {"y": 1}
        ...     parameters = {"tau": 0.5}
        ...     continuous_states = 1
        ...     feedthrough = []
        ...     def outputs(self, t, x, u, p):
        ...         return {"y": x[0]}
        ...     def derivatives(self, t, x, u, p):
        ...         return [(u["u"][0] - x[0]) / p["tau"]]
        >>> b = blocksim.Builder("lag", t_end=1, solver="rk4", step=1e-3, output_step=0.01)
        >>> b = b.add("one", "Constant", value=1).add("lag", Lag, tau=0.25)
        >>> b = b.connect("one.out", "lag.u").log("lag.y", "y")
        >>> round(float(b.load().run()["y"][-1]), 4)     # 1 - exp(-1 / 0.25)
        0.9817
        >>> blocksim.doc(Lag)["inputs"], blocksim.doc(Lag)["params"]
        ({'u': '1'}, [{'name': 'tau', 'type': 'double', 'default': 0.5}])
    """

    input_ports = {}
    output_ports = {}
    parameters = {}
    continuous_states = 0
    discrete_states = 0
    initial_state = 0.0
    feedthrough = None
    sample_time = None


class ExampleGain(PythonBlock):
    """y = k u (the example instance of the "python" block type's datasheet)."""
    input_ports = {"u": 1}
    output_ports = {"y": 1}
    parameters = {"k": 1.0}

    def outputs(self, t, x, u, p):
        return {"y": p["k"] * u["u"][0]}


# --- Finding a class by "module:qualname" ---------------------------------------------------

_LOCK = threading.Lock()
_SEEN = {}  # "module:qualname" -> the class Builder.add was given (classes defined in functions)


def spec_of(cls):
    """The "module:qualname" that names `cls` in a diagram; remembered in this process so that
    a class defined in a function or in __main__ is found again when the diagram loads."""
    if not (isinstance(cls, type) and issubclass(cls, PythonBlock)):
        raise TypeError(f"expected a subclass of blocksim.PythonBlock, got {cls!r}")
    spec = f"{cls.__module__}:{cls.__qualname__}"
    with _LOCK:
        _SEEN[spec] = cls
    return spec


def _resolve(spec):
    module, sep, qualname = spec.partition(":")
    if not sep or not module or not qualname:
        raise ValueError(f"expected 'module:Class', got '{spec}'")
    with _LOCK:
        cls = _SEEN.get(spec)
    if cls is None:
        if "<locals>" in qualname:
            raise ValueError(f"class '{spec}' is defined in a function: it can be named only in "
                             f"the process that gave it to Builder.add")
        try:
            obj = importlib.import_module(module)
        except Exception as e:
            raise ValueError(f"cannot import module '{module}': {type(e).__name__}: {e}") from None
        for part in qualname.split("."):
            nxt = getattr(obj, part, None)
            if nxt is None:
                near = [n for n in dir(obj) if not n.startswith("_")
                        and isinstance(getattr(obj, n, None), type)
                        and issubclass(getattr(obj, n), PythonBlock)]
                hint = f" (its PythonBlock classes: {', '.join(near)})" if near else ""
                raise ValueError(f"module '{module}' has no '{qualname}'{hint}")
            obj = nxt
        cls = obj
    if not (isinstance(cls, type) and issubclass(cls, PythonBlock)):
        raise ValueError(f"'{spec}' is not a subclass of blocksim.PythonBlock")
    return cls


# --- The declaration, checked ---------------------------------------------------------------

def _is_number(v):
    return isinstance(v, numbers.Real)  # bool too: True is 1


def _shape(where, size):
    """A port size as (rows, cols)."""
    if isinstance(size, bool):
        raise ValueError(f"{where}: expected a size (n, 'RxC' or (R, C)), got {size!r}")
    if isinstance(size, numbers.Integral):
        n = int(size)
        if n < 1:
            raise ValueError(f"{where}: expected a size >= 1, got {n}")
        return n, 1
    if isinstance(size, str):
        r, x, c = size.lower().partition("x")
        if x and r.strip().isdigit() and c.strip().isdigit():
            size = (int(r), int(c))
    if isinstance(size, tuple) and len(size) == 2 and all(
            isinstance(k, numbers.Integral) and not isinstance(k, bool) for k in size):
        r, c = int(size[0]), int(size[1])
        if r < 1 or c < 1:
            raise ValueError(f"{where}: expected rows and columns >= 1, got {size!r}")
        return r, c
    raise ValueError(f"{where}: expected a size (n, 'RxC' or (R, C)), got {size!r}")


def _ports(cls, attr):
    ports = getattr(cls, attr)
    if not isinstance(ports, dict):
        raise ValueError(f"{attr}: expected a dict {{name: size}}, got {type(ports).__name__}")
    out = []
    for name, size in ports.items():
        if not isinstance(name, str) or not name.isidentifier():
            raise ValueError(f"{attr}: port name {name!r} is not an identifier")
        out.append((name,) + _shape(f"{attr}['{name}']", size))
    return out


def _count(cls, attr):
    n = getattr(cls, attr)
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 0:
        raise ValueError(f"{attr}: expected a count >= 0, got {n!r}")
    return int(n)


def _param(name, default):
    """(name, kind, default) with kind "double", "vector", "matrix" or "string"."""
    if isinstance(default, str):
        return name, "string", default
    if _is_number(default):
        return name, "double", float(default)
    arr = None
    try:
        arr = _np.asarray(default, dtype=float)
    except (TypeError, ValueError):
        pass
    if arr is not None and arr.ndim == 1 and arr.size > 0:
        return name, "vector", arr.tolist()
    if arr is not None and arr.ndim == 2 and arr.size > 0:
        return name, "matrix", arr.tolist()
    raise ValueError(f"parameters['{name}']: expected a number, a string, a sequence of numbers "
                     f"or rows of numbers, got {default!r}")


def _suggest(name, known):
    import difflib
    close = difflib.get_close_matches(name, known, n=1)
    return f"; did you mean '{close[0]}'?" if close else ""


def declaration(spec):
    """The class named by `spec`, checked: a dict the engine's block reads (ValueError naming
    the class attribute that is wrong)."""
    cls = _resolve(spec)
    name = cls.__qualname__
    try:
        return _declaration(cls)
    except ValueError as e:
        raise ValueError(f"class {name}: {e}") from None


def _declaration(cls):
    ins, outs = _ports(cls, "input_ports"), _ports(cls, "output_ports")
    seen = set()
    for p in ins + outs:
        if p[0] in seen:
            raise ValueError(f"port name '{p[0]}' is both an input and an output")
        seen.add(p[0])
    params = getattr(cls, "parameters")
    if not isinstance(params, dict):
        raise ValueError(f"parameters: expected a dict {{name: default}}, got {type(params).__name__}")
    plist = []
    for k, v in params.items():
        if not isinstance(k, str) or not k.isidentifier():
            raise ValueError(f"parameters: name {k!r} is not an identifier")
        if k in ("class", "id", "type"):
            raise ValueError(f"parameters: '{k}' is the block's own attribute; choose another name")
        plist.append(_param(k, v))
    nc, nd = _count(cls, "continuous_states"), _count(cls, "discrete_states")
    pnames = [p[0] for p in plist]
    x0 = getattr(cls, "initial_state")
    if isinstance(x0, str):
        if x0 not in pnames:
            raise ValueError(f"initial_state: '{x0}' is not a parameter (parameters: "
                             f"{', '.join(pnames) or 'none'}){_suggest(x0, pnames)}")
        x0 = ("param", x0)
    else:
        try:
            arr = _np.asarray(x0, dtype=float).ravel()
        except (TypeError, ValueError):
            raise ValueError(f"initial_state: expected a parameter name or numbers, got {x0!r}") from None
        x0 = ("value", arr.tolist())
    ft = getattr(cls, "feedthrough")
    in_names = [p[0] for p in ins]
    if ft is not None:
        if isinstance(ft, str):
            ft = [ft]
        try:
            ft = list(ft)
        except TypeError:
            raise ValueError(f"feedthrough: expected a list of input names, got {ft!r}") from None
        for f in ft:
            if f not in in_names:
                raise ValueError(f"feedthrough: '{f}' is not an input (inputs: "
                                 f"{', '.join(in_names) or 'none'}){_suggest(str(f), in_names)}")
    st = getattr(cls, "sample_time")
    if st is not None:
        if isinstance(st, str):
            if st not in pnames:
                raise ValueError(f"sample_time: '{st}' is not a parameter (parameters: "
                                 f"{', '.join(pnames) or 'none'}){_suggest(st, pnames)}")
            st = ("param", st, 0.0)
        elif _is_number(st):
            st = ("value", float(st), 0.0)
        elif isinstance(st, tuple) and len(st) == 2 and all(_is_number(v) for v in st):
            st = ("value", float(st[0]), float(st[1]))
        else:
            raise ValueError(f"sample_time: expected a period, (period, offset) or a parameter "
                             f"name, got {st!r}")
    if nd > 0 and st is None:
        raise ValueError(f"discrete_states = {nd} needs a sample_time (a period in s, "
                         f"(period, offset) or a parameter name)")

    def has(m):
        return callable(getattr(cls, m, None))

    if outs and not has("outputs"):
        raise ValueError("declares output_ports but defines no outputs(t, x, u, p)")
    if nc and not has("derivatives"):
        raise ValueError(f"continuous_states = {nc} needs derivatives(t, x, u, p)")
    if nd and not has("update"):
        raise ValueError(f"discrete_states = {nd} needs update(t, x, u, p)")
    nz = getattr(cls, "zero_crossing_count", None)
    if nz is None:
        nz = 1 if has("zero_crossings") else 0
    elif isinstance(nz, bool) or not isinstance(nz, numbers.Integral) or nz < 0:
        raise ValueError(f"zero_crossing_count: expected a count >= 0, got {nz!r}")
    if nz and not has("zero_crossings"):
        raise ValueError(f"zero_crossing_count = {nz} needs zero_crossings(t, x, u, p)")
    if has("on_zero_crossing") and not nz:
        raise ValueError("on_zero_crossing needs zero_crossings(t, x, u, p)")
    try:
        instance = cls()
    except Exception as e:
        raise ValueError(f"{cls.__qualname__}() raised {type(e).__name__}: {e}") from None
    doc = (cls.__doc__ or "").strip()
    if cls.__doc__ is PythonBlock.__doc__:
        doc = ""
    return {
        "cls": cls, "instance": instance, "name": cls.__qualname__,
        "inputs": ins, "outputs": outs, "params": plist,
        "nc": nc, "nd": nd, "x0": x0, "feedthrough": ft, "sample_time": st, "nz": int(nz),
        "has_outputs": has("outputs"), "has_reset": has("on_zero_crossing"),
        "doc": doc,
    }


def read_only(values):
    """The parameters as the methods see them: numbers as float, vectors and matrices as
    read-only numpy arrays, strings as str, in a read-only mapping."""
    import types
    out = {}
    for k, v in values.items():
        if isinstance(v, list):
            a = _np.array(v, dtype=float)
            a.setflags(write=False)
            v = a
        out[k] = v
    return types.MappingProxyType(out)


def datasheet(cls):
    """A Python block's datasheet: its docstring, ports, parameters, states and feedthrough."""
    d = _declaration(cls)

    def size(r, c):
        return str(r) if c == 1 else f"{r}x{c}"

    lines = [f"{d['name']} (type=\"python\" class=\"{cls.__module__}:{cls.__qualname__}\")"]
    if d["doc"]:
        lines += ["", d["doc"]]
    lines += ["", "Ports:"]
    for n, r, c in d["inputs"]:
        lines.append(f"  in   {n:<12} {size(r, c)}")
    for n, r, c in d["outputs"]:
        lines.append(f"  out  {n:<12} {size(r, c)}")
    lines += ["", "Parameters:" if d["params"] else "Parameters: none"]
    for n, kind, default in d["params"]:
        lines.append(f"  {n:<12} {kind:<7} default {default!r}")
    lines += ["", f"States: {d['nc']} continuous, {d['nd']} discrete"
              + (f"; sample time {d['sample_time'][1]}" if d["sample_time"] else "")]
    lines.append("Feedthrough: " + ("all inputs" if d["feedthrough"] is None
                                    else ", ".join(d["feedthrough"]) or "none"))
    if d["nz"]:
        lines.append(f"Zero crossings: {d['nz']}")
    return {
        "type": "python", "class": f"{cls.__module__}:{cls.__qualname__}", "summary": d["doc"].split("\n")[0] if d["doc"] else "",
        "inputs": {n: size(r, c) for n, r, c in d["inputs"]},
        "outputs": {n: size(r, c) for n, r, c in d["outputs"]},
        "params": [{"name": n, "type": k, "default": v} for n, k, v in d["params"]],
        "continuous_states": d["nc"], "discrete_states": d["nd"],
        "text": "\n".join(lines) + "\n",
    }


def call(f):
    """f(): a run's thread calls its work through this Python frame (python/module.cpp)."""
    return f()


def format_exception(exc, tb):
    """Exception `exc` raised with traceback `tb`, formatted as Python prints it."""
    import traceback
    return "".join(traceback.format_exception(type(exc), exc, tb)).rstrip()

