"""The six wheel-legged forest chassis simulator, from Python.

The same simulator as the ``chassis-sim`` command line, in the interpreter: a run of a scenario
(a file, a shipped scenario's name such as ``"paper/drive_turn_30deg_9ms"``, TOML text or a
dict), its summary (the keys of ``summary.json``), its verdict (the terminal's text), its time
series as a ``pandas.DataFrame`` (units in the column names), sweeps as DataFrames, the
regression harness, the kinematics and the paper's quasi-static analysis as plain data, and
controllers written in Python in the loop::

    import chassis_sim
    run = chassis_sim.run("paper/drive_turn_30deg_9ms")
    print(run.verdict)
    run.timeseries.plot(x="time_s", y="min_index_polygon")

Errors are the command line's: bad input raises :class:`InputError` (``file`` and
``problems`` by key where the error lists them); a run that cannot be carried out raises
:class:`ChassisSimError`. A run that starts and then fails (diverges, or its Python controller
raises) is not an exception: its ``summary["status"]`` is ``"failed"`` and
``summary["failure"]`` says why, with the traceback. The step loop runs with the interpreter
released; Ctrl-C stops it and raises ``KeyboardInterrupt``, leaving an output folder as it was.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import sys
import tempfile
import warnings
from array import array
from pathlib import Path
from typing import Any, Iterable, Mapping, Optional, Sequence, Union

from . import _native
from ._native import CYLINDERS, WHEELS, ChassisSimError, InputError, __version__
from .pid import Pid, PidController, PidGains

__all__ = [
    "CYLINDERS",
    "WHEELS",
    "ChassisSimError",
    "InputError",
    "Pid",
    "PidController",
    "PidGains",
    "Run",
    "check",
    "kinematics",
    "run",
    "static",
    "sweep",
    "__version__",
]

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]
Overrides = Union[Mapping[str, Any], Sequence[str], None]


def _toml_value(v: Any, key: str) -> str:
    """A Python value as a TOML literal (the right-hand side of ``--set KEY=VALUE``)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        # A TOML basic string: JSON's escapes are TOML's.
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, os.PathLike):
        return json.dumps(os.fspath(v), ensure_ascii=False)
    if isinstance(v, Mapping):
        items = ", ".join(
            f"{json.dumps(str(k))} = {_toml_value(x, f'{key}.{k}')}" for k, x in v.items()
        )
        return "{" + items + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x, key) for x in v) + "]"
    raise InputError(f"{key}: {type(v).__name__} has no TOML form")


def _toml_document(table: Mapping[str, Any]) -> str:
    """A scenario given as a dict, as TOML text: scalars first, then one table per section."""
    lines: list[str] = []
    sections: list[tuple[str, Mapping[str, Any]]] = []

    def emit(prefix: str, t: Mapping[str, Any]) -> None:
        for k, v in t.items():
            if not isinstance(k, str):
                raise InputError(f"{prefix or 'scenario'}: key {k!r} is not a str")
            if v is None:
                raise InputError(f"{prefix + '.' if prefix else ''}{k}: None has no TOML form")
            if isinstance(v, Mapping):
                sections.append((f"{prefix}.{k}" if prefix else k, v))
            else:
                lines.append(f"{json.dumps(k)} = {_toml_value(v, k)}")

    emit("", table)
    while sections:
        name, t = sections.pop(0)
        lines.append("")
        lines.append("[" + ".".join(json.dumps(p) for p in name.split(".")) + "]")
        nested: list[tuple[str, Mapping[str, Any]]] = []
        for k, v in t.items():
            if v is None:
                raise InputError(f"{name}.{k}: None has no TOML form")
            if isinstance(v, Mapping):
                nested.append((f"{name}.{k}", v))
            else:
                lines.append(f"{json.dumps(str(k))} = {_toml_value(v, f'{name}.{k}')}")
        sections[:0] = nested
    return "\n".join(lines) + "\n"


def _overrides(set: Overrides) -> list[str]:
    """``--set`` overrides from a dict (key path to value) or a list of ``KEY=VALUE`` strings."""
    if set is None:
        return []
    if isinstance(set, Mapping):
        return [f"{k}={_toml_value(v, k)}" for k, v in set.items()]
    if isinstance(set, str):
        return [set]
    return [str(s) for s in set]


def _frame(columns: list[str], rows: int, values: bytes) -> Any:
    """The time series as a DataFrame, or a dict of arrays without pandas."""
    width = len(columns)
    try:
        import numpy as np

        data = np.frombuffer(values, dtype="<f8").reshape(rows, width)
        try:
            import pandas as pd
        except ImportError:
            return {c: data[:, i].copy() for i, c in enumerate(columns)}
        return pd.DataFrame(data.copy(), columns=columns)
    except ImportError:
        flat = array("d")
        flat.frombytes(values)
        if sys.byteorder == "big":
            flat.byteswap()
        return {c: flat[i::width] for i, c in enumerate(columns)}


@dataclasses.dataclass
class Run:
    """One finished run.

    Attributes:
        summary: the run's summary, the keys and values of ``summary.json``.
        verdict: the run in words, as ``chassis-sim run`` prints it (without the ``files`` line
            when the run kept no output folder).
        timeseries: one row per logged step, the columns of ``timeseries.csv`` (units in the
            names) with the same values: a ``pandas.DataFrame``, or a dict of numpy arrays
            (of ``array('d')`` without numpy) when pandas is not installed.
        warnings: what is doubtful about the controller on this machine and slope.
        out: the output folder, or None when none was asked for.
    """

    summary: dict
    verdict: str
    timeseries: Any
    warnings: list
    out: Optional[Path]

    @property
    def result_hash(self) -> str:
        """The hash of every value of the time series: the same run gives the same hash."""
        return self.summary["result_hash"]

    @property
    def status(self) -> str:
        """``"completed"`` or ``"failed"`` (see ``summary["failure"]``)."""
        return self.summary["status"]

    def __repr__(self) -> str:
        lines = self.verdict.splitlines() + ["", ""]
        return f"<chassis_sim.Run {lines[0]}: {lines[1]}>"


def run(
    scenario: Optional[ScenarioLike] = None,
    set: Overrides = None,
    out: Union[str, "os.PathLike[str]", None] = None,
    rrd: Union[str, "os.PathLike[str]", None] = None,
    controller: Any = None,
) -> Run:
    """Run a scenario, as ``chassis-sim run`` does.

    Args:
        scenario: a scenario file, the name of a shipped one (``"paper/drive_turn_30deg_5ms"``),
            TOML text (a str holding a newline or ``=``), or a dict of the scenario's tables;
            None for the embedded default (the paper's 30° articulation at 9 m/s on a 30°
            slope). Relative paths inside text or a dict are read from the current folder.
        set: overrides, as ``{"manoeuvre.speed_m_s": 5.0}`` or ``["manoeuvre.speed_m_s=5.0"]``
            (the command line's ``--set``).
        out: a folder for ``timeseries.csv``, ``summary.json`` and ``scenario.toml``, replaced
            whole when the run ends; None keeps nothing on disk.
        rrd: save a recording for the Rerun viewer to this file.
        controller: a controller written in Python, in the loop in place of the scenario's:
            any object with ``update(obs) -> dict``; see :class:`PidController` for one, and
            ``help(chassis_sim._native)`` for the observation and command.

    Returns:
        The :class:`Run`.

    Raises:
        InputError: the scenario, an override, the chassis or the controller's configuration
            is refused (the command line's message).
        ChassisSimError: the run could not be carried out (an output folder or recording that
            cannot be written).
        KeyboardInterrupt: Ctrl-C while it ran.
    """
    kwargs: dict[str, Any] = {"set": _overrides(set)}
    if isinstance(scenario, Mapping):
        kwargs["text"] = _toml_document(scenario)
        kwargs["source"] = "(scenario dict)"
        path = None
    elif isinstance(scenario, str) and ("\n" in scenario or "=" in scenario):
        kwargs["text"] = scenario
        kwargs["source"] = "(scenario text)"
        path = None
    else:
        path = None if scenario is None else os.fspath(scenario)
    if out is not None:
        kwargs["out"] = os.fspath(out)
    if rrd is not None:
        kwargs["rrd"] = os.fspath(rrd)
    if controller is not None:
        kwargs["controller"] = controller
    r = _native.run(path, **kwargs)
    for w in r["warnings"]:
        warnings.warn(w, stacklevel=2)
    return Run(
        summary=json.loads(r["summary_json"]),
        verdict=r["verdict"],
        timeseries=_frame(r["columns"], r["rows"], r["values"]),
        warnings=list(r["warnings"]),
        out=None if out is None else Path(out),
    )


def _read_csv(path: Path) -> Any:
    try:
        import pandas as pd
    except ImportError:
        import csv

        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    return pd.read_csv(path)


def sweep(
    file: Union[str, "os.PathLike[str]"],
    out: Union[str, "os.PathLike[str]"],
    jobs: Optional[int] = None,
    progress: bool = True,
) -> Any:
    """Run a sweep file (``*.sweep.toml``, or a shipped one's name) into ``out``, as
    ``chassis-sim sweep`` does: resumed if ``out`` holds an interrupted run of it.

    Returns ``results.csv`` (a row per case) as a DataFrame, or a list of dicts without pandas;
    ``out`` also holds ``summary.md`` and the stability map ``map.png``. Ctrl-C starts no further
    case: the running ones finish and are recorded, and ``KeyboardInterrupt`` is raised; the same
    call again goes on where it stopped.
    """
    results, _files = _native.sweep(os.fspath(file), os.fspath(out), jobs=jobs, progress=progress)
    return _read_csv(Path(results))


def check(
    paths: Union[str, "os.PathLike[str]", Iterable[Union[str, "os.PathLike[str]"]]] = "scenarios",
    report: Union[str, "os.PathLike[str]", None] = None,
    jobs: Optional[int] = None,
    progress: bool = False,
) -> list:
    """The regression harness, as ``chassis-sim check`` runs it: every scenario with an
    ``[expect]`` table under ``paths`` (files, folders or shipped names).

    Returns one dict per scenario, as ``check.json`` has them (``passed``, each check with its
    bound and margin, the golden trace). ``report`` keeps ``check.json``, ``check.xml`` and
    each run's folder; None keeps nothing.
    """
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    paths = [os.fspath(p) for p in paths]
    if report is None:
        with tempfile.TemporaryDirectory(prefix="chassis-sim-check-") as tmp:
            text = _native.check(paths, tmp, jobs=jobs, progress=progress)
    else:
        text = _native.check(paths, os.fspath(report), jobs=jobs, progress=progress)
    return json.loads(text)["scenarios"]


def kinematics(
    chassis: Union[str, "os.PathLike[str]", None] = None,
    pose: Optional[Mapping[str, float]] = None,
    slope_deg: float = 0.0,
    uphill: str = "left",
) -> dict:
    """The machine at one pose, as ``chassis-sim kinematics --json`` gives it: wheel centres,
    tyre contacts, cylinder lengths, CMs, support polygon, the paper's index, and the
    level-ground tyre loads (free rolling and parked). ``pose`` maps angle names to degrees
    (``{"articulation_deg": 20, "rear_deg": 5}``); the rest stays nominal."""
    settings = [f"{k}={v!r}" for k, v in (pose or {}).items()]
    return json.loads(
        _native.kinematics(
            None if chassis is None else os.fspath(chassis),
            pose=settings,
            slope_deg=float(slope_deg),
            uphill=uphill,
        )
    )


def static(
    chassis: Union[str, "os.PathLike[str]", None] = None,
    slope_deg: float = 30.0,
    articulation_deg: float = 30.0,
    uphill: str = "left",
    turn: str = "uphill",
) -> dict:
    """The paper's section 3 analysis, as ``chassis-sim static --json`` gives it: for each
    articulation angle the static index and the quasi-static speeds at which a steady turn
    tips the machine."""
    return json.loads(
        _native.static(
            None if chassis is None else os.fspath(chassis),
            slope_deg=float(slope_deg),
            articulation_deg=float(articulation_deg),
            uphill=uphill,
            turn=turn,
        )
    )
