"""What a controller written in Python costs per control tick: the reference scenario (the
paper's 30° case under its PID, the one `chassis-sim bench` times) under the built-in PID and
under `chassis_sim.PidController`, the same run bit for bit, alternating, ROUNDS times each.
Prints each one's median wall time and real-time factor, and the overhead per control tick.

    python sim/python/benchmarks/controller_overhead.py [ROUNDS]

Run it on an otherwise idle machine, with the package installed by `pip install ./sim/python`
(a release build; `maturin develop` builds a debug one).
"""

import platform
import statistics
import sys
import time
import warnings

import chassis_sim

CASE = "paper/drive_turn_30deg_9ms_pid"


def timed(controller):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        start = time.perf_counter()
        r = chassis_sim.run(CASE, controller=controller)
        return time.perf_counter() - start, r


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    built, python, hashes = [], [], set()
    timed(None)  # the shipped files written out once, caches warm
    for _ in range(rounds):
        for controller, into in [(None, built), (chassis_sim.PidController(), python)]:
            wall, r = timed(controller)
            into.append((wall, r.summary["realtime_factor"]))
            hashes.add(r.result_hash)
    duration = r.timeseries["time_s"].iloc[-1]
    # The case controls and logs every 0.01 s: one control tick per row of its time series.
    ticks = round(duration / r.timeseries["time_s"].diff().median())
    b = statistics.median(w for w, _ in built)
    p = statistics.median(w for w, _ in python)
    print(f"{platform.processor() or platform.machine()}, Python {platform.python_version()}, "
          f"{rounds} rounds alternating; one result hash for all: {len(hashes) == 1}")
    print(f"built-in PID  median {b:.3f} s, real-time factor "
          f"{statistics.median(f for _, f in built):.1f}")
    print(f"Python PID    median {p:.3f} s, real-time factor "
          f"{statistics.median(f for _, f in python):.1f}")
    print(f"overhead      {p - b:+.3f} s per run ({(p / b - 1) * 100:+.1f} %), about "
          f"{(p - b) / ticks * 1e6:.0f} µs per control tick over {ticks} ticks")


if __name__ == "__main__":
    main()
