"""Your own controller in Python: the built-in PID written again as a callable, run in
sampled mode with ehsctl.run(scenario, controller=...), and checked against ehsctl's own PID
on the same scenario.

The callable is u = f(t, y, y_dot, p_L, ref), ref = (y_d, dy_d, ddy_d, dddy_d), called every
simulation.sample_time_s; its state is its own (here an object's attributes). The update is
ehs/core/control/pid.cpp's, with the explicit Euler step over T_s that every built-in law
takes in sampled mode (sampled_controller.hpp):

    e = y_d - y
    x_f' = N (e - x_f)                                 derivative filter K_d s / (1 + s/N)
    u = K_p e + x_I + K_d x_f' + K_ff dy_d
    x_I' = K_i e - (u - sat(u)) / T_t                  back-calculation anti-windup

    python3 examples/own_controller.py        (the module built: PYTHONPATH=build/release/python)
"""
import os
import sys
import time

try:
    import ehsctl
except ImportError:  # not installed: the module of the build tree
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "release", "python"))
    import ehsctl


class Pid:
    def __init__(self, scenario):
        self.kp, self.ki, self.kd = scenario["pid.k_p"], scenario["pid.k_i"], scenario["pid.k_d"]
        self.n = scenario["pid.derivative_filter_rad_s"]
        self.kff = scenario["pid.feedforward_s"]
        self.tt = scenario["pid.tracking_time_s"]
        self.lo, self.hi = scenario["valve.spool_lower_m"], scenario["valve.spool_upper_m"]
        self.ts = scenario["simulation.sample_time_s"]
        self.x_i = 0.0  # integrator
        self.x_f = 0.0  # derivative filter
        self.calls = 0

    def __call__(self, t, y, y_dot, p_L, ref):
        self.calls += 1
        e = ref[0] - y
        rate_f = self.n * (e - self.x_f)
        u = self.kp * e + self.x_i + self.kd * rate_f + self.kff * ref[1]
        sat = self.lo if u < self.lo else (self.hi if u > self.hi else u)
        rate_i = self.ki * e - (u - sat) / self.tt
        self.x_i += self.ts * rate_i
        self.x_f += self.ts * rate_f
        return u


def main():
    scenario = ehsctl.Scenario.paper({"simulation.mode": "sampled", "controller.type": "pid"})
    builtin = ehsctl.run(scenario)
    pid = Pid(scenario)
    t0 = time.perf_counter()
    mine = ehsctl.run(scenario, controller=pid)
    wall = time.perf_counter() - t0
    gap = max(abs(a - b) for a, b in zip(mine.y, builtin.y))
    print(f"{mine.controller}: {pid.calls} calls in {wall:.2f} s ({wall / pid.calls * 1e6:.2f} us per sample, "
          f"the run included); built-in pid {builtin.wall_time_s:.3f} s")
    print(f"max |y_python - y_builtin| = {gap:.3e} m over {len(mine)} samples; "
          f"window max |e| {mine.metrics['windows'][0]['max_abs_error_m'] * 1e3:.4f} mm "
          f"(built-in {builtin.metrics['windows'][0]['max_abs_error_m'] * 1e3:.4f} mm)")
    if gap > 1e-9:
        sys.exit("the Python PID does not match the built-in one to 1e-9 m")


if __name__ == "__main__":
    main()
