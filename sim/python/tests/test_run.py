"""A run from Python against the same run from the command line: the verdict, the result hash,
the time series value for value; scenarios as names, files, text and dicts; overrides."""

import csv
import math
import struct

import pytest

import chassis_sim

SCENARIO = "paper/drive_turn_30deg_9ms"


def without_speed(verdict: str) -> list:
    """The verdict's lines but the wall-clock one (`speed  21.5× real time ...`), which no two
    runs share."""
    return [line for line in verdict.splitlines() if not line.lstrip().startswith("speed ")]


def bits(x: float) -> bytes:
    return struct.pack("<d", x)


def test_the_paper_case_prints_the_command_lines_verdict_and_hash(cli, tmp_path):
    done = cli("run", SCENARIO, "--out", tmp_path / "cli", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    r = chassis_sim.run(SCENARIO, out=tmp_path / "py")
    expected = done.stdout.replace(str(tmp_path / "cli"), str(tmp_path / "py"))
    assert without_speed(r.verdict) == without_speed(expected)
    assert r.verdict.splitlines()[1].startswith("ROLLED OVER at 14.66 s")
    summary = __import__("json").loads((tmp_path / "cli" / "summary.json").read_text())
    assert r.result_hash == summary["result_hash"]
    # The summary is summary.json: its keys in order, and its values but the wall clock's.
    written = __import__("json").loads((tmp_path / "py" / "summary.json").read_text())
    assert r.summary == written
    assert list(r.summary) == list(summary)
    clock = {"steps_per_s", "realtime_factor", "wall_time_s"}
    assert {k: v for k, v in r.summary.items() if k not in clock} == \
        {k: v for k, v in summary.items() if k not in clock}
    # Kept in memory only: the same verdict without the files line.
    m = chassis_sim.run(SCENARIO)
    assert m.out is None and m.result_hash == r.result_hash
    assert without_speed(m.verdict) == [
        line for line in without_speed(expected) if not line.lstrip().startswith("files ")
    ]


def test_the_time_series_is_the_csv_value_for_value(cli, tmp_path):
    done = cli("run", SCENARIO, "--out", tmp_path, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    with open(tmp_path / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    ts = chassis_sim.run(SCENARIO).timeseries
    assert list(ts.columns) == header
    assert ts.shape == (len(body), len(header))
    values = ts.to_numpy()
    for k, row in enumerate(body):
        for i, cell in enumerate(row):
            assert bits(values[k, i]) == bits(float(cell)), (k, header[i], cell, values[k, i])


def test_a_scenario_as_text_as_a_dict_and_as_a_file_run_alike(repo, monkeypatch):
    path = repo / "scenarios" / "validation" / "park_30deg.toml"
    # Relative paths in text or a dict (this one's chassis file) are read from the current
    # folder.
    monkeypatch.chdir(path.parent)
    text = path.read_text()
    import tomllib

    table = tomllib.loads(text)
    by_name = chassis_sim.run("validation/park_30deg")
    by_path = chassis_sim.run(path)
    by_text = chassis_sim.run(text)
    by_dict = chassis_sim.run(table)
    hashes = {by_name.result_hash, by_path.result_hash, by_text.result_hash,
              by_dict.result_hash}
    assert len(hashes) == 1, hashes
    assert by_dict.status == "completed"


def test_overrides_as_a_dict_equal_the_command_lines_set(cli, tmp_path):
    done = cli("run", SCENARIO, "--set", "manoeuvre.speed_m_s=5.0", "--set",
               "manoeuvre.turn=\"downhill\"", "--json", "--out", tmp_path, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    expected = __import__("json").loads(done.stdout)["result_hash"]
    r = chassis_sim.run(SCENARIO, set={"manoeuvre.speed_m_s": 5.0, "manoeuvre.turn": "downhill"})
    assert r.result_hash == expected
    assert chassis_sim.run(SCENARIO, set=["manoeuvre.speed_m_s=5.0",
                                          "manoeuvre.turn=\"downhill\""]).result_hash == expected


def test_the_same_run_twice_gives_the_same_bits():
    a = chassis_sim.run("validation/tilt_table_straight")
    b = chassis_sim.run("validation/tilt_table_straight")
    assert a.result_hash == b.result_hash
    assert a.timeseries.to_numpy().tobytes() == b.timeseries.to_numpy().tobytes()


def test_a_recording_is_written_where_asked(tmp_path):
    rrd = tmp_path / "run.rrd"
    r = chassis_sim.run("validation/park_30deg", rrd=rrd)
    assert rrd.stat().st_size > 10_000
    assert r.verdict.rstrip().endswith(str(rrd))


def test_bad_input_is_an_input_error_with_its_key(tmp_path):
    with pytest.raises(chassis_sim.InputError) as e:
        chassis_sim.run(SCENARIO, set={"manoeuvre.speed_m_s": -3.0})
    assert "manoeuvre.speed_m_s" in str(e.value)
    assert e.value.file.endswith("drive_turn_30deg_9ms.toml")
    assert [p["key"] for p in e.value.problems] == ["manoeuvre.speed_m_s"]
    with pytest.raises(chassis_sim.InputError, match="nothing shipped of that name"):
        chassis_sim.run("paper/no_such_case")
    with pytest.raises(chassis_sim.InputError, match="manoeuvre"):
        chassis_sim.run({"name": "x", "manoeuvre": {"type": "fly"}})
    assert issubclass(chassis_sim.InputError, chassis_sim.ChassisSimError)


def test_an_output_folder_that_cannot_be_written_is_a_chassis_sim_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(chassis_sim.ChassisSimError):
        chassis_sim.run("validation/park_30deg", out=blocker / "out")


def test_the_static_analysis_and_kinematics_are_the_command_lines_json(cli, tmp_path):
    import json

    done = cli("static", "--json", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert chassis_sim.static() == json.loads(done.stdout)
    done = cli("kinematics", "--json", "--pose", "articulation_deg=20", "--slope-deg", "30",
               cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    k = chassis_sim.kinematics(pose={"articulation_deg": 20}, slope_deg=30)
    assert k == json.loads(done.stdout)
    loads = k["level_ground_loads"]
    assert math.isclose(sum(loads["free_rolling_n"]), 6 * loads["even_share_n"], rel_tol=1e-6)
    with pytest.raises(chassis_sim.InputError, match="articulation_deg"):
        chassis_sim.kinematics(pose={"articulation_deg": 80})


def test_without_pandas_the_time_series_is_a_dict_of_arrays(monkeypatch):
    import sys

    import numpy as np

    with_pandas = chassis_sim.run("validation/park_30deg").timeseries
    monkeypatch.setitem(sys.modules, "pandas", None)
    ts = chassis_sim.run("validation/park_30deg").timeseries
    assert isinstance(ts, dict) and list(ts) == list(with_pandas.columns)
    assert all(np.array_equal(ts[c], with_pandas[c].to_numpy(), equal_nan=True) for c in ts)
    monkeypatch.setitem(sys.modules, "numpy", None)
    plain = chassis_sim.run("validation/park_30deg").timeseries
    assert list(plain) == list(with_pandas.columns)
    assert all(bits(a) == bits(b) for c in plain for a, b in zip(plain[c], ts[c]))
