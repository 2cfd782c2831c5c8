"""The simulator's PID anti-rollover controller written in Python: the same arithmetic, in the
same order, as ``controllers::pid`` (``[controller] type = "pid"``), so a run under it is
bit-identical to the built-in one. A starting point for controllers of your own: it shows the
observation it reads and the command it answers.

The core computes ``u = P + I + D`` on ``e = r - y``: ``P = kp e``; ``I`` integrates
``ki e dt`` but not while the output is saturated and ``e`` would push it further, and never
leaves the output limits; ``D`` acts on the measurement through a first-order filter
``tf dD/dt + D = -kd dy/dt`` (backward Euler), zero on the first tick; the output is clipped to
its limits, then its change per tick to ``rate_limit_per_s * dt``.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Optional, Sequence

from ._native import CYLINDERS

_SIGNALS = ["error", "p", "i", "d", "u_raw", "u", "saturated"]


def _clamp(x: float, lo: float, hi: float) -> float:
    # Rust's f64::clamp.
    if x < lo:
        return lo
    if x > hi:
        return hi
    return x


@dataclasses.dataclass(frozen=True)
class PidGains:
    kp: float = 0.2
    ki: float = 0.05
    kd: float = 0.01
    derivative_filter_s: float = 0.02
    output_min: float = -0.1
    output_max: float = 0.1
    rate_limit_per_s: float = 1.0


class Pid:
    """The signal-level core."""

    def __init__(self, gains: PidGains):
        self.gains = gains
        self.reset()

    def reset(self) -> None:
        self.integral = 0.0
        self.derivative = 0.0
        self.previous_measurement: Optional[float] = None
        self.previous_output = 0.0

    def _limit(self, raw: float, dt: float) -> float:
        g = self.gains
        clipped = _clamp(raw, g.output_min, g.output_max)
        if dt == 0.0 or math.isinf(g.rate_limit_per_s):
            return clipped
        step = g.rate_limit_per_s * dt
        prev = self.previous_output
        return _clamp(clipped, prev - step, prev + step)

    def update(self, r: float, y: float, dt: float) -> dict:
        """One update; returns the parts (error, p, i, d, raw, output, saturated)."""
        g = self.gains
        dt = dt if (math.isfinite(dt) and dt > 0.0) else 0.0
        error = r - y
        p = g.kp * error
        tf = g.derivative_filter_s
        if self.previous_measurement is not None and tf + dt > 0.0:
            self.derivative = (tf * self.derivative - g.kd * (y - self.previous_measurement)) / (
                tf + dt
            )
        d = self.derivative
        lo, hi = min(g.output_min, 0.0), max(g.output_max, 0.0)
        i = _clamp(self.integral + g.ki * error * dt, lo, hi)
        raw = p + i + d
        output = self._limit(raw, dt)
        if output != raw and (raw - output) * error > 0.0:
            # Saturated and the error pushes further: hold the integral (anti-windup).
            i = self.integral
            raw = p + i + d
            output = self._limit(raw, dt)
        self.integral = i
        self.previous_measurement = y
        self.previous_output = output
        return {"error": error, "p": p, "i": i, "d": d, "raw": raw, "output": output,
                "saturated": output != raw}


class PidController:
    """PID on the whole machine's stability index, output as a differential cylinder rate on
    the rear and front legs (the downhill one extends, the uphill one retracts), the bogies
    kept at their attitude to the front frame: the built-in ``type = "pid"`` with
    ``measurement = "index_whole"`` and ``output = "rate_m_s"``."""

    name = "pid"

    def __init__(self, target: float = 0.5, gains: PidGains = PidGains(),
                 groups: Sequence[str] = ("rear", "front"), level_bogies: bool = True):
        self.target = target
        self.pid = Pid(gains)
        self.groups = list(groups)
        self.level_bogies = level_bogies
        self.reset()

    def signal_names(self) -> list:
        return [f"pid.{n}" for n in _SIGNALS]

    def reset(self) -> None:
        self.pid.reset()
        self.last = {"error": 0.0, "p": 0.0, "i": 0.0, "d": 0.0, "raw": 0.0, "output": 0.0,
                     "saturated": False}
        self.neutral_swing: Optional[list] = None

    def _signals(self) -> list:
        s = self.last
        return [s["error"], s["p"], s["i"], s["d"], s["raw"], s["output"],
                1.0 if s["saturated"] else 0.0]

    def update(self, obs: dict) -> dict:
        # The index, oriented so that e = r - y is positive when less stable than wanted.
        r, y = 1.0 * self.target, 1.0 * obs["index_whole"]
        cylinders: dict = {}
        if self.neutral_swing is None:
            self.neutral_swing = list(obs["leg_swing_rad"])
        if self.level_bogies:
            for side in ("left", "right"):
                front = CYLINDERS.index(f"front_{side}")
                bogie = CYLINDERS.index(f"bogie_{side}")
                target = (self.neutral_swing[bogie] + self.neutral_swing[front]
                          - obs["leg_swing_rad"][front])
                cylinders[f"bogie_{side}"] = {"swing_rad": target}
        if not math.isfinite(y):
            # Nothing sensible to regulate on; hold rather than poison the state.
            return {"cylinders": cylinders, "signals": self._signals()}
        self.last = self.pid.update(r, y, obs["dt_s"])
        u = self.last["output"]
        uphill = obs["uphill_side"]
        downhill = "right" if uphill == "left" else "left"
        for g in self.groups:
            cylinders[f"{g}_{downhill}"] = {"rate_m_s": u}
            cylinders[f"{g}_{uphill}"] = {"rate_m_s": -u}
        return {"cylinders": cylinders, "signals": self._signals()}
