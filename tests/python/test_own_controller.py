"""ehsctl.run(scenario, controller=f): a law written in Python, in sampled mode. The built-in
PID written again in Python (examples/own_controller.py) gives the built-in PID's run."""
import importlib.util
import math
import pathlib

import numpy as np
import pytest

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "own_controller.py"
SAMPLED = {"simulation.mode": "sampled", "controller.type": "pid", "simulation.duration_s": 4.0,
           "metrics.windows_s": [[3.0, 4.0]]}


def example():
    spec = importlib.util.spec_from_file_location("own_controller", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_python_pid_is_the_builtin_pid(ehsctl):
    s = ehsctl.Scenario.paper(SAMPLED)
    builtin = ehsctl.run(s)
    pid = example().Pid(s)
    mine = ehsctl.run(s, controller=pid)
    assert pid.calls == 40001  # t = 0, 1e-4, ..., 4 s
    assert mine.controller == "python:Pid"
    # The same operations in the same order: equal to the last bit (the issue asks 1e-9 m).
    assert np.max(np.abs(mine.y - builtin.y)) <= 1e-9
    assert np.array_equal(mine.u, builtin.u)
    assert mine.metrics["max_abs_error_m"] == builtin.metrics["max_abs_error_m"]


def test_the_controller_sees_the_sample_times_and_the_reference(ehsctl):
    seen = []

    def hold(t, y, y_dot, p_L, ref):
        seen.append((t, y, ref))
        return 0.0

    r = ehsctl.run(overrides={"simulation.mode": "sampled", "simulation.duration_s": 0.01}, controller=hold)
    ts = [t for t, _, _ in seen]
    assert ts == [k * 1e-4 for k in range(101)]  # t_k = k*T_s, computed as the loop does
    assert all(len(ref) == 4 for _, _, ref in seen)
    assert seen[0][2][0] == r.y_d[0] and seen[0][1] == r.y[0]
    assert np.all(r.u == 0.0) and r.status == "ok"


def test_refusals_and_errors(ehsctl):
    with pytest.raises(ehsctl.ScenarioError, match="sampled mode"):
        ehsctl.run(controller=lambda *a: 0.0)  # the paper's scenario is continuous
    sampled = {"simulation.mode": "sampled", "simulation.duration_s": 0.01}
    with pytest.raises(TypeError, match="callable"):
        ehsctl.run(overrides=sampled, controller=3)
    with pytest.raises(TypeError, match="must return a real number"):
        ehsctl.run(overrides=sampled, controller=lambda *a: "u")
    # Text that float() would read, bytes, complex, True, an array, an int beyond a double: each
    # a TypeError naming what came back (float() took the first ones as numbers).
    import numpy as np
    for bad in (" 1e-3 ", b"0.001", 1e-3 + 0j, np.complex128(1e-3), True, np.array([1e-3, 0.0]),
                np.array(1e-3 + 0j), 10**400):
        with pytest.raises(TypeError, match="must return a real number"):
            ehsctl.run(overrides=sampled, controller=lambda *a, u=bad: u)
    # Real numbers of every kind are taken: int, NumPy scalars, a 0-d array.
    for good in (0, np.float32(1e-4), np.int64(0), np.array(2e-4), np.float64(-1e-4)):
        r = ehsctl.run(overrides=sampled, controller=lambda *a, u=good: u)
        assert r.status == "ok" and r["u"][-1] == pytest.approx(float(good)), good

    def boom(t, *a):
        if t > 0.005:
            raise RuntimeError("my law failed")
        return 0.0

    with pytest.raises(RuntimeError, match="my law failed"):
        ehsctl.run(overrides=sampled, controller=boom)
    # A non-finite u is a fault naming u, as for a built-in law; the run stops there.
    r = ehsctl.run(overrides=sampled, controller=lambda t, *a: math.nan if t > 0.005 else 0.0)
    assert r.status == "fault" and r.t_end_s < 0.006
