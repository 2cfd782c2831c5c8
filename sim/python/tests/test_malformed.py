"""The corpus of malformed inputs (`tests/malformed/`) through the Python API: each one refused
with an exception naming the file and what the command line's message names, never a crash of
the interpreter. The rule bases, which the command line feeds to `chassis-sim fuzzy-eval` (a
command the package does not have), go in as the fuzzy controller's `rule_base` of the paper's
fuzzy case."""

import shlex
from pathlib import Path

import pytest

import chassis_sim

from conftest import REPO

CORPUS = REPO / "tests" / "malformed"


def header(path: Path) -> dict:
    h = {"stderr": [], "not": []}
    for line in path.read_text(errors="replace").splitlines():
        if not line.startswith(("#", "%")):
            if line.strip():
                break
            continue
        rest = line[1:].strip()
        for key, field in [("command:", "command"), ("exit:", "exit")]:
            if rest.startswith(key):
                h[field] = rest[len(key):].strip()
        if rest.startswith("stderr:"):
            h["stderr"].append(rest[len("stderr:"):].strip())
        if rest.startswith("not in stderr:"):
            h["not"].append(rest[len("not in stderr:"):].strip())
    return h


CASES = sorted(p for d in ["scenario", "chassis", "height_file", "sweep"]
               for p in (CORPUS / d).iterdir() if p.is_file())


def test_the_corpus_is_all_here():
    assert len(CASES) >= 60


@pytest.mark.parametrize("path", CASES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_a_malformed_input_is_an_exception_naming_it(path, tmp_path, monkeypatch):
    h = header(path)
    assert h["exit"] == "2", h
    args = shlex.split(h["command"].replace("{file}", str(path)).replace("{repo}", str(REPO)))
    monkeypatch.chdir(tmp_path)
    command, target, rest = args[0], args[1], args[2:]
    sets, out, jobs = [], None, None
    it = iter(rest)
    for a in it:
        if a == "--set":
            sets.append(next(it))
        elif a == "--out":
            out = next(it)
        elif a in ("--jobs", "-j"):
            jobs = int(next(it))
        elif a in ("--quiet", "-q"):
            pass
        else:
            pytest.fail(f"an argument the test does not map: {a}")
    with pytest.raises(chassis_sim.ChassisSimError) as e:
        if command == "run":
            r = chassis_sim.run(target, set=sets, out=out)
            # A run that starts and fails is a summary, not an exception; none of the corpus is.
            pytest.fail(f"ran to {r.status}: {r.summary.get('failure')}")
        elif command == "sweep":
            chassis_sim.sweep(target, out, jobs=jobs, progress=False)
        else:
            pytest.fail(f"a command the test does not map: {command}")
    message = str(e.value)
    assert path.name in message
    for fragment in h["stderr"]:
        assert fragment in message, (fragment, message)
    for fragment in h["not"]:
        assert fragment not in message, (fragment, message)


RULE_BASES = sorted(p for p in (CORPUS / "rule_base").iterdir() if p.is_file())
# Rule bases that are well formed, the mistake being fuzzy-eval's `--input` (say the headers).
ARGUMENT_MISTAKES = {"wrong_input_count.toml"}


@pytest.mark.parametrize("path", RULE_BASES, ids=lambda p: p.name)
def test_a_malformed_rule_base_is_refused_before_the_run(path):
    h = header(path)
    overrides = {"controller.rule_base": str(path), "manoeuvre.duration_s": 8.5}
    if path.name in ARGUMENT_MISTAKES:
        r = chassis_sim.run("paper/drive_turn_30deg_9ms_fuzzy", set=overrides)
        assert r.status == "completed"
        return
    with pytest.raises(chassis_sim.InputError) as e:
        chassis_sim.run("paper/drive_turn_30deg_9ms_fuzzy", set=overrides)
    message = str(e.value)
    assert "[controller]" in message and path.name in message
    for fragment in h["stderr"]:
        assert fragment in message, (fragment, message)
    for fragment in h["not"]:
        assert fragment not in message, (fragment, message)
