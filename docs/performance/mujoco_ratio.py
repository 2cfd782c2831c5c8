"""How fast MuJoCo runs the reference scenario on the machine's twin, against chassis-sim.

The reference scenario is what `chassis-sim bench` runs: the paper's 30° articulation turn at
9 m/s on the 30° slope (scenarios/paper/drive_turn_30deg_9ms.toml, built into the binary). The
script

1. runs it once with `chassis-sim run` (untimed) for the resolved scenario (every default
   written out) and the number of steps the simulator takes (it stops a grace period after the
   rollover);
2. exports the shipped machine on the scenario's slope (`chassis-sim export mjcf`);
3. times, in rounds, `chassis-sim bench --runs 1` and the MuJoCo rollout of the same scenario
   for the same steps at the same step size, alternating which goes first, each in a process of
   its own pinned to one core (`taskset -c CORE`);
4. prints the medians and their ratio, MuJoCo's real-time factor over chassis-sim's.

The MuJoCo rollout is driven as the scenario drives the simulator, as simply as is honest: the
settling with the brakes off and the drive holding zero speed, then the target speed's S-curve
and the articulation's ramp toward the uphill side. The drive is the simulator's pump and shared
pressure (its speed PI on the rear frame's forward speed, the lines' oil, the motors' leakage,
the relief) with its anti-spin valves, the same torque on every wheel whose valve is open; its
load compensation and deceleration limit are left out. The contour-holding driver before the
turn is the simulator's. The cylinders hold their oil (control 0) as the scenario's `none`
controller leaves them. The twin takes the same steps of the same manoeuvre, not the same path
(another engine, and a simpler driver): the script prints how far it leant, and when.

Two MuJoCo figures: the rollout driven from Python, each step's driver in Python between calls
of mj_step (what a user of the Python bindings gets), and the same controls replayed by
`mujoco.rollout` (MuJoCo's own loop in C++, no Python between steps: the engine's own speed).
Both real-time factors are reckoned as chassis-sim reckons its own: the steps after t = 0 times
the step, over the wall time including the settling.

    python3 docs/performance/mujoco_ratio.py --chassis-sim target/release/chassis-sim

Take the timings on an otherwise idle machine: not while a build runs.
"""

import argparse
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib

# The contour-holding driver of a drive_turn before its turn: rad of articulation per rad of
# heading error, and its authority (the simulator's, in its actuator stage).
CONTOUR_GAIN = 0.3
CONTOUR_MAX_RAD = 0.035

def s_curve_speed(t, speed, accel, jerk):
    """The scenario's target speed at t: the simulator's S-curve from rest."""
    t = max(t, 0.0)
    peak = min(accel, math.sqrt(speed * jerk))
    ramp = peak / jerk
    end = speed / peak + ramp
    if t >= end:
        return speed
    if t <= ramp:
        return 0.5 * jerk * t * t
    if t >= end - ramp:
        return speed - 0.5 * jerk * (end - t) ** 2
    return 0.5 * peak * ramp + peak * (t - ramp)


class Drive:
    """The hydrostatic drive's pump and shared pressure, from the model's <custom> values."""

    def __init__(self, m, dt):
        n = lambda name: float(m.numeric(name).data[0])
        self.d = n("drive_motor_displacement_m3_rad")
        self.relief = n("drive_relief_pressure_pa")
        self.leak = n("drive_leakage_m3_s_pa")
        self.max_flow = n("drive_max_pump_flow_m3_s")
        self.gain = n("drive_speed_gain")
        self.integral_gain = n("drive_speed_integral_per_s")
        self.c = n("drive_bulk_modulus_pa") / n("drive_line_volume_m3") * dt
        self.per_speed = 6.0 * self.d / n("wheel_radius_m")
        self.dt = dt
        self.p = 0.0
        self.integral = 0.0
        self.radius = n("wheel_radius_m")
        self.slip = n("drive_anti_spin_slip")
        self.follow = 1.0 - math.exp(-dt / n("drive_anti_spin_response_s"))
        self.valves = [1.0] * 6

    def torques(self, target, speed, spins):
        """Each wheel's torque: the shared pressure's, through its anti-spin valve."""
        torque = self.torque(target, speed, sum(spins))
        # The simulator's valves: a wheel past the slip allowance ahead of the machine's
        # speed (0.2 m/s at least) is throttled, to nothing one more allowance on, with a lag.
        rolling = speed / self.radius
        band = self.slip * max(abs(speed), 0.2) / self.radius
        sign = 1.0 if torque >= 0.0 else -1.0
        out = []
        for i, w in enumerate(spins):
            over = (w - rolling) * sign - band
            open_ = max(1.0 - over / band, 0.0) if over > 0.0 else 1.0
            self.valves[i] += (open_ - self.valves[i]) * self.follow
            out.append(torque * self.valves[i])
        return out

    def torque(self, target, speed, spin_sum):
        error = target - speed
        lo, hi = min(self.leak * self.p, 0.0), self.max_flow
        nxt = self.integral + error * self.dt
        flow = lambda i: self.per_speed * (target + self.gain * error + self.integral_gain * i)
        relieved = abs(self.p) >= self.relief and (error > 0) == (self.p > 0)
        if (lo <= flow(nxt) <= hi and not relieved) or abs(nxt) < abs(self.integral):
            self.integral = nxt
        pump = min(max(flow(self.integral), lo), hi)
        p = (self.p + self.c * (pump - self.d * spin_sum)) / (1.0 + self.c * self.leak)
        self.p = min(max(p, -self.relief), self.relief)
        return self.d * self.p


def rollout(model_path, scenario_path, steps):
    """Drive the twin through the scenario; print its timings as `key value` lines."""
    import mujoco
    import numpy as np
    from mujoco import rollout as mj_rollout

    with open(scenario_path, "rb") as f:
        sc = tomllib.load(f)
    man, timing = sc["manoeuvre"], sc["timing"]
    uphill = 1.0 if sc["terrain"]["uphill_side"] == "left" else -1.0
    turn_sign = uphill if man.get("turn", "uphill") == "uphill" else -uphill
    m = mujoco.MjModel.from_xml_path(model_path)
    d = mujoco.MjData(m)
    dt = m.opt.timestep
    if abs(dt - timing["dt_s"]) > 1e-12:
        raise SystemExit(f"the model's step {dt} is not the scenario's {timing['dt_s']}")
    settle = round(timing["settle_s"] / dt)
    # Driving: the brakes off for the whole run.
    m.opt.disableactuator = 1 << 2
    act = lambda name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
    # The tyres in tyre order (w1 to w6), as the export names them: each spins on `<tyre>_spin`.
    joints = (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt))
    tyres = sorted(n[: -len("_spin")] for n in joints if n and n.endswith("_spin"))
    drives = [act(f"drive_{t}") for t in tyres]
    steer = act("waist_yaw")
    spin = [m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{t}_spin")] for t in tyres]
    root = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "rear_frame")
    drive = Drive(m, dt)
    speed_m_s, accel, jerk = man["speed_m_s"], man["accel_m_s2"], man["jerk_m_s3"]
    art, rate, start = (
        math.radians(man["articulation_deg"]),
        math.radians(man["articulation_rate_deg_s"]),
        man["turn_start_s"],
    )
    initial = np.empty(mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(m, d, initial, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    total = settle + steps
    controls = np.zeros((total, m.nu))
    # The slope frame's +y in the world: the driver's heading is measured toward it.
    cos_s = math.cos(uphill * math.radians(sc["terrain"]["slope_deg"]))
    sin_s = math.sin(uphill * math.radians(sc["terrain"]["slope_deg"]))
    qvel, xmat, ctrl = d.qvel, d.xmat, d.ctrl
    top_speed = 0.0
    started = time.perf_counter()
    for k in range(total):
        t = (k - settle) * dt
        if k < settle:
            target, articulation = 0.0, 0.0
        else:
            target = s_curve_speed(t, speed_m_s, accel, jerk)
            articulation = turn_sign * min(rate * max(t - start, 0.0), art)
        x = xmat[root]
        speed = qvel[0] * x[0] + qvel[1] * x[3] + qvel[2] * x[6]
        if k >= settle and t < start:
            # The scenario's driver holds the contour until the turn (sim::run's actuate stage).
            heading = math.atan2(x[3] * cos_s + x[6] * sin_s, x[0])
            articulation += min(max(-CONTOUR_GAIN * heading, -CONTOUR_MAX_RAD), CONTOUR_MAX_RAD)
        top_speed = max(top_speed, speed)
        for a, torque in zip(drives, drive.torques(target, speed, [qvel[i] for i in spin])):
            ctrl[a] = torque
        ctrl[steer] = articulation
        controls[k] = ctrl
        mujoco.mj_step(m, d)
    driven_s = time.perf_counter() - started
    # The same controls replayed in MuJoCo's own loop.
    m2 = mujoco.MjModel.from_xml_path(model_path)
    m2.opt.disableactuator = 1 << 2
    d2 = mujoco.MjData(m2)
    started = time.perf_counter()
    states, _ = mj_rollout.rollout(m2, d2, initial[None, :], controls[None, :, :])
    replayed_s = time.perf_counter() - started
    # How far the rear frame leaned from the slope's normal over the replay (its root quaternion).
    slope = math.radians(sc["terrain"]["slope_deg"])
    normal = np.array([0.0, -uphill * math.sin(slope), math.cos(slope)])
    w, qx, qy, qz = (states[0, :, 4 + i] for i in range(4))
    body_z = np.stack([2 * (qx * qz + w * qy), 2 * (qy * qz - w * qx), 1 - 2 * (qx * qx + qy * qy)])
    lean_deg = np.degrees(np.arccos(np.clip(normal @ body_z, -1.0, 1.0)))
    past = lambda deg: next(((k - settle + 1) * dt for k in range(total) if lean_deg[k] > deg), None)
    print(f"driven_wall_s {driven_s}")
    print(f"replayed_wall_s {replayed_s}")
    print(f"driven_realtime_factor {steps * dt / driven_s}")
    print(f"replayed_realtime_factor {steps * dt / replayed_s}")
    print(f"top_speed_m_s {top_speed}")
    print(f"max_lean_deg {lean_deg.max()}")
    print(f"final_lean_deg {lean_deg[-1]}")
    print(f"lean_past_10_deg_s {past(10.0)}")
    print(f"lean_past_45_deg_s {past(45.0)}")
    print(f"mujoco {mujoco.__version__}")


def run(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} exited {out.returncode}:\n{out.stdout}\n{out.stderr}")
    return out.stdout


def pinned(core, cmd):
    return ["taskset", "-c", str(core)] + cmd if shutil.which("taskset") else cmd


def keyed(text):
    return {k: v for k, v in (line.split(" ", 1) for line in text.splitlines() if " " in line)}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--chassis-sim", default="target/release/chassis-sim", help="the release binary")
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--core", type=int, default=1, help="the core both are pinned to")
    p.add_argument("--python", default=sys.executable, help="a Python that imports mujoco")
    p.add_argument("--rollout", nargs=3, metavar=("MODEL", "SCENARIO", "STEPS"), help=argparse.SUPPRESS)
    a = p.parse_args()
    if a.rollout:
        rollout(a.rollout[0], a.rollout[1], int(a.rollout[2]))
        return 0
    busy = subprocess.run(["pgrep", "-a", "cargo"], capture_output=True, text=True).stdout.strip()
    if busy:
        print(f"warning: cargo is running, the timings will be off:\n{busy}", file=sys.stderr)
    binary = os.path.abspath(a.chassis_sim)
    work = tempfile.mkdtemp(prefix="mujoco-ratio-")
    try:
        run([binary, "run", "--out", os.path.join(work, "run"), "--json"])
        scenario = os.path.join(work, "run", "scenario.toml")
        with open(os.path.join(work, "run", "summary.json")) as f:
            import json

            summary = json.load(f)
        steps = int(summary["steps"])
        with open(scenario, "rb") as f:
            sc = tomllib.load(f)
        model = os.path.join(work, "forest_6wl.xml")
        run([binary, "export", "mjcf", "--slope-deg", str(sc["terrain"]["slope_deg"]), "--out", model])
        bench_cmd = pinned(a.core, [binary, "bench", "--runs", "1"])
        twin_cmd = pinned(a.core, [a.python, os.path.abspath(__file__), "--rollout", model, scenario, str(steps)])
        sim_rtf, driven, replayed = [], [], []
        info = {}
        for r in range(a.rounds):
            order = [0, 1] if r % 2 == 0 else [1, 0]
            for which in order:
                if which == 0:
                    text = run(bench_cmd)
                    rtf = float(re.search(r"median realtime_factor: ([0-9.]+)", text).group(1))
                    sim_rtf.append(rtf)
                else:
                    info = keyed(run(twin_cmd))
                    driven.append(float(info["driven_realtime_factor"]))
                    replayed.append(float(info["replayed_realtime_factor"]))
            print(
                f"round {r + 1}: chassis-sim {sim_rtf[-1]:.1f}x, mujoco driven {driven[-1]:.1f}x, "
                f"replayed {replayed[-1]:.1f}x",
                flush=True,
            )
        med = statistics.median
        dt = sc["timing"]["dt_s"]
        print()
        print(f"scenario: {sc['name']}, dt {dt} s, {steps} steps after the {sc['timing']['settle_s']} s settling "
              f"({steps * dt:.2f} s simulated; chassis-sim rolled over: {summary['rollover']}; "
              f"the twin: top speed {float(info['top_speed_m_s']):.2f} m/s, its rear frame leaning from the "
              f"slope's normal by {float(info['max_lean_deg']):.1f}° at most, past 10° at t = "
              f"{info['lean_past_10_deg_s']} s, past 45° at t = {info['lean_past_45_deg_s']} s; chassis-sim's "
              f"rollover (45° of roll) at t = {summary['rollover_time_s']} s)")
        print(f"MuJoCo {info.get('mujoco', '?')}, {a.rounds} rounds, alternating, pinned to core {a.core}")
        print(f"median chassis-sim real-time factor:              {med(sim_rtf):.1f}")
        print(f"median MuJoCo real-time factor, driven in Python:  {med(driven):.1f}")
        print(f"median MuJoCo real-time factor, replayed in C++:   {med(replayed):.1f}")
        print(f"ratio MuJoCo / chassis-sim, driven in Python:      {med(driven) / med(sim_rtf):.2f}")
        print(f"ratio MuJoCo / chassis-sim, replayed in C++:       {med(replayed) / med(sim_rtf):.2f}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
