"""blocksim from Python: load an experiment, set parameters by dotted path, run, read numpy views.

    import blocksim
    m = blocksim.load("diagrams/cobot/exp_7_3_line.xml")
    m.params["loop.G3"]                 # 10.0 (numbers as float, vectors as numpy arrays)
    m.params["loop.G3"] = 5             # same as m.set("loop.G3", 5)
    r = m.run(t_end=4, set={"loop.G4": 2})   # set= applies to this run only
    r["l1"], r.t                        # read-only numpy views of the log, no copy
    r.columns, r.stats, r.record        # column names, solver statistics, the JSON record
    r.to_csv("l.csv"); r.to_json("l.json"); r.to_mat("l.mat")

    blocksim.Metric("final(l1-l1_ref)").evaluate(r)      # the metrics of `blocksim sweep`
    t = blocksim.sweep(m, {"loop.G3": [2, 5, 10]}, metrics={"e": "final(l1-l1_ref)"}, jobs=2)

A failed run raises SimulationError (``raise_on_error=False`` returns the result instead,
with ``completed == False``); the exception's ``result`` holds the rows computed before the
failure. Ctrl-C stops a run and raises KeyboardInterrupt, whose ``result`` is the partial run.
The GIL is released while a run integrates, so runs on several Python threads (of one Model or
of several) proceed in parallel.
"""

import json as _json
import re as _re

import numpy as _np

from . import _blocksim
from ._blocksim import DiagramError, SimulationError, MetricError, SweepError, __version__  # noqa: F401
from .builder import Builder  # noqa: F401

__all__ = ["load", "Model", "Result", "Params", "Builder", "Metric", "sweep", "DiagramError",
           "SimulationError", "MetricError", "SweepError", "blocks", "doc", "__version__"]

_NUMBER = _re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^[-+]?(inf|nan)$")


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
    """Every settable parameter and block attribute of a model, by dotted path (a live view)."""

    def __init__(self, model):
        self._model = model

    def _entries(self):
        return self._model._m.param_entries()

    def _entry(self, path):
        for e in self._entries():
            if e["path"] == path:
                return e
        import difflib
        near = difflib.get_close_matches(path, list(self), n=3)
        raise KeyError(f"no parameter '{path}'" + (f" (did you mean {', '.join(near)}?)" if near else ""))

    def __getitem__(self, path):
        return _value(self._entry(path)["value"])

    def __setitem__(self, path, value):
        self._model.set(path, value)

    def __contains__(self, path):
        return any(e["path"] == path for e in self._entries())

    def __iter__(self):
        return iter([e["path"] for e in self._entries()])

    def __len__(self):
        return len(self._entries())

    def keys(self):
        return list(self)

    def items(self):
        return [(e["path"], _value(e["value"])) for e in self._entries()]

    def info(self, path):
        """Everything known about one path: type, unit, expression, origin, defined (file:line), feeds."""
        return dict(self._entry(path))

    def __repr__(self):
        return "Params({" + ", ".join(f"{k!r}: {v!r}" for k, v in self.items()) + "})"


class Result:
    """One run: logged columns as read-only numpy views of the engine's log (no copy)."""

    def __init__(self, raw):
        self._r = raw

    def __getitem__(self, name):
        return self._r[name]

    def __contains__(self, name):
        return name in self._r

    t = property(lambda self: self._r.t)
    columns = property(lambda self: list(self._r.columns))
    completed = property(lambda self: self._r.completed)
    interrupted = property(lambda self: self._r.interrupted)
    t_reached = property(lambda self: self._r.t_reached)
    error = property(lambda self: self._r.error)
    stats = property(lambda self: self._r.stats)
    run_name = property(lambda self: self._r.run_name)
    rows = property(lambda self: self._r.rows)

    @property
    def record(self):
        """The run record (what `blocksim run` writes as <name>.json), as a dict."""
        return _json.loads(self._r.json)

    def data(self):
        """The whole log, rows x columns (column 0 is t), a read-only view."""
        return self._r.data()

    def to_csv(self, path):
        self._r.to_csv(str(path))

    def to_json(self, path):
        self._r.to_json(str(path))

    def to_mat(self, path):
        self._r.to_mat(str(path))

    def metric(self, text):
        """A metric over this run's log (the language of `blocksim sweep --metric`): a float."""
        return Metric(text).evaluate(self._r)

    def __repr__(self):
        state = "completed" if self.completed else f"INCOMPLETE at t = {self.t_reached}"
        return f"<blocksim.Result {self.run_name}: {self.rows} rows, {len(self.columns)} columns, {state}>"


class Metric:
    """A scalar over a run's log, parsed once (engine/metrics.h: final, max, rms, integral, at,
    cross, settle, ...); MetricError, located, for a bad expression or an unknown column."""

    def __init__(self, text):
        self._m = _blocksim.Metric(text)

    text = property(lambda self: self._m.text)
    columns = property(lambda self: list(self._m.columns))

    def evaluate(self, result):
        """The metric over the kept rows of a Result: a float."""
        return self._m.evaluate(result._r if isinstance(result, Result) else result)

    def __repr__(self):
        return f"blocksim.Metric({self.text!r})"


def _wrap_partial(exc):
    raw = getattr(exc, "result", None)
    if raw is not None and not isinstance(raw, Result):
        exc.result = Result(raw)


class Model:
    """A loaded, compiled diagram. Use blocksim.load(path)."""

    def __init__(self, raw):
        self._m = raw

    file = property(lambda self: self._m.file)
    name = property(lambda self: self._m.name)

    @property
    def params(self):
        return Params(self)

    def set(self, path, value):
        """Set a parameter or attribute by dotted path; DiagramError for an unknown path."""
        self._m.set(path, value)
        return self

    def describe(self):
        """The flattened blocks and evaluation order (what `blocksim check` prints)."""
        return self._m.describe()

    def overrides(self):
        """The values set on this model so far, as (path, expression text) pairs."""
        return list(self._m.overrides())

    def run(self, t_end=None, solver=None, rtol=None, atol=None, output_step=None,
            max_step=None, step=None, set=None, raise_on_error=True, restart=None,
            linear_solver=None, max_output=None):
        """Run with the file's settings, each overridden where given; ``set`` applies to this run.

        A run whose log, written as CSV, may exceed ``max_output`` bytes (default 2 GiB; 0: no
        cap) is refused before it starts with a DiagramError, as `blocksim run --max-output`."""
        settings = dict(t_end=t_end, solver=solver, rtol=rtol, atol=atol, output_step=output_step,
                        max_step=max_step, step=step, restart=restart, linear_solver=linear_solver)
        cap = {} if max_output is None else {"max_output": float(max_output)}
        try:
            raw = self._m.run(settings=settings, set=set, raise_on_error=raise_on_error, **cap)
        except (SimulationError, KeyboardInterrupt) as e:
            _wrap_partial(e)
            raise
        return Result(raw)

    def __repr__(self):
        return f"<blocksim.Model {self.name} from {self.file}>"


def load(path):
    """Load and compile an experiment or diagram file (DiagramError, located, if it is wrong)."""
    return Model(_blocksim.Model.load(str(path)))


from ._sweep import sweep  # noqa: E402,F401


def blocks():
    """Datasheets of every block type: list of dicts (type, category, summary, equation, ..., text)."""
    return _blocksim.blocks()


def doc(type_name):
    """The datasheet of one block type (the text `blocksim blocks TYPE` prints, under 'text')."""
    return _blocksim.doc(type_name)
