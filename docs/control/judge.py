#!/usr/bin/env python3
"""Judge the control grid against the machine left alone, case by case and draw by draw.

    python3 docs/control/judge.py docs/control/grid          # writes docs/control/grid/judged.md

Reads the sweep's `results.csv` (standard library only). Every controlled run is paired with
the run of the same case (speed, articulation, turn) and the same Monte-Carlo draw under
`none`: the same machine on the same ground. A case's figures are its worst draw's.

- "below open loop": the least polygon index more than 0.01 below the paired open loop's;
- "ran backwards": a least forward speed below -1 cm/s before any rollover or spin-out;
- "speed given up": the controlled run's largest shortfall below the manoeuvre's speed after
  the turn starts, less the open loop's in the same case and draw (what the controller gave
  up, not what the slope took: a turn toward uphill climbs and slows either way).
"""

import csv
import sys
from collections import defaultdict
from pathlib import Path

OPEN = "none"
BAR = 0.01
KMH_BELOW = 4.0  # the km/h reading's speeds are 1.39..3.33 m/s, the printed ones 5..9


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def reading(speed):
    return "km/h" if speed < KMH_BELOW else "m/s"


def load(folder):
    rows = list(csv.DictReader(open(Path(folder) / "results.csv", newline="")))
    runs = {}
    for r in rows:
        key = (float(r["speed_m_s"]), float(r["articulation_deg"]), r["turn"], int(r["sample"]))
        runs[(r["controller"], key)] = {
            "ok": r["status"] == "ok",
            "rollover": r["rollover"] == "true",
            "index": number(r["min_index_polygon"]),
            "spun": number(r["spin_out_time_s"]) is not None,
            "min_speed": number(r["min_speed_m_s"]),
            "given_up": number(r["speed_given_up_m_s"]),
            "off_contour": number(r.get("off_contour_time_s")),
        }
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    return runs, controllers


def paired(runs, controller):
    """(key, run, open loop's run) for every case and draw of `controller`."""
    for (c, key), run in sorted(runs.items()):
        if c == controller:
            yield key, run, runs.get((OPEN, key))


def fmt(v, digits=3):
    return "–" if v is None else f"{v:.{digits}f}"


def summary_table(runs, controllers):
    out = [
        "| controller | reading | runs | rolled over | spun out, upright | below open loop by > 0.01 "
        "| worst change of the least index | ran backwards | speed given up, mean (open loop upright, "
        "index > 0.1, turning) | the same, worst case |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for c in controllers:
        for rd in ["km/h", "m/s"]:
            n = rolled = spun = below = backwards = 0
            worst_change = None
            given = []
            for key, run, base in paired(runs, c):
                if reading(key[0]) != rd:
                    continue
                n += 1
                rolled += run["rollover"]
                spun += run["spun"] and not run["rollover"]
                backwards += run["min_speed"] is not None and run["min_speed"] < -0.01
                if c == OPEN or base is None or run["index"] is None or base["index"] is None:
                    continue
                change = run["index"] - base["index"]
                worst_change = change if worst_change is None else min(worst_change, change)
                below += change < -BAR
                if (
                    not base["rollover"]
                    and base["index"] > 0.1
                    and key[1] > 0
                    and run["given_up"] is not None
                    and base["given_up"] is not None
                ):
                    given.append(run["given_up"] - base["given_up"])
            mean = sum(given) / len(given) if given else None
            worst = max(given) if given else None
            out.append(
                f"| {c} | {rd} | {n} | {rolled} | {spun} | {'' if c == OPEN else below} | "
                f"{'' if c == OPEN else fmt(worst_change)} | {backwards} | "
                f"{'' if c == OPEN else fmt(mean, 2)} | {'' if c == OPEN else fmt(worst, 2)} |"
            )
    return out


def cases(runs):
    return sorted({key[:3] for (_, key) in runs})


def worst_draw(runs, controller, case, figure, pick=min):
    values = [
        run[figure]
        for (c, key), run in runs.items()
        if c == controller and key[:3] == case and run[figure] is not None
    ]
    return pick(values) if values else None


def per_case_table(runs, controllers, title, value):
    """A table over speed (columns) and turn × articulation (rows) per controller."""
    speeds = sorted({c[0] for c in cases(runs)})
    out = [title, ""]
    for c in controllers:
        out += [
            f"`{c}`:",
            "",
            "| turn | articulation | " + " | ".join(f"{s:g}" for s in speeds) + " |",
            "|---|---|" + "---:|" * len(speeds),
        ]
        for turn in ["uphill", "downhill"]:
            for art in [30.0, 20.0, 10.0, 0.0]:
                cells = [value(runs, c, (s, art, turn)) for s in speeds]
                out.append(f"| {turn} | {art:g}° | " + " | ".join(cells) + " |")
        out.append("")
    return out


def stability_cell(runs, c, case):
    rolled = any(
        run["rollover"] for (cc, key), run in runs.items() if cc == c and key[:3] == case
    )
    v = worst_draw(runs, c, case, "index")
    return ("**R** " if rolled else "") + fmt(v)


def given_up_cell(runs, c, case):
    deltas = []
    for (cc, key), run in runs.items():
        base = runs.get((OPEN, key))
        if cc == c and key[:3] == case and base and None not in (run["given_up"], base["given_up"]):
            deltas.append(run["given_up"] - base["given_up"])
    return fmt(max(deltas), 2) if deltas else "–"


def pid_against_fuzzy(runs, pid, fuzzy):
    """Per region, in how many cases each law's worst-draw least index is the larger (by more
    than 0.005), and the mean difference."""
    out = [
        f"| region | cases | `{pid}` better | `{fuzzy}` better | within 0.005 | mean of fuzzy − PID |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    regions = defaultdict(list)
    for case in cases(runs):
        if case[1] == 0:
            region = f"{reading(case[0])}, straight"
        else:
            region = f"{reading(case[0])}, turning toward {case[2]}"
        a = worst_draw(runs, pid, case, "index")
        b = worst_draw(runs, fuzzy, case, "index")
        if a is not None and b is not None:
            regions[region].append(b - a)
    for region in sorted(regions):
        d = regions[region]
        out.append(
            f"| {region} | {len(d)} | {sum(x < -0.005 for x in d)} | {sum(x > 0.005 for x in d)} | "
            f"{sum(abs(x) <= 0.005 for x in d)} | {sum(d) / len(d):+.3f} |"
        )
    return out


def main():
    folder = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/control/grid")
    runs, controllers = load(folder)
    limited = [c for c in controllers if c.endswith("_speed")]
    text = [
        f"# The control grid judged against the machine left alone",
        "",
        f"Written by `python3 docs/control/judge.py {folder}` from `{folder}/results.csv`. Every "
        "controlled run is paired with the same case and Monte-Carlo draw left alone (`none`); "
        "a case's figures are its worst draw's. See the script's docstring for each column.",
        "",
        *summary_table(runs, controllers),
        "",
        *per_case_table(
            runs,
            [OPEN] + limited,
            "## The least polygon index, per case (worst draw; **R**: a draw rolled over)",
            stability_cell,
        ),
        *per_case_table(
            runs,
            limited,
            "## The speed given up beyond the open loop's, per case (m/s, worst draw)",
            given_up_cell,
        ),
    ]
    pairs = [("ar_pid_speed", "ar_fuzzy_speed"), ("ar_pid", "ar_fuzzy")]
    for pid, fuzzy in pairs:
        if pid in controllers and fuzzy in controllers:
            text += [f"## PID against fuzzy: `{pid}` and `{fuzzy}`", ""]
            text += pid_against_fuzzy(runs, pid, fuzzy) + [""]
    (folder / "judged.md").write_text("\n".join(text).rstrip() + "\n")
    print(f"wrote {folder / 'judged.md'}")


if __name__ == "__main__":
    main()
