"""blocksim from Python: load an experiment, set parameters by dotted path, run, read numpy views.

    >>> import blocksim
    >>> m = blocksim.load("cobot/exp_7_3_line.xml")
    >>> m.params["loop.G3"]                       # numbers as float, vectors as numpy arrays
    10.0
    >>> m.params["loop.G3"] = 5                   # same as m.set("loop.G3", 5)
    >>> r = m.run(t_end=1, set={"loop.G4": 2})    # set= applies to this run only
    >>> r["l"].shape, float(r.t[-1])              # read-only numpy views of the log, no copy
    ((101,), 1.0)
    >>> r.columns[:4]
    ['t', 's_hat', 'U_push', 'U']
    >>> round(r.metric("final(l - l_ref)"), 3)    # the metrics of `blocksim sweep`
    0.025
    >>> t = blocksim.sweep(m, {"loop.G3": [2, 5, 10]}, metrics={"e": "final(l - l_ref)"},
    ...                    t_end=1, jobs=2)
    >>> t["status"].tolist()
    ['completed', 'completed', 'completed']

``r.stats`` holds the solver statistics, ``r.record`` the run record (the JSON file
`blocksim run` writes); ``r.to_csv("l.csv")``, ``r.to_json("l.json")`` and
``r.to_mat("l.mat")`` write the run's files.

The examples of this module's help load the thesis diagrams by their paths relative to the
folder that holds them (``diagrams/`` in the source tree): run them from that folder.

Blocks written in Python: a subclass of ``blocksim.PythonBlock`` declares its ports,
parameters and states as class attributes and computes in ``outputs(t, x, u, p)``,
``derivatives``, ``update`` and ``zero_crossings``; ``Builder.add("id", Cls, k=2)`` or
``<block type="python" class="module:Cls" k="2"/>`` puts it in a diagram loaded from Python
(help(blocksim.PythonBlock); docs/adding-a-block.md, "Blocks in Python").

A failed run raises SimulationError (``raise_on_error=False`` returns the result instead,
with ``completed == False``); the exception's ``result`` holds the rows computed before the
failure. Ctrl-C stops a run and raises KeyboardInterrupt, whose ``result`` is the partial run.
The GIL is released while a run integrates, so runs on several Python threads (of one Model or
of several) proceed in parallel.
"""

from __future__ import annotations

import json as _json
import os as _os
import re as _re
import typing as _t

import numpy as _np

from . import _blocksim
from ._blocksim import DiagramError, SimulationError, MetricError, SweepError, __version__  # noqa: F401
from .builder import Builder  # noqa: F401
from ._pyblock import PythonBlock  # noqa: F401

__all__ = ["load", "Model", "Result", "Params", "Builder", "Metric", "sweep", "DiagramError",
           "SimulationError", "MetricError", "SweepError", "blocks", "doc", "PythonBlock", "__version__"]

_NUMBER = _re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^[-+]?(inf|nan)$")


def _type_error(where, expected, got):
    return TypeError(f"{where}: expected {expected}, got {type(got).__name__}")


def _size(where, v):
    """A byte count (int or float, >= 0), as float."""
    if isinstance(v, bool) or not isinstance(v, (int, float, _np.integer, _np.floating)):
        raise _type_error(where, "a number of bytes", v)
    if not v >= 0:
        raise ValueError(f"{where}: expected a number of bytes >= 0 (0: no cap), got {v!r}")
    return float(v)


def _str(where, v):
    if not isinstance(v, str):
        raise _type_error(where, "a string", v)
    return v


def _path(where, v):
    """A file or directory argument: str or os.PathLike, as str."""
    if isinstance(v, (str, _os.PathLike)):
        p = _os.fspath(v)
        if isinstance(p, str):
            return p
    raise _type_error(where, "a path (str or os.PathLike)", v)


def _paths(where, v):
    """None, one path or a sequence of paths, as a list of str."""
    if v is None:
        return []
    if isinstance(v, (str, _os.PathLike)):
        return [_path(where, v)]
    try:
        items = list(v)
    except TypeError:
        raise _type_error(where, "a path or a list of paths", v) from None
    return [_path(where, p) for p in items]


def _logs(v):
    """Model.run(log=...): "ADDR", "ADDR=NAME", {ADDR: NAME} or a list of those and
    (ADDR, NAME) pairs, as [(address, column name)]."""
    where = "Model.run(log=...)"
    if v is None:
        return []
    if isinstance(v, str):
        v = [v]
    elif hasattr(v, "items"):
        v = list(v.items())
    try:
        items = list(v)
    except TypeError:
        raise _type_error(where, "an address, a dict {address: name} or a list of addresses", v) from None
    out = []
    for item in items:
        if isinstance(item, str):
            addr, eq, name = item.partition("=")
            out.append((addr, name if eq else addr))
        elif isinstance(item, tuple) and len(item) == 2:
            out.append((_str(where, item[0]), _str(where, item[1])))
        else:
            raise _type_error(where, "an address string or an (address, name) pair", item)
    for addr, name in out:
        if not addr:
            raise ValueError(f"{where}: an empty address")
        if any(c in name for c in ',"\r\n'):
            raise ValueError(f"{where}: column name {name!r} may not contain ',', '\"', CR or LF")
    return out


def _names(where, v, what="a block id"):
    """None, one string or a sequence of strings, as a list."""
    if v is None:
        return []
    if isinstance(v, str):
        return [v]
    try:
        items = list(v)
    except TypeError:
        raise _type_error(where, f"{what} or a list of them", v) from None
    return [_str(where, x) for x in items]


def _value(text):
    """A parameter's printed value as Python: float, numpy vector, or the text."""
    t = text.strip()
    if _NUMBER.match(t):
        return float(t)
    if t.startswith("[") and t.endswith("]"):
        parts = t[1:-1].replace(";", " ").replace(",", " ").split()
        if all(_NUMBER.match(p) for p in parts):
            return _np.array([float(p) for p in parts])
    return text


class Params:
    """Every settable parameter and block attribute of a model, by dotted path (a live view).

    ``Model.params`` is a mapping {path: value}: numbers read as float, vectors and matrices as
    numpy arrays, anything else (an expression over other parameters) as its text; assigning
    to a path is ``Model.set``::

        >>> m = blocksim.load("demo/van_der_pol.xml")
        >>> m.params["mu"]
        1.0
        >>> m.params["mu"] = 2
        >>> m.params["mu"], len(m.params) > 0, "mu" in m.params
        (2.0, True, True)
        >>> m.params.items()[:3]
        [('mu', 2.0), ('x1.x0', 2.0), ('x2.x0', 0.0)]
    """

    def __init__(self, model):
        self._model = model

    def _entries(self):
        return self._model._m.param_entries()

    def _entry(self, path):
        _str("Model.params[...]", path)
        for e in self._entries():
            if e["path"] == path:
                return e
        raise KeyError(self._model._m.unknown_parameter(path))

    def __getitem__(self, path: str) -> float | _np.ndarray | str:
        """The value of one path: a float, a numpy array or text; KeyError (naming the nearest
        paths) for an unknown one::

            >>> blocksim.load("demo/van_der_pol.xml").params["x1.x0"]
            2.0
        """
        return _value(self._entry(path)["value"])

    def __setitem__(self, path: str, value: float | str | list | _np.ndarray) -> None:
        """``params[path] = value`` is ``Model.set(path, value)``::

            >>> m = blocksim.load("demo/van_der_pol.xml")
            >>> m.params["x1.x0"] = 1.5
            >>> m.overrides()
            [('x1.x0', '1.5')]
        """
        self._model.set(path, value)

    def __contains__(self, path: object) -> bool:
        """Whether a path names a parameter or attribute of the model::

            >>> "mu" in blocksim.load("demo/van_der_pol.xml").params
            True
        """
        return isinstance(path, str) and any(e["path"] == path for e in self._entries())

    def __iter__(self) -> _t.Iterator[str]:
        """The paths, in the order of the file::

            >>> list(blocksim.load("demo/van_der_pol.xml").params)[:3]
            ['mu', 'x1.x0', 'x2.x0']
        """
        return iter([e["path"] for e in self._entries()])

    def __len__(self) -> int:
        """The number of paths::

            >>> len(blocksim.load("demo/van_der_pol.xml").params)
            5
        """
        return len(self._entries())

    def keys(self) -> list[str]:
        """The paths, as a list::

            >>> blocksim.load("demo/van_der_pol.xml").params.keys()[:2]
            ['mu', 'x1.x0']
        """
        return list(self)

    def items(self) -> list[tuple[str, float | _np.ndarray | str]]:
        """(path, value) pairs, as a list::

            >>> blocksim.load("demo/van_der_pol.xml").params.items()[0]
            ('mu', 1.0)
        """
        return [(e["path"], _value(e["value"])) for e in self._entries()]

    def info(self, path: str) -> dict:
        """Everything known about one path: type, unit, expression, origin, defined (file:line),
        feeds (the block attributes it sets)::

            >>> i = blocksim.load("cobot/exp_7_3_line.xml").params.info("loop.G3")
            >>> i["expression"], i["defined"], i["feeds"]
            ('10', 'cobot/closed_loop_7_3.xml:23', ['loop.ctrl.G3'])
        """
        return dict(self._entry(path))

    def __repr__(self):
        return "Params({" + ", ".join(f"{k!r}: {v!r}" for k, v in self.items()) + "})"


class Result:
    """One run: logged columns as read-only numpy views of the engine's log (no copy).

    ``r[name]`` is a column (a vector signal's columns "name[1]", "name[2]", ... together, as
    rows x elements); KeyError, naming the nearest columns, for a name that is not logged::

        >>> r = blocksim.load("cobot/exp_7_3_line.xml").run(t_end=1)
        >>> r
        <blocksim.Result exp_7_3_line: 101 rows, 43 columns, completed>
        >>> r["l"].shape, r["r1"].shape, "l_ref" in r
        ((101,), (101, 2), True)
        >>> r["l1"]
        Traceback (most recent call last):
        ...
        KeyError: "no logged column 'l1' (did you mean 'l', ...?); columns: t, s_hat, ..."
    """

    def __init__(self, raw):
        self._r = raw

    def __getitem__(self, name: str) -> _np.ndarray:
        """A logged column by name (a vector signal: rows x elements), read-only::

            >>> r = blocksim.load("demo/van_der_pol.xml").run(t_end=1)
            >>> float(r["x"][0]), r["x"].flags.writeable
            (2.0, False)
        """
        return self._r[_str("Result[...]", name)]

    def __contains__(self, name: object) -> bool:
        """Whether a column (or a vector signal's columns) of that name is logged::

            >>> "v" in blocksim.load("demo/van_der_pol.xml").run(t_end=1)
            True
        """
        return isinstance(name, str) and name in self._r

    @property
    def t(self) -> _np.ndarray:
        """The time column (s), a read-only numpy view::

            >>> t = blocksim.load("demo/van_der_pol.xml").run(t_end=1).t
            >>> len(t), float(t[0]), float(t[-1])
            (101, 0.0, 1.0)
        """
        return self._r.t

    @property
    def columns(self) -> list[str]:
        """The logged column names, "t" first (a vector signal's elements as "name[k]")::

            >>> blocksim.load("demo/van_der_pol.xml").run(t_end=1).columns
            ['t', 'x', 'v']
        """
        return list(self._r.columns)

    @property
    def completed(self) -> bool:
        """Whether the run reached t_end (False after an error with raise_on_error=False, or
        an interruption)::

            >>> blocksim.load("demo/van_der_pol.xml").run(t_end=1).completed
            True
        """
        return self._r.completed

    @property
    def interrupted(self) -> bool:
        """Whether Ctrl-C (or SIGTERM) stopped the run::

            >>> blocksim.load("demo/van_der_pol.xml").run(t_end=1).interrupted
            False
        """
        return self._r.interrupted

    @property
    def t_reached(self) -> float:
        """The time the run got to (t_end when it completed)::

            >>> blocksim.load("demo/van_der_pol.xml").run(t_end=1).t_reached
            1.0
        """
        return self._r.t_reached

    @property
    def error(self) -> str | None:
        """The message of the error that stopped the run, None when it completed::

            >>> print(blocksim.load("demo/van_der_pol.xml").run(t_end=1).error)
            None
        """
        return self._r.error

    @property
    def stats(self) -> dict:
        """Solver statistics: steps, rhs_evals, major_steps, zero_crossing_events,
        discrete_hits, rhs_calls, output_rows, wall_seconds, t_reached, integrator::

            >>> s = blocksim.load("demo/van_der_pol.xml").run(t_end=1).stats
            >>> s["integrator"], s["output_rows"], s["steps"] > 0
            ('cvode-bdf', 101, True)
        """
        return self._r.stats

    @property
    def run_name(self) -> str:
        """The run's name: the diagram's, with the values set on the model (the file names
        `blocksim run` would give its outputs)::

            >>> blocksim.load("demo/van_der_pol.xml").set("mu", 2).run(t_end=1).run_name
            'van_der_pol__mu=2'
        """
        return self._r.run_name

    @property
    def rows(self) -> int:
        """The number of logged rows::

            >>> blocksim.load("demo/van_der_pol.xml").run(t_end=1).rows
            101
        """
        return self._r.rows

    @property
    def record(self) -> dict:
        """The run record (what `blocksim run` writes as <name>.json), as a dict::

            >>> rec = blocksim.load("demo/van_der_pol.xml").run(t_end=1).record
            >>> rec["name"], rec["completed"], rec["solver"]["method"]
            ('van_der_pol', True, 'cvode-bdf')
        """
        return _json.loads(self._r.json)

    def data(self) -> _np.ndarray:
        """The whole log, rows x columns (column 0 is t), a read-only view::

            >>> blocksim.load("demo/van_der_pol.xml").run(t_end=1).data().shape
            (101, 3)
        """
        return self._r.data()

    def to_csv(self, path: str | _os.PathLike) -> None:
        """Write the log as CSV (what `blocksim run` writes as <name>.csv; atomically)::

            >>> blocksim.load("demo/van_der_pol.xml").run(t_end=1).to_csv("vdp.csv")
            >>> open("vdp.csv").readline()
            't,x,v\\n'
        """
        self._r.to_csv(_path("Result.to_csv(path=...)", path))

    def to_json(self, path: str | _os.PathLike) -> None:
        """Write the run record (``record``) as JSON (atomically)::

            >>> import json
            >>> blocksim.load("demo/van_der_pol.xml").run(t_end=1).to_json("vdp.json")
            >>> json.load(open("vdp.json"))["run_name"]
            'van_der_pol'
        """
        self._r.to_json(_path("Result.to_json(path=...)", path))

    def to_mat(self, path: str | _os.PathLike) -> None:
        """Write a MATLAB .mat file (v5, as `blocksim run --format mat`): ``t``, one variable
        per logged signal (a vector signal as rows x elements) and a ``run`` struct with the
        record (RuntimeError when blocksim was built without matio)::

            >>> import os
            >>> blocksim.load("demo/van_der_pol.xml").run(t_end=1).to_mat("vdp.mat")
            >>> os.path.getsize("vdp.mat") > 0
            True
        """
        self._r.to_mat(_path("Result.to_mat(path=...)", path))

    def metric(self, text: str) -> float:
        """A metric over this run's log (the language of sweep's metrics): a float::

            >>> r = blocksim.load("demo/van_der_pol.xml").run(t_end=1)
            >>> r.metric("at(0, x)"), round(r.metric("max(abs(v))"), 3)
            (2.0, 0.78)
        """
        return Metric(_str("Result.metric(text=...)", text)).evaluate(self)

    def __repr__(self):
        state = "completed" if self.completed else f"INCOMPLETE at t = {self.t_reached}"
        return f"<blocksim.Result {self.run_name}: {self.rows} rows, {len(self.columns)} columns, {state}>"


class Metric:
    """A scalar over a run's log, parsed once; MetricError, located, for a bad expression.

    The language of `blocksim sweep --metric`: numbers, column names, + - * / ^, abs sqrt exp
    log sin cos tan atan2, and reductions over the rows: final(e), initial(e), max(e),
    min(e), mean(e), rms(e), integral(e) (trapezoids in t), at(T, e) (e at time T),
    cross(x, x0, e) (e where x first reaches x0), settle(e, tol) (the time after which
    |e| <= tol). A column that is not an identifier is written in double quotes ("r1[1]")::

        >>> e = blocksim.Metric("max(abs(v)) * 1000")
        >>> e.columns
        ['v']
        >>> round(e.evaluate(blocksim.load("demo/van_der_pol.xml").run(t_end=1)))
        780
    """

    def __init__(self, text: str) -> None:
        self._m = _blocksim.Metric(_str("Metric(text=...)", text))

    @property
    def text(self) -> str:
        """The metric's text, as given::

            >>> blocksim.Metric("final(x)").text
            'final(x)'
        """
        return self._m.text

    @property
    def columns(self) -> list[str]:
        """The columns the metric reads (a run must log each)::

            >>> blocksim.Metric("final(l - l_ref)").columns
            ['l', 'l_ref']
        """
        return list(self._m.columns)

    def evaluate(self, result: Result) -> float:
        """The metric over the kept rows of a Result: a float (MetricError for a column the
        run did not log)::

            >>> r = blocksim.load("demo/van_der_pol.xml").run(t_end=1)
            >>> blocksim.Metric("initial(x) + final(t)").evaluate(r)
            3.0
        """
        if not isinstance(result, Result):
            raise _type_error("Metric.evaluate(result=...)", "a blocksim.Result", result)
        return self._m.evaluate(result._r)

    def __repr__(self):
        return f"blocksim.Metric({self.text!r})"


def _wrap_partial(exc):
    raw = getattr(exc, "result", None)
    if raw is not None and not isinstance(raw, Result):
        exc.result = Result(raw)


class Model:
    """A loaded, compiled diagram (blocksim.load(path) makes one): set parameters, run it,
    linearize it, find an operating point. The values set on it apply to every later run::

        >>> m = blocksim.load("demo/van_der_pol.xml")
        >>> m
        <blocksim.Model van_der_pol from demo/van_der_pol.xml>
        >>> r = m.set("mu", 2).run(t_end=1)
        >>> r.run_name, r.completed
        ('van_der_pol__mu=2', True)
    """

    def __init__(self, raw):
        self._m = raw

    @property
    def file(self) -> str:
        """The diagram file, as given to load()::

            >>> blocksim.load("demo/van_der_pol.xml").file
            'demo/van_der_pol.xml'
        """
        return self._m.file

    @property
    def name(self) -> str:
        """The diagram's name (its name attribute)::

            >>> blocksim.load("demo/van_der_pol.xml").name
            'van_der_pol'
        """
        return self._m.name

    @property
    def include_path(self) -> list[str]:
        """The include_path given to load(), as a list::

            >>> blocksim.load("demo/van_der_pol.xml", include_path="cobot").include_path
            ['cobot']
        """
        return list(self._m.include_paths)

    @property
    def plugins(self) -> list[str]:
        """The block plugins given to load() (absolute paths)::

            >>> blocksim.load("demo/van_der_pol.xml").plugins
            []
        """
        return list(self._m.plugins)

    @property
    def params(self) -> Params:
        """Every settable parameter and attribute by dotted path: a live Params mapping::

            >>> blocksim.load("demo/van_der_pol.xml").params["f.expr"]
            'mu*(1-u1^2)*u2-u1'
        """
        return Params(self)

    def set(self, path: str | dict[str, float | str | list | _np.ndarray],
            value: float | str | list | _np.ndarray | None = None) -> Model:
        """Set a parameter or attribute by dotted path; DiagramError for an unknown path.

        The value is a number, an expression, or a sequence / numpy array (a vector, or a
        matrix of rows), passed as the shortest text that reads back as the same doubles.
        ``set({path: value, ...})`` makes several changes as one (e.g. a TimeSeries' ``t``
        and ``values`` changing length together). Returns the model::

            >>> m = blocksim.load("demo/van_der_pol.xml")
            >>> m.set("mu", 0.5).set({"x1.x0": 1, "x2.x0": "mu/2"}).overrides()
            [('mu', '0.5'), ('x1.x0', '1'), ('x2.x0', 'mu/2')]
            >>> m.set("nu", 1)
            Traceback (most recent call last):
            ...
            blocksim.DiagramError: ...unknown parameter 'nu'...
        """
        if value is None and hasattr(path, "items") and not isinstance(path, str):
            self._m.set_many(path)
        else:
            self._m.set(path, value)
        return self

    def describe(self) -> str:
        """The flattened blocks and evaluation order (what `blocksim check` prints)::

            >>> print(blocksim.load("demo/van_der_pol.xml").describe().splitlines()[0])
            diagram 'van_der_pol' (demo/van_der_pol.xml): 3 blocks, 2 continuous states, ...
        """
        return self._m.describe()

    def overrides(self) -> list[tuple[str, str]]:
        """The values set on this model so far, as (path, expression text) pairs::

            >>> blocksim.load("demo/van_der_pol.xml").set("mu", 2).overrides()
            [('mu', '2')]
        """
        return list(self._m.overrides())

    def run(self, t_end: float | None = None, solver: str | None = None,
            rtol: float | None = None, atol: float | None = None,
            output_step: float | None = None, max_step: float | None = None,
            step: float | None = None, set: dict[str, float | str | list | _np.ndarray] | None = None,
            raise_on_error: bool = True, restart: str | None = None,
            linear_solver: str | None = None,
            log: str | dict[str, str] | _t.Sequence[str | tuple[str, str]] | None = None,
            log_state: str | _t.Sequence[str] | None = None,
            max_output: float | None = None) -> Result:
        """Run with the file's settings, each overridden where given; ``set`` applies to this run.

        The settings t_end, solver, rtol, atol, output_step, max_step, step, restart and
        linear_solver are those of `blocksim run` (--t-end, --solver, ...); None keeps the
        file's.

        set        {path: value}: values for this run only (the model keeps its own)
        raise_on_error  False: a failed run returns its Result (completed False, error
                   the message) instead of raising SimulationError
        log        more signals to log: "f.out", "f.out=force", {"f.out": "force"} or a list of
                   addresses and (address, name) pairs (as `blocksim run --log ADDR[=NAME]`)
        log_state  blocks whose internal states are logged: an id or a list of ids (as
                   `--log-state ID`), columns "<id>.<state>"
        max_output a run whose log, written as CSV, may exceed this many bytes (default 2 GiB;
                   0: no cap) is refused before it starts with a DiagramError

            >>> m = blocksim.load("demo/van_der_pol.xml")
            >>> r = m.run(t_end=2, solver="rk4", step=1e-3, set={"mu": 0.5}, log="f.out=acc")
            >>> r.columns, r.rows
            (['t', 'x', 'v', 'acc'], 201)
            >>> r.record["overrides"]
            {'mu': '0.5'}
        """
        settings = dict(t_end=t_end, solver=solver, rtol=rtol, atol=atol, output_step=output_step,
                        max_step=max_step, step=step, restart=restart, linear_solver=linear_solver)
        if not isinstance(raise_on_error, bool):
            raise _type_error("Model.run(raise_on_error=...)", "True or False", raise_on_error)
        logs = _logs(log)
        states = _names("Model.run(log_state=...)", log_state)
        cap = {} if max_output is None else {"max_output": _size("Model.run(max_output=...)", max_output)}
        try:
            raw = self._m.run(settings=settings, set=set, raise_on_error=raise_on_error,
                              logs=logs, log_states=states, **cap)
        except (SimulationError, KeyboardInterrupt) as e:
            _wrap_partial(e)
            raise
        return Result(raw)

    def linearize(self, inputs: str | _t.Sequence[str], outputs: str | _t.Sequence[str], at: float = 0.0,
                  t_end: float | None = None, solver: str | None = None,
                  rtol: float | None = None, atol: float | None = None,
                  max_step: float | None = None, step: float | None = None,
                  sample_time: float = 0.0) -> LinearModel:
        """A, B, C, D around the simulated state at time ``at`` (default 0, the initial state).

        inputs       signal addresses ("blk.port"): the perturbation is added to the signal
                     wherever it is read; B's and D's columns follow their order
        outputs      signal addresses that are read; C's and D's rows follow their order
        sample_time  the period H of a discrete model (default: a diagram with discrete states
                     or sample times gives the model of its smallest period, a continuous one a
                     continuous model; H > 0 on a continuous diagram: its zero-order-hold
                     discretisation)

        As `blocksim linearize` (DiagramError for an address that is not a signal, ``at``
        outside the run, a discrete block that does not run every H). The Van der Pol
        oscillator at x = 2, v = 0 (mu = 1)::

            >>> import numpy as np
            >>> lin = blocksim.load("demo/van_der_pol.xml").linearize(inputs="f.out", outputs="x1.out")
            >>> lin.state_names, np.round(lin.A, 6) + 0.0
            (['x1.x', 'x2.x'], array([[ 0.,  1.],
                   [-1., -3.]]))
        """
        settings = dict(t_end=t_end, solver=solver, rtol=rtol, atol=atol, max_step=max_step,
                        step=step)
        d = self._m.linearize(_names("Model.linearize(inputs=...)", inputs, "a signal address"),
                              _names("Model.linearize(outputs=...)", outputs, "a signal address"),
                              float(at), settings, float(sample_time))
        return LinearModel(d)

    def trim(self, inputs: str | _t.Sequence[str] = (), fix_states: dict[str, float | list | str] | None = None,
             fix_inputs: dict[str, float | list | str] | None = None,
             fix_outputs: dict[str, float | list | str] | None = None,
             outputs: str | _t.Sequence[str] = (), tolerance: float = 1e-9,
             t_end: float | None = None, solver: str | None = None, rtol: float | None = None,
             atol: float | None = None, max_step: float | None = None,
             step: float | None = None) -> dict:
        """An operating point, as `blocksim trim`: x' = 0, discrete states at a fixed point,
        each fixed output at its value.

        inputs       signal addresses whose values (added to the signal) are unknowns
        fix_states   {block id or "id[k]": value}: states held (not solved for)
        fix_inputs   {input address: value}: inputs given instead of solved for
        fix_outputs  {signal address: value}: one more equation each
        outputs      more signals whose values at the point are returned

        A value is a number, a list of numbers or expression text ("pi/4").
        Returns a dict: "states" (block id -> list: continuous states, then discrete ones),
        "inputs" and "outputs" (address -> float, a list for a vector signal), "residual",
        "t", "converged", "iterations", "method", "worst" (the largest residuals when not
        converged) and "warnings". DiagramError for a fix that names nothing. The Van der
        Pol oscillator held at x = 0.5 by a force added to its acceleration::

            >>> m = blocksim.load("demo/van_der_pol.xml")
            >>> op = m.trim(inputs="f.out", fix_states={"x1": 0.5})
            >>> op["converged"], op["states"]["x2"], round(op["inputs"]["f.out"], 6)
            (True, [0.0], 0.5)
        """
        settings = dict(t_end=t_end, solver=solver, rtol=rtol, atol=atol, max_step=max_step,
                        step=step)

        def fixes(where, d):
            if d is None:
                return []
            if not isinstance(d, dict):
                raise _type_error(f"Model.trim({where}=...)", "a dict", d)
            return [(_str(f"Model.trim({where}=...)", k), v) for k, v in d.items()]

        return _blocksim._trim(self._m,
                               _names("Model.trim(inputs=...)", inputs, "a signal address"),
                               _names("Model.trim(outputs=...)", outputs, "a signal address"),
                               fixes("fix_states", fix_states), fixes("fix_inputs", fix_inputs),
                               fixes("fix_outputs", fix_outputs), float(tolerance), settings)

    def __repr__(self):
        return f"<blocksim.Model {self.name} from {self.file}>"


def _dense(M):
    """A float64 ndarray of M (a numpy array or a scipy.sparse matrix)."""
    return _np.asarray(M.toarray() if hasattr(M, "toarray") else M, dtype=float)


class LinearModel:
    """x' = A x + B u, y = C x + D u around an operating point (Model.linearize); for a
    discrete model (sample_time h > 0) x[k+1] = A x[k] + B u[k].

    Attributes: A, B, C, D (numpy arrays; scipy.sparse matrices above 1000 states, inputs and
    outputs), state_names, input_names, output_names, t (the time of the operating point),
    sample_time (0: continuous), error_estimate (of the finite differences) and warnings.

    The methods compute through blocksim's own LTI numerics (the same as `blocksim bode` and
    `blocksim poles`). A model written by hand works too::

        >>> import numpy as np, blocksim
        >>> lin = blocksim.LinearModel.from_matrices([[-1.0]], [[1.0]], [[2.0]], [[0.0]])
        >>> lin.dcgain()
        2.0
    """

    def __init__(self, d):
        self.A, self.B, self.C, self.D = d["A"], d["B"], d["C"], d["D"]
        self.state_names = list(d["state_names"])
        self.input_names = list(d["input_names"])
        self.output_names = list(d["output_names"])
        self.t = d["t"]
        self.sample_time = d["sample_time"]
        self.error_estimate = d["error_estimate"]
        self.warnings = list(d["warnings"])

    @classmethod
    def from_matrices(cls, A: _t.Sequence | _np.ndarray, B: _t.Sequence | _np.ndarray, C: _t.Sequence | _np.ndarray, D: _t.Sequence | _np.ndarray,
                      sample_time: float = 0.0) -> LinearModel:
        """A LinearModel of given matrices (states x1.., inputs u1.., outputs y1..)::

            >>> blocksim.LinearModel.from_matrices([[0, 1], [-2, -3]], [[0], [1]], [[1, 0]], [[0]])
            <blocksim.LinearModel 2 states, 1 inputs, 1 outputs at t = 0.0>
        """
        A, B, C, D = (_np.atleast_2d(_np.asarray(M, dtype=float)) for M in (A, B, C, D))
        return cls(dict(A=A, B=B, C=C, D=D,
                        state_names=[f"x{i + 1}" for i in range(A.shape[0])],
                        input_names=[f"u{j + 1}" for j in range(B.shape[1])],
                        output_names=[f"y{i + 1}" for i in range(C.shape[0])],
                        t=0.0, sample_time=float(sample_time), error_estimate=0.0, warnings=[]))

    def _abcd(self):
        return tuple(_dense(M) for M in (self.A, self.B, self.C, self.D))

    def _siso(self, what):
        ny, nu = len(self.output_names), len(self.input_names)
        if (ny, nu) != (1, 1):
            raise ValueError(f"LinearModel.{what} is for a single-input single-output model; this "
                             f"one has {nu} input{'s' if nu != 1 else ''} and {ny} output"
                             f"{'s' if ny != 1 else ''} (linearize with one input and one output)")

    def poles(self) -> _np.ndarray:
        """Eigenvalues of A (complex numpy array), sorted by natural frequency, then by imaginary
        part; for a discrete model the eigenvalues z of A (their damping is that of log(z)/h)::

            >>> lin = blocksim.LinearModel.from_matrices([[0, 1], [-2, -3]], [[0], [1]], [[1, 0]], [[0]])
            >>> lin.poles()
            array([-1.+0.j, -2.+0.j])
        """
        values, _, _ = _blocksim._lti.poles(_dense(self.A), float(self.sample_time))
        return values

    def damping(self) -> tuple[_np.ndarray, _np.ndarray, _np.ndarray]:
        """(poles, damping ratios, natural frequencies in rad/s) as three numpy arrays, as
        `blocksim poles` prints them (a pole at s = 0 has damping NaN)::

            >>> lin = blocksim.LinearModel.from_matrices([[0, 1], [-4, -2]], [[0], [1]], [[1, 0]], [[0]])
            >>> p, zeta, wn = lin.damping()
            >>> float(zeta[0]), float(wn[0])
            (0.5, 2.0)
        """
        return _blocksim._lti.poles(_dense(self.A), float(self.sample_time))

    def zeros(self) -> _np.ndarray:
        """Finite invariant zeros of a SISO model (complex numpy array, sorted by modulus);
        ValueError for a model with more than one input or output::

            >>> lin = blocksim.LinearModel.from_matrices([[0, 1], [-2, -3]], [[0], [1]], [[3, 1]], [[0]])
            >>> lin.zeros().real    # (s + 3) / (s^2 + 3 s + 2)
            array([-3.])
        """
        self._siso("zeros()")
        return _blocksim._lti.zeros(*self._abcd())

    def freqresp(self, w: float | _t.Sequence[float] | _np.ndarray) -> _np.ndarray:
        """The frequency response at the frequencies w (rad/s): G(jw) = C (jw I - A)^-1 B + D,
        or G(e^{jwh}) for a discrete model. A complex array of shape (len(w),) for a SISO model,
        (len(w), outputs, inputs) otherwise::

            >>> lin = blocksim.LinearModel.from_matrices([[-1.0]], [[1.0]], [[1.0]], [[0.0]])
            >>> lin.freqresp([0.0, 1.0])   # 1 / (s + 1)
            array([1. +0.j , 0.5-0.5j])
        """
        G = _blocksim._lti.freqresp(*self._abcd(), [float(x) for x in _np.atleast_1d(w)],
                                    float(self.sample_time))
        return G[:, 0, 0] if G.shape[1:] == (1, 1) else G

    def step(self, t: float | _t.Sequence[float] | _np.ndarray) -> _np.ndarray:
        """The unit step response from the zero state at the times t (ascending, >= 0): entry
        [k, i, j] is output i at t[k] when input j steps from 0 to 1 at t = 0 (the others stay
        0). Shape (len(t),) for a SISO model, (len(t), outputs, inputs) otherwise; a discrete
        model holds each sample until the next::

            >>> lin = blocksim.LinearModel.from_matrices([[-2.0]], [[2.0]], [[1.0]], [[0.0]])
            >>> y = lin.step([0.0, 1.0])   # 1 - exp(-2 t)
            >>> round(float(y[1]), 6)
            0.864665
        """
        Y = _blocksim._lti.step(*self._abcd(), [float(x) for x in _np.atleast_1d(t)],
                                float(self.sample_time))
        return Y[:, 0, 0] if Y.shape[1:] == (1, 1) else Y

    def dcgain(self) -> float | _np.ndarray:
        """The steady-state gain -C A^-1 B + D (discrete: C (I - A)^-1 B + D): a float for a
        SISO model, an (outputs, inputs) array otherwise; inf in a channel that sees a pole at
        s = 0 (z = 1)::

            >>> blocksim.LinearModel.from_matrices([[0, 1], [-2, -3]], [[0], [1]], [[4, 0]], [[0]]).dcgain()
            2.0
        """
        gain, _ = _blocksim._lti.dcgain(*self._abcd(), float(self.sample_time))
        return float(gain[0, 0]) if gain.shape == (1, 1) else gain

    def __repr__(self):
        return (f"<blocksim.LinearModel {len(self.state_names)} states, "
                f"{len(self.input_names)} inputs, {len(self.output_names)} outputs at t = {self.t}>")


def load(path: str | _os.PathLike, include_path: str | _os.PathLike | _t.Sequence[str | _os.PathLike] | None = None,
         plugins: str | _os.PathLike | _t.Sequence[str | _os.PathLike] | None = None) -> Model:
    """Load and compile an experiment or diagram file (DiagramError, located, if it is wrong).

    include_path  a directory or a list of directories <subsystem file=...> may read besides
                  the file's own directory tree (as `--include-path DIR`)
    plugins       a block plugin file or a list of them, loaded before the file (as
                  `--plugin FILE`): their block types join the built-in ones for this model

        >>> m = blocksim.load("cobot/exp_7_3_line.xml")
        >>> m.name, m.params["loop.G3"]
        ('exp_7_3_line', 10.0)
        >>> blocksim.load("no_such_file.xml")
        Traceback (most recent call last):
        ...
        blocksim.DiagramError: cannot open 'no_such_file.xml': no such file
    """
    return Model(_blocksim.Model.load(_path("load(path=...)", path),
                                      _paths("load(include_path=...)", include_path),
                                      [_os.path.abspath(p) for p in
                                       _paths("load(plugins=...)", plugins)]))


from ._sweep import sweep  # noqa: E402,F401


def blocks(plugins: str | _os.PathLike | _t.Sequence[str | _os.PathLike] | None = None) -> list[dict]:
    """Datasheets of every block type: list of dicts (type, category, summary, equation, ..., text).

    plugins  a block plugin file or a list of them: their types are listed too

        >>> gain = [d for d in blocksim.blocks() if d["type"] == "Gain"][0]
        >>> gain["category"], [p["name"] for p in gain["params"]][:1]
        ('math', ['k'])
    """
    return _blocksim.blocks(_paths("blocks(plugins=...)", plugins))


def doc(type_name: str | type, plugins: str | _os.PathLike | _t.Sequence[str | _os.PathLike] | None = None) -> dict:
    """The datasheet of one block type (the text `blocksim blocks TYPE` prints, under 'text');
    plugins as in blocks(). For a subclass of PythonBlock, its datasheet from its docstring and
    class attributes::

        >>> d = blocksim.doc("Integrator")
        >>> d["type"], d["category"]
        ('Integrator', 'continuous')
        >>> print(d["text"].splitlines()[0])
        Integrator (continuous)
    """
    if isinstance(type_name, type) and issubclass(type_name, PythonBlock):
        from ._pyblock import datasheet
        return datasheet(type_name)
    return _blocksim.doc(_str("doc(type_name=...)", type_name), _paths("doc(plugins=...)", plugins))


# --- Animations (python/animate.cpp): the <animation> of a run as a video, a page or inline ---

def _attribute_text(name, value):
    """An animate() keyword value as the text of the <animation> attribute (None: removed)."""
    where = f"blocksim.animate({name}=...)"
    expected = "a column name, a number or a list of them"

    def one(v):
        if isinstance(v, str):
            return v
        if isinstance(v, (bool, _np.bool_)):
            raise _type_error(where, expected, v)
        if isinstance(v, (int, _np.integer)):
            return str(int(v))
        if isinstance(v, (float, _np.floating)):
            return repr(float(v))
        raise _type_error(where, expected, v)

    if value is None:
        return None
    if isinstance(value, (str, bool, int, float, _np.generic)):
        return one(value)
    if isinstance(value, (list, tuple, _np.ndarray)):
        items = [one(v) for v in (value.tolist() if isinstance(value, _np.ndarray) else value)]
        if name == "size" and len(items) == 2:
            return "x".join(items)
        return " ".join(items)
    raise _type_error(where, expected, value)


class Animation:
    """An animation of a run (``blocksim.animate(result)`` without ``file``): the robot drawn
    frame by frame from the logged columns. In Jupyter and other HTML front ends it shows
    inline as the interactive viewer (play/pause, time slider), with three.js inside the page:
    nothing is loaded from the network. ``save(path)`` writes it as .mp4, .gif or .html.

        >>> import blocksim
        >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
        >>> a = blocksim.animate(r, kind="cobot", fps=10, speed=1, size=(640, 360))
        >>> a
        <blocksim.Animation 'anim_5_3' (cobot): 11 frames, 10 fps, speed 1, 640x360>
        >>> a.frames, a.fps, a.speed, a.size
        (11, 10.0, 1.0, (640, 360))
    """

    def __init__(self, raw):
        self._a = raw

    @property
    def id(self) -> str:
        """The animation's id: the declared one, else its kind::

            >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
            >>> blocksim.animate(r, kind="cobot").id
            'anim_5_3'
        """
        return self._a.id

    @property
    def kind(self) -> str:
        """What it draws: "cobot" (top view) or "arm" (3-D)::

            >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
            >>> blocksim.animate(r, kind="cobot").kind
            'cobot'
        """
        return self._a.kind

    @property
    def fps(self) -> float:
        """Frames per second of video::

            >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
            >>> blocksim.animate(r, kind="cobot", fps=10).fps
            10.0
        """
        return self._a.fps

    @property
    def speed(self) -> float:
        """Simulated seconds per second of video::

            >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
            >>> blocksim.animate(r, kind="cobot", speed=0.5).speed
            0.5
        """
        return self._a.speed

    @property
    def trail(self) -> float | None:
        """Seconds of path drawn behind the robot (None: all of it)::

            >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
            >>> blocksim.animate(r, kind="cobot", trail=0.5).trail
            0.5
        """
        return self._a.trail

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) of a frame in pixels::

            >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
            >>> blocksim.animate(r, kind="cobot").size
            (1280, 720)
        """
        return tuple(self._a.size)

    @property
    def frames(self) -> int:
        """How many frames: duration * fps / speed + 1 (t = 0 has one too)::

            >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
            >>> blocksim.animate(r, kind="cobot", fps=10, speed=0.5).frames
            21
        """
        return self._a.frames

    def html(self) -> str:
        """The viewer as one self-contained HTML page (three.js inside it), as a str::

            >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
            >>> page = blocksim.animate(r, kind="cobot", fps=10).html()
            >>> page.startswith("<!DOCTYPE html>"), "<script src=" in page
            (True, False)

        Ctrl-C stops the drawing (KeyboardInterrupt)."""
        return self._a.html()

    def save(self, path: str | _os.PathLike) -> str:
        """Write the animation to ``path``: .mp4 or .gif (a video, ffmpeg), or .html (the viewer,
        three.min.js copied beside it). Returns the path as str. Ctrl-C stops the drawing
        (KeyboardInterrupt) and leaves no file; an older file at ``path`` stays as it was
        unless the new one is complete::

            >>> import os, tempfile
            >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
            >>> out = os.path.join(tempfile.mkdtemp(), "line.gif")
            >>> blocksim.animate(r, kind="cobot", fps=5, size=(320, 180)).save(out) == out
            True
        """
        p = _path("Animation.save(path=...)", path)
        self._a.save(p)
        return p

    def _repr_html_(self) -> str:
        """The viewer in an <iframe srcdoc="..."> (the page HTML-escaped), as wide as the cell
        allows and at most 60% of the window's height, at the animation's aspect ratio: what
        Jupyter and other HTML front ends show for an Animation::

            >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
            >>> blocksim.animate(r, kind="cobot", fps=10)._repr_html_()[:37]
            '<iframe srcdoc="&lt;!DOCTYPE html&gt;'
        """
        import html as _html
        w, h = self.size
        return (f'<iframe srcdoc="{_html.escape(self.html(), quote=True)}" width="{w}" height="{h}" '
                f'style="width: min(100%, calc(60vh * {w} / {h})); height: auto; '
                f'aspect-ratio: {w} / {h}; border: 0" '
                f'title="{_html.escape(self.id, quote=True)}" sandbox="allow-scripts"></iframe>')

    def __repr__(self):
        w, h = self.size
        return (f"<blocksim.Animation {self.id!r} ({self.kind}): {self.frames} frames, "
                f"{self.fps:g} fps, speed {self.speed:g}, {w}x{h}>")


def animate(result: Result, kind: str | None = None, file: str | _os.PathLike | None = None,
            id: str | None = None, **attributes: str | float | list | tuple | None
            ) -> Animation | str:
    """Animate a run: the cobot from above or the arm in 3-D, frame by frame from the logged
    columns (docs/animations.md).

    result      a Result (Model.run); its model's diagram gives the <animation> declarations
                and, for an arm, the DH table of its DhChain
    kind        "cobot" or "arm"; default: the declared animation's. A kind the diagram does not
                declare is drawn with the defaults of that kind
    file        .mp4, .gif or .html: written there, and its path returned; None: an Animation
                is returned (shown inline in Jupyter)
    id          which declared <animation> (default: the first of ``kind``, else the first)
    attributes  attributes of <animation> overriding the declared ones: the columns it reads
                (``l="l_hat"``, ``phi=["phi1", "phi2", "phi3"]``), ``fps``, ``speed``, ``trail``,
                ``size=(640, 360)``; None removes one (back to its default)

    A column the run did not log, a bad value or an arm animation without joint angles raise
    DiagramError (a ValueError) with the message `blocksim run` gives; a bad file extension
    ValueError. Ctrl-C stops the drawing (KeyboardInterrupt) and leaves no file::

        >>> import os, tempfile
        >>> r = blocksim.load("cobot/exp_5_3_line_free_resize.xml").run(t_end=1)
        >>> blocksim.animate(r).id                 # the experiment declares one
        'anim_5_3'
        >>> blocksim.animate(r, fps=10, speed=1).frames
        11
        >>> out = os.path.join(tempfile.mkdtemp(), "line.html")
        >>> blocksim.animate(r, kind="cobot", file=out, fps=10) == out
        True
        >>> blocksim.animate(r, kind="cobot", l="l_hat")  # doctest: +ELLIPSIS
        Traceback (most recent call last):
          ...
        blocksim.DiagramError: cobot/exp_5_3_line_free_resize.xml:... with blocksim.animate(l=...): animation 'anim_5_3' (cobot): attribute 'l': the run logs no column 'l_hat'...
    """
    if not isinstance(result, Result):
        raise _type_error("blocksim.animate(result=...)", "a blocksim.Result", result)
    if kind is not None:
        _str("blocksim.animate(kind=...)", kind)
    if id is not None:
        _str("blocksim.animate(id=...)", id)
    attrs = [(name, _attribute_text(name, v)) for name, v in attributes.items()]
    a = Animation(_blocksim._animation(result._r, kind, id, attrs))
    return a if file is None else a.save(file)


__all__ += ["animate", "Animation"]
