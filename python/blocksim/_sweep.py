"""blocksim.sweep: one compiled model, many runs, on threads or on a Dask cluster.

The grid, the point order, the run names, the runs and the metrics are the C++ sweep library's
(blocksim/sweep.h), the same code `blocksim sweep` runs; this file only turns its rows into a
table and hands points to Dask.
"""

from __future__ import annotations

import collections
import os
import threading
import typing as _t

import numpy as _np

if _t.TYPE_CHECKING:
    import pandas
    from . import Model

from . import _blocksim

_RESERVED = ("index", "run", "status", "wall_s", "message")


def _axes(grid):
    """{"path": values} or [(path, values)] -> [(path, values)]; values a sequence or a
    "a:step:b" / "v1,v2" string (the `--vary` forms)."""
    where = "sweep(grid=...)"
    if isinstance(grid, str) or not (hasattr(grid, "items") or hasattr(grid, "__iter__")):
        raise TypeError(f"{where}: expected a dict {{path: values}}, got {type(grid).__name__}")
    items = list(grid.items()) if hasattr(grid, "items") else list(grid)
    out = []
    for item in items:
        if not isinstance(item, (tuple, list)) or len(item) != 2:
            raise TypeError(f"{where}: expected (path, values) pairs, got {type(item).__name__}")
        path, values = item
        if not isinstance(path, str):
            raise TypeError(f"{where}: a path is a string, got {type(path).__name__}")
        if isinstance(values, _np.ndarray):
            values = values.tolist() if values.ndim else [values.item()]
        elif isinstance(values, (int, float, _np.number)):
            values = [values]  # one value: an axis of one point
        elif not isinstance(values, str):
            try:
                values = list(values)
            except TypeError:
                raise TypeError(f"sweep(grid={{'{path}': ...}}): expected a value, a sequence of "
                                f"values or a string, got {type(values).__name__}") from None
        out.append((path, values))
    return out


def _metrics(metrics):
    """{"name": "expr"} or ["name=expr", ...] -> ["name=expr", ...]."""
    if metrics is None:
        return []
    if isinstance(metrics, str):
        metrics = [metrics]
    if hasattr(metrics, "items"):
        metrics = [f"{k}={v}" for k, v in metrics.items()]
    try:
        items = list(metrics)
    except TypeError:
        raise TypeError(f"sweep(metrics=...): expected a dict {{name: expression}} or a list of "
                        f"'name=expression' strings, got {type(metrics).__name__}") from None
    for m in items:
        if not isinstance(m, str):
            raise TypeError(f"sweep(metrics=...): expected 'name=expression' strings, got {type(m).__name__}")
    return items


def _number_column(texts):
    try:
        return _np.array([float(t) for t in texts], dtype=float)
    except ValueError:
        return None


def _table(sw, rows, as_frame):
    """The rows of Sweep.run as a numpy structured array (a pandas DataFrame when asked for and
    importable): index, run, one column per varied path, status, wall_s, one per metric, message."""
    paths, names = list(sw.paths), list(sw.metric_names)
    seen = set()
    for n in list(_RESERVED) + paths + names:
        if n in seen:
            raise _blocksim.SweepError(
                f"the table would have two columns named '{n}' (a varied path, a metric or one of "
                f"{', '.join(_RESERVED)}): rename the metric")
        seen.add(n)
    cols = collections.OrderedDict()
    cols["index"] = _np.array([r[0] for r in rows], dtype=_np.int64)
    cols["run"] = _np.array([r[1] for r in rows], dtype=str)
    for j, p in enumerate(paths):
        texts = [r[2][j] for r in rows]
        num = _number_column(texts)
        cols[p] = num if num is not None else _np.array(texts, dtype=str)
    cols["status"] = _np.array([r[3] for r in rows], dtype=str)
    cols["wall_s"] = _np.array([r[4] for r in rows], dtype=float)
    for j, n in enumerate(names):
        cols[n] = _np.array([r[5][j] for r in rows], dtype=float)
    cols["message"] = _np.array([r[6] for r in rows], dtype=str)
    n = len(rows)
    dtype = [(k, v.dtype if v.dtype.kind != "U" or n else "U1") for k, v in cols.items()]
    table = _np.empty(n, dtype=dtype)
    for k, v in cols.items():
        table[k] = v
    if as_frame is None or as_frame:
        try:
            import pandas
        except ImportError:
            if as_frame:
                raise
            return table
        return pandas.DataFrame.from_records(table)
    return table


# --- Dask: a task per point; each worker process loads and compiles a model once ----------

_WORKER_CACHE = collections.OrderedDict()  # key -> (Sweep, base Model), in this process
_WORKER_LOCK = threading.Lock()
_WORKER_CACHE_SIZE = 8
_worker_compiles = 0


def _file_key(path):
    st = os.stat(path)
    return (os.path.abspath(path), st.st_mtime_ns, st.st_size)


def _worker_sweep(spec):
    """The Sweep and its base model for `spec` in this worker process, built on first use."""
    global _worker_compiles
    file, axes, zip_, sets, settings, metrics, include_paths, plugins, cap = spec
    key = (_file_key(file), repr(spec))
    with _WORKER_LOCK:  # a worker with several threads compiles once too
        hit = _WORKER_CACHE.get(key)
        if hit is None:
            sw = _blocksim.Sweep(file, axes, zip_, dict(sets), dict(settings), metrics, **dict(cap))
            hit = (sw, sw.prepare(list(include_paths), list(plugins)))
            _worker_compiles += 1
            _WORKER_CACHE[key] = hit
            while len(_WORKER_CACHE) > _WORKER_CACHE_SIZE:
                _WORKER_CACHE.popitem(last=False)
        else:
            _WORKER_CACHE.move_to_end(key)
    return hit


def _dask_point(spec, index):
    """One point of a sweep, run in a Dask worker: its table row (plain Python values)."""
    sw, base = _worker_sweep(spec)
    row = sw.run(base, [index], 1, False)[0]
    return tuple(row[:8]) + (None,)


def worker_info():
    """(pid, models compiled by this process for Dask tasks): for tests and benchmarks."""
    return os.getpid(), _worker_compiles


def _run_dask(client, spec, n):
    futures = client.map(_dask_point, [spec] * n, range(n), pure=False)
    try:
        return client.gather(futures)
    except BaseException:
        client.cancel(futures)
        raise


def sweep(model_or_file: Model | str | os.PathLike,
          grid: dict[str, float | str | _t.Sequence] | _t.Sequence[tuple[str, float | str | _t.Sequence]],
          metrics: dict[str, str] | _t.Sequence[str] | None = None, jobs: int = 1,
          client: object | None = None, zip: bool = False,
          set: dict[str, float | str | _t.Sequence] | None = None,
          t_end: float | None = None, solver: str | None = None, rtol: float | None = None,
          atol: float | None = None, output_step: float | None = None,
          max_step: float | None = None, step: float | None = None, restart: str | None = None,
          linear_solver: str | None = None, runs: bool = False, as_frame: bool | None = None,
          max_output: float | None = None) -> _np.ndarray | pandas.DataFrame | tuple:
    """Run a parameter sweep and return its table.

    model_or_file  a blocksim.Model (its file and the values set on it) or a diagram file
    grid           {"loop.G3": [2, 5, 10], "U": "0.05:0.05:0.2"}: each varied dotted path with
                   its values (numbers, expressions, vectors, or one `--vary` string)
    metrics        {"name": "final(l - l_ref)", ...}, each evaluated over every run's log
    jobs           threads sharing the compiled model (0: one per hardware thread; never more
                   than the hardware threads)
    client         a dask.distributed.Client: each point is a task; each worker process loads
                   and compiles the model once (the file must be readable at the same path there)
    zip            pair the axes value by value instead of taking every combination
    set            fixed values for every run; t_end, solver, ...: run settings for every run
    runs           also return the runs: (table, [Result or None per row]) (threads only)
    as_frame       None: a pandas DataFrame when pandas is importable, else a numpy structured
                   array; True / False to insist
    max_output     a point whose log, written as CSV, may exceed this many bytes is an error
                   row, refused before it runs (default 2 GiB; 0: no cap), as `--max-output`

    The table has one row per point in grid order (the last axis varies fastest): index, run
    (the run name `blocksim sweep` gives it), one column per varied path, status (completed,
    failed: the run stopped with an error and its message; error: the point could not run),
    wall_s, one column per metric (NaN where it could not be evaluated), message. A failed
    point does not stop the sweep. Errors found before any run (an unknown path, a bad metric)
    raise DiagramError or SweepError. Ctrl-C stops the sweep and raises KeyboardInterrupt whose
    ``table`` holds the points finished so far::

        >>> t = blocksim.sweep("demo/van_der_pol.xml", {"mu": [0.5, 1, 2]},
        ...                    metrics={"x_end": "final(x)"}, t_end=1, as_frame=False)
        >>> t.dtype.names
        ('index', 'run', 'mu', 'status', 'wall_s', 'x_end', 'message')
        >>> t["run"].tolist()
        ['van_der_pol__mu=0.5', 'van_der_pol__mu=1', 'van_der_pol__mu=2']
        >>> [round(x, 3) for x in t["x_end"].tolist()]
        [1.335, 1.508, 1.698]
    """
    from . import Model, Result, _path
    if isinstance(model_or_file, Model):
        file = model_or_file.file
        fixed = [tuple(kv) for kv in model_or_file.overrides()]
        include_paths = model_or_file.include_path
        plugins = model_or_file.plugins
    else:
        file, fixed = _path("sweep(model_or_file=...)", model_or_file), []
        include_paths = []
        plugins = []
    if set is not None:
        if not hasattr(set, "items"):
            raise TypeError(f"sweep(set=...): expected a dict {{path: value}}, got {type(set).__name__}")
        fixed += list(set.items())
    if isinstance(jobs, bool) or not isinstance(jobs, (int, _np.integer)):
        raise TypeError(f"sweep(jobs=...): expected an integer, got {type(jobs).__name__}")
    for arg, v in (("zip", zip), ("runs", runs)):
        if not isinstance(v, (bool, _np.bool_)):
            raise TypeError(f"sweep({arg}=...): expected True or False, got {type(v).__name__}")
    if as_frame is not None and not isinstance(as_frame, (bool, _np.bool_)):
        raise TypeError(f"sweep(as_frame=...): expected None, True or False, got {type(as_frame).__name__}")
    settings = dict(t_end=t_end, solver=solver, rtol=rtol, atol=atol, output_step=output_step,
                    max_step=max_step, step=step, restart=restart, linear_solver=linear_solver)
    settings = {k: v for k, v in settings.items() if v is not None}
    axes, mets = _axes(grid), _metrics(metrics)
    from . import _size
    cap = {} if max_output is None else {"max_output": _size("sweep(max_output=...)", max_output)}
    sw = _blocksim.Sweep(file, axes, bool(zip), dict(fixed), settings, mets, **cap)
    base = sw.prepare(include_paths, plugins)  # errors before any run; the threads share this compiled model
    if client is not None:
        if runs:
            raise ValueError("runs=True keeps each run's log in memory here; with client= the "
                             "runs live in the workers (ask for metrics instead)")
        spec = (os.path.abspath(file), axes, bool(zip), tuple(fixed), tuple(sorted(settings.items())),
                mets, tuple(os.path.abspath(d) for d in include_paths),
                tuple(os.path.abspath(p) for p in plugins), tuple(cap.items()))
        rows = _run_dask(client, spec, sw.size)
        return _table(sw, list(rows), as_frame)
    try:
        rows = sw.run(base, None, int(jobs), bool(runs))
    except KeyboardInterrupt as e:
        e.table = _table(sw, list(getattr(e, "rows", [])), as_frame)
        raise
    table = _table(sw, rows, as_frame)
    if runs:
        return table, [Result(r[8]) if r[8] is not None else None for r in rows]
    return table

