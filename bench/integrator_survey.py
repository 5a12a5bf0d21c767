#!/usr/bin/env python3
"""Every shipped scenario x every controller x every continuous-mode integrator: accepted
steps, wall time and max |y - y_ref| over the output samples against rk4 at dt = 1e-6.
It measures, never asserts; the table it prints is the evidence behind `integrator = "auto"`
(docs/performance.md).

    python3 bench/integrator_survey.py [EHSCTL] [--scenarios A.toml,B.toml] [--controllers a,b]
                                       [--integrators rk4,dopri5,bs3,ros34pw2]
                                       [--set KEY=VALUE ...]

--set goes to every run but the reference (e.g. --set simulation.rel_tol=1e-6).
"""
import argparse
import csv
import json
import os
import subprocess
import tempfile
import time

INTEGRATORS = ["rk4", "dopri5", "bs3", "ros34pw2"]


def run(ehsctl, scenario, controller, out, *extra):
    t0 = time.perf_counter()
    subprocess.run([ehsctl, "run", "-q", scenario, "--set", f"controller.type={controller}",
                    "--out", out, *extra], check=True)
    wall = time.perf_counter() - t0
    case = json.load(open(os.path.join(out, "summary.json")))["cases"][0]
    y = [float(r["y"]) for r in csv.DictReader(open(os.path.join(out, "timeseries.csv")))]
    return case, y, wall


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ehsctl", nargs="?", default="build/release/ehsctl")
    ap.add_argument("--scenarios", default=",".join(
        f"scenarios/{s}.toml" for s in ["paper", "fast_sine", "scurve_load_step", "rig_servo_valve"]))
    ap.add_argument("--controllers", default=None)
    ap.add_argument("--integrators", default=",".join(INTEGRATORS))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args()
    extra = [a for kv in args.set for a in ("--set", kv)]
    if args.controllers:
        controllers = args.controllers.split(",")
    else:
        listing = subprocess.run([args.ehsctl, "controllers"], check=True, capture_output=True, text=True).stdout
        controllers = [line.split()[0] for line in listing.splitlines() if line.strip()]
    print("| scenario | controller | integrator | status | steps | max abs(y - y_ref) [um] | wall [s] |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as d:
        for scenario in args.scenarios.split(","):
            name = os.path.splitext(os.path.basename(scenario))[0]
            for c in controllers:
                ref_case, ref, _ = run(args.ehsctl, scenario, c, os.path.join(d, "ref"),
                                       "--set", "simulation.integrator=rk4", "--dt", "1e-6")
                for integ in args.integrators.split(","):
                    case, y, wall = run(args.ehsctl, scenario, c, os.path.join(d, integ),
                                        "--set", f"simulation.integrator={integ}", *extra)
                    n = min(len(y), len(ref))
                    dy = max(abs(a - b) for a, b in zip(y[:n], ref[:n]))
                    status = case["status"] if len(y) == len(ref) else f"{case['status']} ({len(y)} rows)"
                    print(f"| {name} | {c} | {integ} | {status} | {case['steps']} | {dy * 1e6:.3f} | {wall:.2f} |",
                          flush=True)


if __name__ == "__main__":
    main()
