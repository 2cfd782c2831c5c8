"""Sweeps and the regression harness from Python, against the command line's files."""

import json

import pytest

import chassis_sim


def test_a_sweep_is_its_results_table(cli, tmp_path):
    df = chassis_sim.sweep("sweeps/smoke_short_turns.sweep.toml", tmp_path / "py", jobs=2,
                           progress=False)
    done = cli("sweep", "sweeps/smoke_short_turns.sweep.toml", "--out", tmp_path / "cli",
               "--jobs", "2", "--quiet", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "py" / "results.csv").read_bytes() == \
        (tmp_path / "cli" / "results.csv").read_bytes()
    assert len(df) >= 2 and "result_hash" in df.columns
    assert (tmp_path / "py" / "map.png").stat().st_size > 0


def test_check_returns_each_scenario_as_check_json_has_it(cli, tmp_path):
    results = chassis_sim.check(["validation/park_30deg", "validation/tilt_table_straight"],
                                report=tmp_path / "report")
    assert [r["name"] for r in results] == [
        json.loads((tmp_path / "report" / "check.json").read_text())["scenarios"][i]["name"]
        for i in range(2)]
    assert [r["verdict"] for r in results] == ["pass", "pass"], results
    assert all(r["kind"] == "validation" and r["checks"] for r in results)
    with pytest.raises(chassis_sim.InputError):
        chassis_sim.check(["validation/no_such_scenario"])


def test_ctrl_c_stops_a_sweep_between_cases_and_the_same_call_goes_on(cli, tmp_path, ctrl_c):
    sweep = "sweeps/smoke_short_turns.sweep.toml"
    # Mid-sweep in any build: its twelve cases take seconds one after the other, and the case
    # running when the interrupt comes finishes and is recorded.
    ctrl_c(0.5)
    with pytest.raises(KeyboardInterrupt):
        chassis_sim.sweep(sweep, tmp_path / "py", jobs=1, progress=False)
    partial = list((tmp_path / "py" / "cases").glob("*.json"))
    assert 0 < len(partial) < 12, len(partial)
    df = chassis_sim.sweep(sweep, tmp_path / "py", jobs=1, progress=False)
    assert len(df) == 12
    done = cli("sweep", sweep, "--out", tmp_path / "cli", "--jobs", "2", "--quiet", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "py" / "results.csv").read_bytes() == \
        (tmp_path / "cli" / "results.csv").read_bytes()
