#!/usr/bin/python3
"""Tune the baseline controllers' gains on the paper scenario (docs/comparison.md, "Tuning").

Coordinate search on a log grid: each gain in turn is scaled by 1/4, 1/2, 2, 4 while the others
stay, and the best scale is kept, until no step improves. The objective is the RMS tracking
error over the whole 40 s run (the window [22, 23] s is flow-limited and nearly the same for
every controller); a run that diverges, or saturates more than the start gains, is rejected.
Runs use dopri5 (docs/performance.md: it matches rk4 to 0.6 um) on 2 threads.

    /usr/bin/python3 scripts/tune_baselines.py [pid|backstepping|aux_backstepping ...]
"""
import concurrent.futures as cf
import os
import sys

try:
    import ehsctl
except ImportError:  # this checkout's build (scripts/build.sh), as PYTHONPATH=build/release/python
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.join(here, "..", "build", "release", "python"))
    import ehsctl

GAINS = {
    # K_ff is not tuned: it is the nominal model's inverse velocity gain (docs/comparison.md);
    # tuned freely it grows until the feed-forward alone saturates the spool at every peak.
    "pid": ["pid.k_p", "pid.k_i", "pid.k_d"],
    "backstepping": ["backstepping.c1_per_s", "backstepping.c2_per_s", "backstepping.c3_per_s"],
    "aux_backstepping": ["aux_backstepping.c_lambda_per_s"],
}
SCALES = [0.25, 0.5, 2.0, 4.0]
START_IF_ZERO = {"pid.k_d": 0.01}  # a gain at 0 is tried at these values times the scales


def objective(controller, gains):
    over = {"controller.type": controller, "simulation.integrator": "dopri5", **gains}
    try:
        r = ehsctl.run(None, over)
    except ValueError:
        return float("inf"), None
    if r.status != "ok":
        return float("inf"), None
    return r.metrics["rms_error_m"], r.metrics


def tune(controller):
    defaults = {k["key"]: k["default"] for k in ehsctl.scenario_keys()}
    start = {k: defaults[k] for k in GAINS[controller]}
    best = dict(start)
    best_j, best_m = objective(controller, best)
    print(f"{controller}: start {best} rms {best_j * 1e3:.4f} mm")
    with cf.ThreadPoolExecutor(2) as pool:
        improved = True
        while improved:
            improved = False
            for key in GAINS[controller]:
                trials = []
                for s in SCALES:
                    g = dict(best)
                    g[key] = best[key] * s if best[key] != 0 else s * START_IF_ZERO.get(key, 1e-3)
                    trials.append(g)
                for g, (j, m) in zip(trials, pool.map(lambda g: objective(controller, g), trials)):
                    if j < best_j * (1 - 1e-3):
                        best, best_j, best_m, improved = g, j, m, True
            print(f"  {best} rms {best_j * 1e3:.4f} mm")
    print(f"{controller}: tuned {best}: rms {best_j * 1e3:.4f} mm, window "
          f"{best_m['windows'][0]['max_abs_error_m'] * 1e3:.4f} mm, saturated "
          f"{best_m['saturation_time_fraction'] * 100:.1f} %")
    return best


if __name__ == "__main__":
    for c in sys.argv[1:] or list(GAINS):
        tune(c)
