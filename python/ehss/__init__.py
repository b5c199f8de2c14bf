"""EHSS Lab's engine from Python: runs, sweeps and recordings, as ``ehss-cli`` offers them.

The package wraps the core's run session and sweep engine (the compiled module ``_ehss``);
results equal the CLI's for the same inputs (``ehss-cli run --json``, ``sweep --json``,
``replay --json``). Every engine call releases the GIL, so Python threads run in parallel; bad
input raises ``ValueError`` with the CLI's message (key, value, unit, range); Ctrl-C stops a
run or a sweep cleanly and raises ``KeyboardInterrupt``.

From a build tree: ``PYTHONPATH=build/ci/python /usr/bin/python3 -c 'import ehss'``.
"""
from __future__ import annotations

import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

from . import _ehss

__all__ = ["parameters", "experiments", "signals", "run", "sweep", "replay", "load_recording",
           "Result", "SweepResult", "SUPPLIES"]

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
        return "<ehss.Result %s %s ticks=%d ok=%s>" % (self.metrics.get("experiment"), self.supplies,
                                                        self.ticks, self.ok)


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
          shard: Optional[Tuple[int, int]] = None) -> SweepResult:
    """A parameter study, as ``ehss-cli sweep EXPERIMENT --param KEY=SPEC ... --json``.

    grid: ``{key: values}`` with one or two keys for a grid (a list or numpy array of values, or
    ``"START:STOP:STEP"``), or any number of distributions ``"normal(MEAN,SD)"`` /
    ``"uniform(LO,HI)"`` with ``samples`` (and ``seed``, default 1) for Monte Carlo. jobs:
    parallel runs (results do not depend on it). shard: ``(I, N)`` runs the points with
    index % N == I-1. The other arguments are those of :func:`run`. Raises ValueError on bad
    input; Ctrl-C stops starting points, waits for the running ones and raises KeyboardInterrupt.
    """
    if not grid:
        raise ValueError("sweep: grid needs at least one parameter, e.g. {'vspc.alpha': [0.6, 0.7, 0.8]}")
    axes = [(str(k), _axis_text(v)) for k, v in grid.items()]
    doc = _ehss.sweep(_experiment_name(experiment), axes, int(samples), seed, int(jobs), _sets(params),
                      _supplies(supplies), controller, profile, integrator, shard)
    return SweepResult(doc)


def replay(path: PathLike) -> Dict[str, Any]:
    """Paper-style energies of all three supplies from a recording (``run --record``), the
    object of ``ehss-cli replay FILE --json``."""
    return _ehss.replay(os.fspath(path))


def load_recording(path: PathLike) -> Dict[str, Any]:
    """A recording (CSV or MAT) read back: ``header`` (dict), ``columns`` (name -> float64
    array, one value per row), ``units`` (name -> SI unit) and ``complete`` (False for a
    recording cut short)."""
    return _ehss.load_recording(os.fspath(path))
