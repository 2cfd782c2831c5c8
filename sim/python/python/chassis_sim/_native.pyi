"""The compiled module under the ``chassis_sim`` package: plain data in and out. Use the
package's functions (``chassis_sim.run`` and the rest), which wrap these.

A controller passed to :func:`run` is any object with ``update(obs) -> dict``:

``obs`` (a dict, units in the names): ``time_s``, ``dt_s`` (the control period),
``speed_m_s``, ``articulation_rad``, ``front`` and ``rear`` (each ``roll_rad``, ``pitch_rad``,
``roll_rate_rad_s``, ``pitch_rate_rad_s``; roll positive with the left side up),
``index_whole``, ``index_front``, ``index_rear`` (the paper's index, > 0 stable),
``edge_gamma_downhill_rad``, ``edge_gamma_uphill_rad`` (each side's weakest polygon edge as
γ), ``turn_curvature_1_m``, and lists of six in ``CYLINDERS`` order: ``cylinder_length_m``,
``cylinder_rate_m_s``, ``leg_swing_rad``, ``cylinder_min_length_m``,
``cylinder_max_length_m``; ``slope_rad``, ``heading_off_contour_rad`` (the rear frame's
heading off the slope's contour, 0..π/2), ``uphill_side`` (``"left"``/``"right"``, the side
facing up the slope now),
``wheel_load_n`` (six in ``WHEELS`` order, or None).

The command (a dict, or a dataclass of these fields): ``cylinders`` (a dict by cylinder name,
or a list of six, each ``"hold"``/None or one of ``{"length_m": x}``, ``{"rate_m_s": x}``,
``{"swing_rad": x}``; a cylinder left out holds), ``speed_limit_m_s`` (a float or None),
``signals`` (the values of ``signal_names()``, logged as time-series columns).

Optional on the object: ``name`` (str), ``signal_names()`` (list of str), ``reset()``.
A command that cannot be read (a NaN or an infinity among its numbers included) ends the run
as failed, naming the key; so does an exception in ``update``, with its traceback.
"""

from typing import Any, Optional, Sequence

__version__: str
CYLINDERS: tuple[str, str, str, str, str, str]
WHEELS: tuple[str, str, str, str, str, str]

class ChassisSimError(Exception):
    """An error of the simulator; the message is the command line's."""

    file: Optional[str]
    problems: list[dict[str, str]]

class InputError(ChassisSimError):
    """Bad input (exit code 2 on the command line)."""

def run(
    scenario: Optional[str] = None,
    *,
    text: Optional[str] = None,
    source: Optional[str] = None,
    set: Sequence[str] = ...,
    out: Optional[str] = None,
    rrd: Optional[str] = None,
    controller: Any = None,
) -> dict[str, Any]:
    """One run; returns ``summary_json``, ``verdict``, ``warnings``, ``columns``, ``rows`` and
    ``values`` (the time series as little-endian f64, row after row)."""

def sweep(
    file: str, out: str, *, jobs: Optional[int] = None, progress: bool = True
) -> tuple[str, list[str]]:
    """A sweep into ``out``; returns ``results.csv``'s path and the files written."""

def check(
    paths: Sequence[str], report: str, *, jobs: Optional[int] = None, progress: bool = False
) -> str:
    """The regression harness; returns ``check.json``'s text."""

def kinematics(
    chassis: Optional[str] = None,
    *,
    pose: Sequence[str] = ...,
    slope_deg: float = 0.0,
    uphill: str = "left",
) -> str:
    """``chassis-sim kinematics --json``'s text."""

def static(
    chassis: Optional[str] = None,
    *,
    slope_deg: float = 30.0,
    articulation_deg: float = 30.0,
    uphill: str = "left",
    turn: str = "uphill",
) -> str:
    """``chassis-sim static --json``'s text."""
