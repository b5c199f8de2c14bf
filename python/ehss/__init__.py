"""EHSS Lab's engine from Python: runs, sweeps, shard merges, rig calibration and recordings,
as ``ehss-cli`` offers them.

The package wraps the core's run session, sweep engine and calibration (the compiled module
``_ehss``); results equal the CLI's for the same inputs (``ehss-cli run --json``, ``sweep
--json``, ``replay --json``, ``merge --json``, ``fit --json``). ``sweep(..., client=...)``
spreads a study over a Dask cluster (``dask.distributed.Client``) with the local sweep's
results. Every engine call releases the GIL, so Python threads run in parallel; bad input raises ``ValueError`` with the CLI's message (key, value, unit, range); Ctrl-C stops a
run or a sweep cleanly and raises ``KeyboardInterrupt``.

From a build tree: ``PYTHONPATH=build/ci/python /usr/bin/python3 -c 'import ehss'``.
"""
from __future__ import annotations

import json
import os
import time
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

from . import _ehss

__all__ = ["parameters", "experiments", "signals", "run", "sweep", "merge", "fit", "replay", "load_recording",
           "Result", "SweepResult", "FitResult", "SUPPLIES"]

#: The three supply architectures, in the order of a run's lanes.
SUPPLIES: Tuple[str, ...] = ("fixed", "vspc", "load_sensing")

PathLike = Union[str, "os.PathLike[str]"]
ParamValue = Union[float, int, str]


def parameters() -> List[Dict[str, Any]]:
    """Metadata of every parameter, as ``ehss-cli list --json`` lists them.

    Returns a list of dicts with ``key``, ``default``, ``unit`` (SI), ``min``, ``max`` (inclusive),
    ``description``, ``integer`` (a switch or a count) and ``choices`` (names of a switch's values).
    """
    return _ehss.parameters()


def experiments() -> List[str]:
    """Ids of the built-in experiments (``harmonic``, ``multistep``, ...)."""
    return list(_ehss.experiments())


def signals() -> List[Dict[str, Any]]:
    """The signal catalogue: ``name`` as recordings spell it, SI ``unit``, ``description``,
    ``scope`` ("run": one value per tick; "lane": one per supply lane) and ``recorded``."""
    return _ehss.signals()


def _experiment_name(experiment: PathLike) -> str:
    """A built-in id or the path of an experiment file (str or os.PathLike) as text."""
    return os.fspath(experiment)


def _sets(params: Optional[Mapping[str, ParamValue]]) -> List[str]:
    """``{"vspc.alpha": 0.8}`` -> ``["vspc.alpha=0.8"]``: the text of ``--set KEY=VALUE``."""
    if params is None:
        return []
    if not isinstance(params, Mapping):
        raise ValueError("params must be a mapping of parameter key to value (SI units), got %r" % (params,))
    out = []
    for key, value in params.items():
        if isinstance(value, bool):
            raise ValueError("%s = %r: a parameter takes a number or a choice name, not a bool" % (key, value))
        if isinstance(value, str):
            text = value
        else:
            try:
                text = repr(float(value)) if not isinstance(value, int) else repr(value)
            except (TypeError, ValueError):
                raise ValueError("%s = %r: not a number" % (key, value)) from None
        out.append("%s=%s" % (key, text))
    return out


def _supplies(supplies: Union[str, Iterable[str]]) -> List[str]:
    """One supply name (or "all") or several, as a list of names."""
    if isinstance(supplies, str):
        return [supplies]
    return [str(s) for s in supplies]


class Result:
    """One run: ``metrics`` (the dict of ``ehss-cli run --json``), ``signals`` (lane ->
    signal name -> float64 array, one value per control tick) and ``units`` (signal -> SI unit)."""

    def __init__(self, raw: Dict[str, Any]) -> None:
        self.metrics: Dict[str, Any] = raw["metrics"]
        self._samples = raw["samples"]
        self._signals: Optional[Dict[str, Dict[str, Any]]] = None
        self._supplies: List[str] = list(raw["supplies"])
        self.units: Dict[str, str] = raw["units"]
        self.columns: List[str] = list(raw["columns"])
        self.column_units: List[str] = list(raw["column_units"])
        self.ok: bool = bool(raw["ok"])
        self.error: str = raw["error"]

    @property
    def state(self) -> str:
        """The run state machine's final state (``"finished_complete"``, ``"finished_incomplete"``)."""
        return str(self.metrics.get("state", ""))

    @property
    def complete(self) -> bool:
        """True when the whole experiment ran; every figure of ``metrics`` covers
        ``metrics["duration_s"]`` of the planned ``metrics["planned_duration_s"]`` either way."""
        return bool(self.metrics.get("complete", False))

    @property
    def events(self) -> List[Dict[str, Any]]:
        """The run's events (start, approach, trip, stop, finish, ...): kind, text, wall_time,
        t_s (the experiment clock; None: none), clock ("experiment", "approach", "none")."""
        return list(self.metrics.get("events", []))

    @property
    def signals(self) -> Dict[str, Dict[str, Any]]:
        """Lane (supply name) -> signal name -> float64 numpy array, one value per control
        tick: the run's signals (t_s, xd_m, xd_dot_m_s), each lane's recorded signals (x_m,
        p1_Pa, ps_Pa, ...) and the tracking error e_m. Built on first access."""
        if self._samples is None:
            raise RuntimeError("this run kept no signals (ehss.run(..., signals=False))")
        if self._signals is None:
            names = self._samples.signal_names()
            self._signals = {supply: {n: self._samples.signal(supply, n) for n in names}
                             for supply in self._supplies}
        return self._signals

    @property
    def supplies(self) -> List[str]:
        """The lanes of the run, in order."""
        return list(self._supplies)

    @property
    def ticks(self) -> int:
        """Control ticks recorded (the length of every signal array; 0 with signals=False)."""
        return 0 if self._samples is None else int(self._samples.ticks())

    def column(self, name: str) -> Any:
        """One column as a recording names it: ``t_s``, ``xd_m``, ``xd_dot_m_s`` or
        ``"<supply>.<signal>"`` (e.g. ``"vspc.ps_Pa"``)."""
        if "." in name:
            supply, signal = name.split(".", 1)
            return self.signals[supply][signal]
        return self.signals[self.supplies[0]][name]

    def to_dataframe(self) -> Any:
        """A pandas DataFrame, one row per tick, with the columns of a recording
        (``t_s``, ``xd_m``, ``xd_dot_m_s``, then ``"<supply>.<signal>"``). Imports pandas lazily."""
        import pandas as pd  # optional dependency (python3-pandas)

        return pd.DataFrame({c: self.column(c) for c in self.columns})

    def __repr__(self) -> str:
        return "<ehss.Result %s %s ticks=%d ok=%s %s>" % (self.metrics.get("experiment"), self.supplies,
                                                           self.ticks, self.ok, self.state)


def run(experiment: PathLike = "harmonic", params: Optional[Mapping[str, ParamValue]] = None,
        supplies: Union[str, Sequence[str]] = SUPPLIES, controller: str = "absmc",
        profile: Optional[str] = None, integrator: str = "rk4", signals: bool = True) -> Result:
    """Run an experiment on the simulated rig, as ``ehss-cli run EXPERIMENT --json``.

    experiment: a built-in id (``ehss.experiments()``) or the path of an experiment JSON file
    (or a CSV reference). params: ``{key: value}`` in SI units (``ehss.parameters()``), applied
    after the experiment's own values and the profile, like ``--set``. supplies: lanes run in
    lockstep (``"all"`` or any of ``fixed``, ``vspc``, ``load_sensing``). controller: ``absmc``,
    ``smc`` or ``pid``. profile: ``reference`` or ``nonideal`` (None: the experiment's).
    integrator: ``rk4`` or ``cvode``. signals: keep every tick's signals (``result.signals``,
    ``to_dataframe()``); False runs exactly as the CLI does, metrics only, without the copy of
    the samples. Raises ValueError on bad input, KeyboardInterrupt on Ctrl-C.
    """
    return Result(_ehss.run(_experiment_name(experiment), _sets(params), _supplies(supplies), controller,
                            profile, integrator, bool(signals)))


class SweepResult:
    """A parameter study: ``document`` (the object of ``ehss-cli sweep --json``), its ``points``
    and, when the document has one, its ``pareto`` summary."""

    def __init__(self, document: Dict[str, Any]) -> None:
        self.document: Dict[str, Any] = document
        self.points: List[Dict[str, Any]] = document["points"]
        self.pareto: Optional[Dict[str, Any]] = document.get("pareto")
        self.missing: List[int] = document.get("missing", [])

    def to_dataframe(self) -> Any:
        """A pandas DataFrame, one row per point and supply: ``index``, the swept values,
        ``supply`` and that supply's figures (energy_J, rms_error_m, ...), ``saving_vs_fixed``."""
        import pandas as pd  # optional dependency (python3-pandas)

        rows = []
        for p in self.points:
            for supply, figures in p.get("supplies", {}).items():
                row: Dict[str, Any] = {"index": p["index"]}
                row.update(p.get("values", {}))
                row["supply"] = supply
                row["ok"] = p.get("ok")
                for k, v in figures.items():
                    if not isinstance(v, (dict, list)):
                        row[k] = v
                saving = p.get("saving_vs_fixed") or {}
                row["saving_vs_fixed"] = 0.0 if supply == "fixed" else saving.get(supply)
                rows.append(row)
        return pd.DataFrame(rows)

    def __repr__(self) -> str:
        return "<ehss.SweepResult %s points=%d>" % (self.document.get("experiment"), len(self.points))


def _axis_text(spec: Any) -> str:
    """A grid axis or a distribution as ``--param KEY=SPEC`` spells it: a string is taken as
    it is (``"0.5:1.0:0.05"``, ``"normal(0.86,0.03)"``); numbers become a list ``"0.6,0.7"``."""
    if isinstance(spec, str):
        return spec
    try:
        values = [float(v) for v in spec]
    except TypeError:
        values = [float(spec)]
    return ",".join(repr(v) for v in values)


def sweep(experiment: PathLike = "harmonic", grid: Optional[Mapping[str, Any]] = None, jobs: int = 1,
          samples: int = 0, seed: Optional[int] = None, params: Optional[Mapping[str, ParamValue]] = None,
          supplies: Union[str, Sequence[str]] = SUPPLIES, controller: str = "absmc",
          profile: Optional[str] = None, integrator: str = "rk4",
          shard: Optional[Tuple[int, int]] = None, client: Any = None) -> SweepResult:
    """A parameter study, as ``ehss-cli sweep EXPERIMENT --param KEY=SPEC ... --json``.

    grid: ``{key: values}`` with one or two keys for a grid (a list or numpy array of values, or
    ``"START:STOP:STEP"``), or any number of distributions ``"normal(MEAN,SD)"`` /
    ``"uniform(LO,HI)"`` with ``samples`` (and ``seed``, default 1) for Monte Carlo. jobs:
    parallel runs (results do not depend on it). shard: ``(I, N)`` runs the points with
    index % N == I-1. The other arguments are those of :func:`run`. Raises ValueError on bad
    input; Ctrl-C stops starting points, waits for the running ones and raises KeyboardInterrupt.

    client: a ``dask.distributed.Client``: the study is split into N = min(points, 4 x the
    cluster's worker threads) shards, each a task running ``sweep(..., shard=(I, N), jobs=jobs)``
    on a worker, and the shard documents are merged (:func:`merge`): the points equal those of
    the local sweep exactly (only ``shard`` says how it was split). The workers import ehss
    themselves: their PYTHONPATH must hold the package (``build/ci/python`` of a build tree, or
    the installed .deb), and an experiment file's path must be readable on every worker. The
    inputs are checked locally before any task is submitted (ValueError); a worker's error is
    raised here; Ctrl-C cancels the tasks and raises KeyboardInterrupt.
    """
    if not grid:
        raise ValueError("sweep: grid needs at least one parameter, e.g. {'vspc.alpha': [0.6, 0.7, 0.8]}")
    axes = [(str(k), _axis_text(v)) for k, v in grid.items()]
    args = (_experiment_name(experiment), axes, int(samples), seed, int(jobs), _sets(params),
            _supplies(supplies), controller, profile, integrator)
    if client is None:
        return SweepResult(_ehss.sweep(*args, shard))
    return SweepResult(_dask_sweep(client, args, shard))


def _check_client(client: Any) -> None:
    """TypeError unless client is a dask.distributed.Client (ImportError names the package)."""
    try:
        from distributed import Client
    except ImportError as e:
        raise ImportError("ehss.sweep(client=...) needs dask.distributed (Debian python3-distributed): %s" % e) from e
    if not isinstance(client, Client):
        raise TypeError("sweep: client must be a dask.distributed.Client (or None for a local sweep), got %s"
                        % type(client).__name__)
    if client.status != "running":
        raise ValueError("sweep: the dask client is %r, not running (closed or not connected)" % client.status)


def _dask_sweep(client: Any, args: Tuple[Any, ...], shard: Optional[Tuple[int, int]]) -> Dict[str, Any]:
    """The study of sweep(..., client=client): shards as Dask tasks, merged here."""
    _check_client(client)
    if shard is not None:
        raise ValueError("sweep: shard and client exclude each other (the client splits the study into shards)")
    # Every input and point checked here, as the local sweep checks them, before any task.
    total = int(_ehss.sweep_points(*args))
    threads = sum(client.nthreads().values())
    if threads < 1:
        raise ValueError("sweep: the dask cluster has no worker (client.nthreads() is empty)")
    count = max(1, min(total, 4 * threads))
    futures = [client.submit(_sweep_shard, args, (i, count), pure=False) for i in range(1, count + 1)]
    try:
        # Polled every 50 ms, as the local engine calls are (Interruptible.h), so Ctrl-C is seen
        # at once; the first failed task ends the wait (gather raises its error).
        while not all(f.done() for f in futures):
            if any(f.status == "error" for f in futures):
                break
            time.sleep(0.05)
        docs = client.gather(futures)
    except BaseException:
        client.cancel(futures)  # Ctrl-C or a failed task: nothing keeps running for this study
        raise
    return merge(docs, names=["dask shard %d/%d" % (i, count) for i in range(1, count + 1)]).document


def _sweep_shard(args: Tuple[Any, ...], shard: Tuple[int, int]) -> Dict[str, Any]:
    """One Dask task: the shard's sweep document (runs on a worker, which imports ehss)."""
    return _ehss.sweep(*args, shard)


def merge(documents: Sequence[Any], names: Optional[Sequence[str]] = None) -> SweepResult:
    """Merges the shards of one study, as ``ehss-cli merge SHARD.json... --json``.

    documents: sweep documents (dicts), SweepResults (``sweep(..., shard=(I, N))``) or paths of
    ``ehss-cli sweep --shard I/N --json`` files. names: how errors name each document (default:
    the path, or "document K"). The result's ``missing`` lists the indices no shard holds; the
    Pareto summary is recomputed. Raises ValueError for documents of different studies or
    points that disagree.
    """
    texts, labels = [], []
    for k, d in enumerate(documents):
        if isinstance(d, SweepResult):
            d = d.document
        if isinstance(d, (str, os.PathLike)):
            path = os.fspath(d)
            try:
                with open(path, encoding="utf-8") as f:
                    texts.append(f.read())
            except OSError as e:
                raise ValueError("%s: cannot read (%s)" % (path, e.strerror)) from None
            labels.append(path)
        elif isinstance(d, Mapping):
            texts.append(json.dumps(d, allow_nan=False))
            labels.append("document %d" % (k + 1))
        else:
            raise TypeError("merge: a document is a dict, a SweepResult or a path, got %s" % type(d).__name__)
    if names is not None:
        labels = [str(n) for n in names]
    return SweepResult(_ehss.merge(texts, labels))


class FitResult:
    """A rig calibration: ``document`` (the object of ``ehss-cli fit --json``) and views of it.

    ``values`` (key -> fitted value, SI), ``intervals`` (key -> (lo, hi), the 95 % interval),
    ``stderr`` (key -> standard error, None if not determined), ``identifiable`` (key -> bool),
    ``parameters`` (the document's list: key, unit, start, value, lo, hi, ci95, note, ...),
    ``cost_before``/``cost_after``, ``residuals`` / ``validation`` (per recording lane: RMS of
    model - measured per signal before and after, SI), ``converged``, ``interrupted``,
    ``reason``, and ``parameter_file`` (the fitted values as ``fit --out`` writes them).
    """

    def __init__(self, raw: Dict[str, Any]) -> None:
        self.document: Dict[str, Any] = raw["document"]
        self.parameter_file: Dict[str, float] = raw["parameter_file"]
        d = self.document
        self.parameters: List[Dict[str, Any]] = d["parameters"]
        self.values: Dict[str, float] = {p["key"]: p["value"] for p in self.parameters}
        self.intervals: Dict[str, Tuple[float, float]] = {p["key"]: (p["ci95"][0], p["ci95"][1])
                                                          for p in self.parameters}
        self.stderr: Dict[str, Optional[float]] = {p["key"]: p["stderr"] for p in self.parameters}
        self.identifiable: Dict[str, bool] = {p["key"]: bool(p["identifiable"]) for p in self.parameters}
        self.units: Dict[str, str] = {p["key"]: p["unit"] for p in self.parameters}
        self.cost_before: float = d["cost_before"]
        self.cost_after: float = d["cost_after"]
        self.residuals: List[Dict[str, Any]] = d["residuals"]
        self.validation: List[Dict[str, Any]] = d.get("validation", [])
        self.converged: bool = bool(d["converged"])
        self.interrupted: bool = bool(d["interrupted"])
        self.reason: str = d["reason"]

    def save(self, path: PathLike) -> None:
        """Writes the fitted values as a parameter file (``fit --out``: ``run --params``, the
        virtual rig, the GUI), whole or not at all (a temporary file renamed)."""
        path = os.fspath(path)
        tmp = "%s.tmp-%d" % (path, os.getpid())
        try:
            with open(tmp, "w", encoding="utf-8") as f:
                f.write(json.dumps(self.parameter_file, indent=2) + "\n")
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)

    def __repr__(self) -> str:
        vals = ", ".join("%s=%.5g" % kv for kv in self.values.items())
        return "<ehss.FitResult %s converged=%s>" % (vals, self.converged)


def _fit_keys(fit: Union[str, Sequence[str], Mapping[str, Any]]) -> List[str]:
    """``fit=`` as the ``--fit KEY[=LO:HI]`` texts: a key, keys, or {key: None | (lo, hi)}."""
    if isinstance(fit, str):
        return [fit]
    if isinstance(fit, Mapping):
        out = []
        for key, bounds in fit.items():
            if bounds is None:
                out.append(str(key))
                continue
            try:
                lo, hi = bounds
                out.append("%s=%r:%r" % (key, float(lo), float(hi)))
            except (TypeError, ValueError):
                raise ValueError("fit %s = %r: bounds are (LO, HI) in the parameter's SI unit, or None for "
                                 "nominal/3..nominal*3" % (key, bounds)) from None
        return out
    return [str(k) for k in fit]


def _paths(paths: Union[PathLike, Sequence[PathLike]]) -> List[str]:
    """One path or several, as a list of str."""
    if isinstance(paths, (str, os.PathLike)):
        return [os.fspath(paths)]
    return [os.fspath(p) for p in paths]


def fit(recordings: Union[PathLike, Sequence[PathLike]], fit: Union[str, Sequence[str], Mapping[str, Any]],
        lanes: Optional[Union[str, Sequence[str]]] = None, signals: Union[str, Sequence[str]] = ("x", "p1", "p2", "ps"),
        weights: Optional[Mapping[str, float]] = None, window_s: float = 0.5,
        command_delay_ms: Optional[float] = None, method: str = "local", max_evals: int = 0, jobs: int = 0,
        params_file: Optional[PathLike] = None, params: Optional[Mapping[str, ParamValue]] = None,
        start: str = "recording", validate: Union[PathLike, Sequence[PathLike]] = (),
        integrator: str = "rk4") -> FitResult:
    """Rig calibration, as ``ehss-cli fit RECORDING... --fit KEY[=LO:HI]... --json``.

    recordings: one or more recordings (``run --record`` CSV/MAT, the GUI's rig recordings); they
    share one parameter vector. fit: the parameters to estimate: a key, a list of keys, or
    ``{key: (lo, hi)}`` (SI; None: nominal/3..nominal*3 within the range) -- ``--fit``. lanes:
    supplies to use (``--lane``; default every lane). signals: compared signals of x, v, p1, p2,
    ps (``--signals``). weights: ``{signal: weight}`` (``--weights``). window_s: window length
    (``--window``, 0.01..60 s). command_delay_ms: the rig's command delay (``--command-delay``;
    None: one sample on hardware lanes, 0 on simulated ones). method: ``local`` (BOBYQA) or
    ``global`` (CRS2 then BOBYQA). max_evals: cost evaluations (0: the default). jobs: threads
    (0: every core; the result does not depend on it). params_file / params: applied on top of
    the first recording's parameters (``--params``, ``--set``). start: ``recording`` (fitted keys
    start from the model above) or ``nominal`` (from their defaults). validate: recordings only
    evaluated with the start and the fitted model (``--validate``). integrator: ``rk4`` or
    ``cvode``. Releases the GIL; raises ValueError with the CLI's message on bad input (file,
    key, value, unit, range), KeyboardInterrupt on Ctrl-C. A fit that does not converge is
    returned (``converged`` False, ``reason``), as the CLI prints it with exit code 1.
    """
    if isinstance(signals, str):
        signal_text = signals
    else:
        signal_text = ",".join(str(s) for s in signals)
    w = []
    for k, v in (weights or {}).items():
        try:
            w.append((str(k), float(v)))
        except (TypeError, ValueError):
            raise ValueError("weights %s = %r: not a number" % (k, v)) from None
    lane_list = [] if lanes is None else _supplies(lanes)
    raw = _ehss.fit(_paths(recordings), _fit_keys(fit), lane_list, signal_text, w, float(window_s),
                    None if command_delay_ms is None else float(command_delay_ms), method, int(max_evals),
                    int(jobs), None if params_file is None else os.fspath(params_file), _sets(params), start,
                    _paths(validate) if validate else [], integrator)
    return FitResult(raw)


def replay(path: PathLike) -> Dict[str, Any]:
    """Paper-style energies of all three supplies from a recording (``run --record``), the
    object of ``ehss-cli replay FILE --json``."""
    return _ehss.replay(os.fspath(path))


def load_recording(path: PathLike) -> Dict[str, Any]:
    """A recording (CSV or MAT) read back: ``header`` (dict), ``columns`` (name -> float64
    array, one value per row), ``units`` (name -> SI unit) and ``complete`` (False for a
    recording cut short)."""
    return _ehss.load_recording(os.fspath(path))
