"""What the package's tests share: the repository, and the command line to hold it to."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


def cli_binary() -> Path:
    """The `chassis-sim` the package is compared with: $CHASSIS_SIM_BIN, or the checkout's
    debug or release build."""
    env = os.environ.get("CHASSIS_SIM_BIN")
    candidates = [Path(env)] if env else [
        REPO / "target" / "debug" / "chassis-sim",
        REPO / "target" / "release" / "chassis-sim",
    ]
    for c in candidates:
        if c.is_file():
            return c
    raise RuntimeError(
        "no chassis-sim binary to compare with: build it (cargo build --bin chassis-sim) or "
        "set CHASSIS_SIM_BIN"
    )


@pytest.fixture(scope="session")
def cli():
    binary = cli_binary()

    def run(*args, cwd):
        return subprocess.run([str(binary), *map(str, args)], cwd=cwd, capture_output=True,
                              text=True, timeout=600)

    return run


@pytest.fixture(scope="session")
def repo():
    return REPO


@pytest.fixture
def ctrl_c():
    """Ctrl-C as a terminal or a notebook's kernel delivers it: Python's own SIGINT handler in
    place (a process started in the background, as a CI job may be, inherits SIGINT ignored,
    and `_thread.interrupt_main` then does nothing), and a function that presses it after a
    delay."""
    import _thread
    import signal
    import threading

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timers = []

    def press_after(seconds):
        t = threading.Timer(seconds, _thread.interrupt_main)
        timers.append(t)
        t.start()

    yield press_after
    for t in timers:
        t.cancel()
    signal.signal(signal.SIGINT, previous)
