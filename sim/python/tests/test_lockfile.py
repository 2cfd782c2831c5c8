"""The package's own Cargo.lock holds the simulator's versions: a crate both lock files list is
at the same version in each, so the wheel is built from the engine and libraries the command
line is (and gives its bits)."""

import tomllib

from conftest import REPO


def versions(path):
    packages = tomllib.loads(path.read_text())["package"]
    out = {}
    for p in packages:
        out.setdefault(p["name"], set()).add(p["version"])
    return out


def test_every_crate_shared_with_the_simulator_is_at_its_version():
    simulator = versions(REPO / "Cargo.lock")
    package = versions(REPO / "sim" / "python" / "Cargo.lock")
    shared = simulator.keys() & package.keys()
    assert {"rapier3d", "parry3d", "nalgebra", "re_sdk", "sim", "sim_tools"} <= shared
    # The package builds no FMU loader or test crate: it may use fewer versions, none other.
    differ = {n: (simulator[n], package[n]) for n in shared if not package[n] <= simulator[n]}
    assert not differ, differ
    assert package["rapier3d"] == simulator["rapier3d"] == {"0.36.1"}
    only_here = sorted(package.keys() - simulator.keys())
    assert all(n.startswith("pyo3") or n in {"chassis_sim_python", "indoc", "unindent",
                                              "memoffset", "target-lexicon"}
               for n in only_here), only_here
