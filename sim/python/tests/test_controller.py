"""A controller written in Python in the loop: the Python PID against the built-in one, bit for
bit; what happens when the controller raises, answers nonsense, or the user presses Ctrl-C."""

import dataclasses
import threading
import time

import pytest

import chassis_sim

PID_CASE = "paper/drive_turn_30deg_9ms_pid"


def test_the_python_pid_is_bit_identical_to_the_built_in_one():
    with pytest.warns(UserWarning, match="controller.target"):
        built_in = chassis_sim.run(PID_CASE)
    with pytest.warns(UserWarning, match="controller.target"):
        python = chassis_sim.run(PID_CASE, controller=chassis_sim.PidController())
    assert python.status == "completed"
    assert list(python.timeseries.columns) == list(built_in.timeseries.columns)
    assert "ctrl_pid_u" in python.timeseries.columns
    # Tolerance 0: every value's bits, NaN included, and the hash over them.
    assert python.timeseries.to_numpy().tobytes() == built_in.timeseries.to_numpy().tobytes()
    assert python.result_hash == built_in.result_hash
    # The controller acted: its output moved the cylinders.
    assert python.timeseries["ctrl_pid_u"].abs().max() > 0.05


def test_another_gain_gives_another_run():
    a = chassis_sim.run(PID_CASE, controller=chassis_sim.PidController())
    b = chassis_sim.run(PID_CASE, controller=chassis_sim.PidController(
        gains=chassis_sim.PidGains(kp=0.05)))
    assert a.result_hash != b.result_hash


class RaisesAt:
    def __init__(self, t_s, exc):
        self.t_s, self.exc = t_s, exc

    def update(self, obs):
        if obs["time_s"] >= self.t_s:
            raise self.exc
        return {}


def test_an_exception_in_the_controller_fails_the_run_with_its_traceback():
    r = chassis_sim.run("validation/park_30deg", controller=RaisesAt(1.0, ZeroDivisionError("x")))
    assert r.status == "failed"
    failure = r.summary["failure"]
    assert "Traceback (most recent call last)" in failure
    assert "ZeroDivisionError: x" in failure and "in update" in failure
    assert "at t = 1.0" in failure
    assert r.verdict.splitlines()[1].startswith("FAILED")
    # The run stopped at the tick that raised.
    assert r.timeseries["time_s"].iloc[-1] < 1.1


@pytest.mark.parametrize("answer, problem", [
    ({"cylinders": {"rear_middle": "hold"}}, "unknown cylinder `rear_middle`"),
    ({"cylinders": [None] * 5}, "a list of 5 commands"),
    ({"cylinders": {"rear_left": {"rate_m_s": "fast"}}}, "cylinders.rear_left.rate_m_s"),
    ({"cylinders": {"rear_left": {"rate_m_s": 0.1, "length_m": 0.5}}}, "exactly one"),
    ({"speed_limit": 3.0}, "unknown key `speed_limit`"),
    ({"cylinders": {"rear_left": {"rate_m_s": float("nan")}}},
     "cylinders.rear_left.rate_m_s: NaN is not a finite number"),
    ({"cylinders": {"front_right": {"length_m": float("inf")}}},
     "cylinders.front_right.length_m: inf is not a finite number"),
    ({"speed_limit_m_s": float("-inf")}, "speed_limit_m_s: -inf is not a finite number"),
    (42, "update returned int"),
])
def test_a_command_that_cannot_be_read_fails_the_run_naming_it(answer, problem):
    class Answers:
        def update(self, obs):
            return answer

    r = chassis_sim.run("validation/park_30deg", controller=Answers())
    assert r.status == "failed"
    assert problem in r.summary["failure"]


def test_a_dataclass_command_and_signals_are_read():
    @dataclasses.dataclass
    class Cmd:
        cylinders: dict
        speed_limit_m_s: float
        signals: list

    class Holds:
        name = "holds"

        def signal_names(self):
            return ["holds.time"]

        def update(self, obs):
            return Cmd(cylinders={}, speed_limit_m_s=None, signals=[obs["time_s"]])

    r = chassis_sim.run("validation/park_30deg", controller=Holds())
    assert r.status == "completed"
    ts = r.timeseries
    assert "ctrl_holds_time" in ts.columns
    assert ts["ctrl_holds_time"].iloc[-1] > 0.9 * ts["time_s"].iloc[-1]


def test_an_object_without_update_is_refused():
    with pytest.raises(TypeError, match="update"):
        chassis_sim.run("validation/park_30deg", controller=object())


def test_ctrl_c_stops_a_run_and_leaves_its_folder_as_it_was(tmp_path, ctrl_c):
    first = chassis_sim.run("validation/park_30deg", out=tmp_path)
    before = (tmp_path / "summary.json").read_bytes()
    # A park of 300 s takes seconds of wall time in any build: the interrupt comes mid-run.
    ctrl_c(0.3)
    with pytest.raises(KeyboardInterrupt):
        chassis_sim.run("validation/park_30deg", set={"manoeuvre.duration_s": 300.0},
                        out=tmp_path)
    assert (tmp_path / "summary.json").read_bytes() == before
    assert first.status == "completed"


def test_ctrl_c_inside_a_python_controller_stops_the_run():
    r = RaisesAt(2.0, KeyboardInterrupt())
    with pytest.raises(KeyboardInterrupt):
        chassis_sim.run("validation/park_30deg", controller=r)


def test_the_interpreter_is_released_while_stepping():
    # A Python thread runs while a run steps on the main thread.
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        start = time.perf_counter()
        chassis_sim.run(PID_CASE)
        wall_s = time.perf_counter() - start
    finally:
        stop.set()
        t.join()
    # The thread waits 1 ms a tick: held, the interpreter would let it run a tick or two.
    assert len(ticks) > 0.2 * wall_s * 1000, (len(ticks), wall_s)
