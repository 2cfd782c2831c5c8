"""The MuJoCo twin of the machine against the simulator's own numbers.

Two checks, each on a model written by `chassis-sim export mjcf`:

- loads: the machine parked on its brakes on level ground; each tyre's normal force, the mean
  over the last part of the park, against the simulator's parked loads (`chassis-sim
  kinematics --json`, `level_ground_loads.parked_n`), within a relative tolerance;
- tilt: the straight tilt table (the rigid-waist machine on a plane at the table's starting
  angle, gravity then turned at the table's rate as the simulator turns it); the table angle at
  which the machine tips, read as the simulator reads it (the line of gravity through the CM
  leaving the polygon of the six contacts), against the simulator's run of the same scenario.

Prints every compared number; exits 0 when both agree within their tolerances, 1 when one does
not, 2 on bad arguments.
"""

import argparse
import math
import sys

import mujoco
import numpy as np


def tyres(m):
    """The tyres' names in tyre order (w1 to w6), as the export names them: each wheel the body
    that spins on a joint `<tyre>_spin`."""
    names = (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt))
    return sorted(n[: -len("_spin")] for n in names if n and n.endswith("_spin"))


def load(path):
    m = mujoco.MjModel.from_xml_path(path)
    if m.nbody != 15:
        raise SystemExit(f"{path}: {m.nbody - 1} bodies, not the machine's 14")
    return m, mujoco.MjData(m)


def tyre_geoms(m):
    return [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, t) for t in tyres(m)]


def tyre_loads(m, d, geoms):
    """Each tyre's normal contact force, N, in tyre order."""
    loads = np.zeros(6)
    force = np.zeros(6)
    for i in range(d.ncon):
        c = d.contact[i]
        for k, g in enumerate(geoms):
            if g in (c.geom1, c.geom2):
                mujoco.mj_contactForce(m, d, i, force)
                loads[k] += force[0]
    return loads


def check_loads(path, sim_loads, settle_s, park_s, mean_s, tol):
    m, d = load(path)
    geoms = tyre_geoms(m)
    steps = round((settle_s + park_s) / m.opt.timestep)
    from_step = steps - round(mean_s / m.opt.timestep)
    total = np.zeros(6)
    count = 0
    for k in range(steps):
        mujoco.mj_step(m, d)
        if k >= from_step:
            total += tyre_loads(m, d, geoms)
            count += 1
    twin = total / count
    ok = True
    print(f"loads parked on level ground, N (the mean of the last {mean_s} s of {park_s} s)")
    print(f"{'tyre':>4} {'chassis-sim':>12} {'mujoco':>10} {'diff':>8}")
    for k in range(6):
        rel = (twin[k] - sim_loads[k]) / sim_loads[k]
        ok &= abs(rel) <= tol
        print(f"{k + 1:>4} {sim_loads[k]:>12.1f} {twin[k]:>10.1f} {100 * rel:>+7.2f}%")
    weight = float(np.sum(m.body_mass)) * -m.opt.gravity[2]
    print(f"sum  {sum(sim_loads):>12.1f} {twin.sum():>10.1f}   (m·g = {weight:.1f})")
    print(f"loads: {'within' if ok else 'OUTSIDE'} {100 * tol:g} % on every tyre")
    return ok


def plane_basis(n):
    a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(n, a)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(n, e1)


def hull(points, n):
    """The support polygon's corners (indices), Andrew's monotone chain in the ground plane."""
    e1, e2 = plane_basis(n)
    xy = [(p @ e1, p @ e2) for p in points]
    idx = sorted(range(len(points)), key=lambda i: xy[i])

    def cross(o, a, b):
        return (xy[a][0] - xy[o][0]) * (xy[b][1] - xy[o][1]) - (xy[a][1] - xy[o][1]) * (
            xy[b][0] - xy[o][0]
        )

    out = []
    for order in (idx, idx[::-1]):
        start = len(out)
        for i in order:
            while len(out) >= start + 2 and cross(out[-2], out[-1], i) <= 0:
                out.pop()
            out.append(i)
        out.pop()
    return out


def edge_index(p, q, inside, cm, force):
    """The stability index d/h of one edge under a force through the CM (the simulator's)."""
    u = (q - p) / np.linalg.norm(q - p)

    def perp(v):
        return v - u * (u @ v)

    r, f, w = perp(cm - p), perp(force), perp(inside - p)
    down = f / np.linalg.norm(f)
    across = w - down * (down @ w)
    across /= np.linalg.norm(across)
    h, dist = -(r @ down), r @ across
    return math.atan2(dist, h), dist / h


def least_index(points, n, cm, force):
    corners = hull(points, n)
    inside = np.mean([points[i] for i in corners], axis=0)
    edges = [
        edge_index(points[a], points[b], inside, cm, force)
        for a, b in zip(corners, corners[1:] + corners[:1])
    ]
    return min(edges)[1]


def check_tilt(path, sim_tip_deg, slope_deg, rate_deg_s, hold_s, settle_s, max_tilt_deg, tol_deg):
    m, d = load(path)
    dt = m.opt.timestep
    g = -m.opt.gravity[2]
    radius = m.numeric("wheel_radius_m").data[0]
    tilt = math.radians(slope_deg)
    # The plane rises to the left: its normal leans to -y.
    n = np.array([0.0, -math.sin(tilt), math.cos(tilt)])
    wheels = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, t) for t in tyres(m)]
    root = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "rear_frame")
    mass = float(np.sum(m.body_mass))
    log_every = round(0.01 / dt)
    for _ in range(round(settle_s / dt)):
        mujoco.mj_step(m, d)
    tip_deg = None
    k = 0
    while True:
        t = k * dt
        extra = min(rate_deg_s * max(t - hold_s, 0.0), max_tilt_deg - slope_deg)
        # Gravity turned toward the downhill side (the right), as the simulator's table does.
        a = math.radians(extra)
        m.opt.gravity[:] = [0.0, -g * math.sin(a), -g * math.cos(a)]
        mujoco.mj_step(m, d)
        k += 1
        if extra <= 0.0 or k % log_every:
            continue
        table_deg = slope_deg + min(rate_deg_s * max(k * dt - hold_s, 0.0), max_tilt_deg - slope_deg)
        contacts = [d.xpos[w] - radius * n for w in wheels]
        index = least_index(contacts, n, d.subtree_com[root], mass * m.opt.gravity)
        if index <= 0.0:
            tip_deg = table_deg
            break
        if extra >= max_tilt_deg - slope_deg:
            break
    print(
        f"tilt table, straight: tips at {sim_tip_deg:.3f}° in chassis-sim, "
        + (f"{tip_deg:.3f}° in mujoco" if tip_deg is not None else "not by {max_tilt_deg}° in mujoco")
    )
    ok = tip_deg is not None and abs(tip_deg - sim_tip_deg) <= tol_deg
    diff = f"{tip_deg - sim_tip_deg:+.3f}°" if tip_deg is not None else "-"
    print(f"tilt: {diff}, {'within' if ok else 'OUTSIDE'} {tol_deg:g}°")
    return ok


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--level", required=True, help="the shipped machine on level ground (MJCF)")
    p.add_argument("--sim-loads", required=True, help="the simulator's six parked loads, N, comma-separated")
    p.add_argument("--settle-s", type=float, required=True, help="settling before the manoeuvre's clock")
    p.add_argument("--park-s", type=float, required=True)
    p.add_argument("--mean-s", type=float, required=True)
    p.add_argument("--loads-tol", type=float, default=0.02)
    p.add_argument("--tilt", required=True, help="the tilt table's machine on its starting plane (MJCF)")
    p.add_argument("--sim-tip-deg", type=float, required=True)
    p.add_argument("--slope-deg", type=float, required=True)
    p.add_argument("--rate-deg-s", type=float, required=True)
    p.add_argument("--tilt-settle-s", type=float, required=True, help="settling before the table's clock")
    p.add_argument("--hold-s", type=float, required=True, help="the table's time at its starting tilt")
    p.add_argument("--max-tilt-deg", type=float, required=True)
    p.add_argument("--tip-tol-deg", type=float, default=1.0)
    a = p.parse_args()
    sim_loads = [float(v) for v in a.sim_loads.split(",")]
    if len(sim_loads) != 6:
        p.error("--sim-loads: six loads")
    print(f"mujoco {mujoco.__version__}")
    loads_ok = check_loads(a.level, sim_loads, a.settle_s, a.park_s, a.mean_s, a.loads_tol)
    tilt_ok = check_tilt(
        a.tilt,
        a.sim_tip_deg,
        a.slope_deg,
        a.rate_deg_s,
        a.hold_s,
        a.tilt_settle_s,
        a.max_tilt_deg,
        a.tip_tol_deg,
    )
    return 0 if loads_ok and tilt_ok else 1


if __name__ == "__main__":
    sys.exit(main())
