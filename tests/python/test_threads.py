"""run() releases the GIL while it simulates, and Ctrl-C still stops it."""
import _thread
import threading
import time

import numpy as np
import pytest

# rk4 at dt = 1e-5: a run long enough to watch (the default integrator takes a tenth of it);
# 40 s of simulated time, since 10 s took only 0.17 s of wall time on a fast machine.
LONG_RUN = {"simulation.duration_s": 40.0, "simulation.integrator": "rk4"}


def test_another_thread_runs_while_run_simulates(ehsctl):
    go, finished = threading.Event(), threading.Event()
    span = []

    def work():
        go.wait()
        t0 = time.perf_counter()
        ehsctl.run(overrides=LONG_RUN)
        span.extend([t0, time.perf_counter()])
        finished.set()

    worker = threading.Thread(target=work)
    worker.start()
    go.set()
    ticks = []
    while not finished.is_set():  # pure Python: every iteration needs the GIL
        ticks.append(time.perf_counter())
    worker.join()
    t0, t1 = span
    # 40 s of simulated time take well over 0.2 s of wall time (0.7 s to 1.6 s in a release build).
    assert t1 - t0 > 0.2
    # Were the GIL held through the simulation, this loop would make no progress between t0
    # and t1; released, it waits only for the worker's Python parts and its brief checks for
    # Ctrl-C (a few switch intervals of 5 ms each).
    during = [t0] + [t for t in ticks if t0 < t < t1] + [t1]
    gaps = np.diff(during)
    assert len(during) > 1000
    assert gaps.max() < 0.25 * (t1 - t0), f"the main thread stalled {gaps.max():.3f} s of a {t1 - t0:.3f} s run"


def test_runs_in_threads_give_the_same_results(ehsctl):
    cases = [{"plant.mass_kg": m, "simulation.duration_s": 1.0, "metrics.windows_s": []} for m in (3.0, 4.5)]
    alone = [ehsctl.run(overrides=c) for c in cases]
    together = [None, None]
    threads = [threading.Thread(target=lambda i=i: together.__setitem__(i, ehsctl.run(overrides=cases[i])))
               for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, together):
        for name in a.columns:
            assert np.array_equal(a[name], b[name])
        assert a.metrics == b.metrics
    assert not np.array_equal(alone[0].y, alone[1].y)


def test_keyboard_interrupt_stops_a_run(ehsctl):
    full = ehsctl.run(overrides=LONG_RUN).wall_time_s
    timer = threading.Timer(0.1 * full, _thread.interrupt_main)  # as Ctrl-C does, in the main thread
    timer.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            ehsctl.run(overrides=LONG_RUN)
    finally:
        timer.cancel()
    assert time.perf_counter() - t0 < 0.6 * full
