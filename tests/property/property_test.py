#!/usr/bin/env python3
"""Property test over the scenario space: `ehsctl run` and ehsctl.run() on random scenarios.

Scenarios are drawn at random from the keys `ehsctl check --keys` lists (every key: plant,
valve, every controller and its gains, every reference, load, sensor, integrator and mode),
each key either left at its default, moved around it, or (rarely) given a value outside its
range, on short horizons. Each case must end in one of three ways, and agree between the
program and the Python module:

  exit 0: summary.json says "ok", the run reached simulation.duration_s, and timeseries.csv
          has one finite row per output time (floor(T/Δ) + 1, and T itself when T is not a
          multiple of Δ);
  exit 3: summary.json says "diverged", "fault" or "unresolved" (an adaptive integrator
          that could not meet its tolerance at its floor dt), stderr says why and when, and the
          CSV stops inside the horizon;
  exit 2: stderr names the problem, and --out stays empty.

Anything else (an exit 1, a crash, an "ok" with missing rows, a non-finite value) fails.

  property_test.py EHSCTL [--cases N] [--seed S] [--no-python]
"""
import argparse
import csv
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXTREMES = [0.0, -1.0, 1e300, -1e300, 1e-300, float("inf"), float("nan")]


def schema(ehsctl):
    """(key, default text, allowed text) for every key, from `ehsctl check --keys`."""
    out = subprocess.run([ehsctl, "check", "--keys"], capture_output=True, text=True, check=True).stdout
    rows = []
    for line in out.splitlines()[2:]:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 4:
            rows.append((cells[0].strip("`"), cells[2].strip("`"), cells[3]))
    return rows


def toml_text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_text(x) for x in v) + "]"
    raise TypeError(v)


def move(rng, x):
    """A number near x (a factor e^N(0,1)), now and then 0, its opposite, or an extreme."""
    r = rng.random()
    if r < 0.02:
        return rng.choice(EXTREMES)
    if x == 0.0 or not math.isfinite(x):
        return rng.choice([0.0, 10 ** rng.uniform(-8, 2), -(10 ** rng.uniform(-8, 2))]) if r < 0.5 else x
    y = x * math.exp(rng.gauss(0.0, 0.5))
    return -y if r < 0.03 else y


def draw(rng, keys):
    """One scenario as {key: value}."""
    s = {}
    T = rng.choice([0.02, 0.05, 0.1, 0.1005, 0.2])
    s["simulation.duration_s"] = T
    s["simulation.dt_s"] = rng.choice([1e-5, 1e-5, 2e-5, 5e-6])
    s["simulation.output_interval_s"] = rng.choice([1e-3, 1e-3, 3e-3, 2e-5, 0.05, 0.3])
    s["simulation.mode"] = rng.choice(["continuous", "sampled"])
    s["simulation.integrator"] = rng.choice(["rk4", "dopri5", "bs3", "ros34pw2"])
    s["simulation.sample_time_s"] = rng.choice([1e-4, 2e-4, 1e-3])
    s["metrics.windows_s"] = rng.choice([[], [[0.0, T]], [[T / 2, T]]])
    for key, default, allowed in keys:
        if key in s or key in ("name", "reference.file") or rng.random() < 0.9:
            continue
        choices = re.findall(r'`"([^"`]+)"`', allowed)
        if choices:
            s[key] = rng.choice(choices)
        elif default in ("true", "false"):
            s[key] = rng.random() < 0.5
        elif key.startswith("uncertainty."):
            s[key] = rng.choice(["none", f"uniform {rng.uniform(0, 40):.3g}%", f"normal {rng.uniform(0, 20):.3g}%"])
        elif default.startswith("["):
            base = json.loads(default) or [0.01]
            n = rng.randint(1, 4)
            s[key] = [move(rng, float(base[i % len(base)])) for i in range(n)]
        else:
            try:
                x = float(default)
            except ValueError:
                continue
            if "0 or 1" in allowed:
                s[key] = rng.choice([0.0, 1.0])
            elif "integer" in allowed:
                s[key] = float(rng.randint(0, 1000))
            else:
                s[key] = move(rng, x)
    if s.get("reference.type") == "csv":
        s["reference.file"] = os.path.join(ROOT, "tests", "data", "reference", "good.csv")
    return s


def expected_rows(T, dt_out):
    q = T / dt_out
    n = round(q)
    if abs(q - n) <= 1e-9 * max(1.0, q) and n >= 1:
        return n + 1
    return math.floor(q) + 2


def check_cli(ehsctl, case, out_dir):
    """Runs the case; returns (exit code, status or None, t_end or None, problems)."""
    args = [ehsctl, "run", "-q", "--out", out_dir]
    for k, v in case.items():
        args += ["--set", f"{k}={toml_text(v)}"]
    p = subprocess.run(args, capture_output=True, text=True, timeout=300)
    problems = []
    rc = p.returncode
    if rc == 2:
        if os.environ.get("EHS_PROPERTY_VERBOSE"):
            print("  exit 2:", p.stderr.strip().splitlines()[-1][:200])
        if "invalid" not in p.stderr:
            problems.append(f"exit 2 without a reason: {p.stderr!r}")
        if os.path.exists(out_dir) and os.listdir(out_dir):
            problems.append(f"exit 2 wrote {os.listdir(out_dir)}")
        return rc, None, None, problems
    if rc not in (0, 3):
        return rc, None, None, [f"exit {rc}: {p.stderr.strip()[:500]}"]
    summary = json.load(open(os.path.join(out_dir, "summary.json")))
    c = summary["cases"][0]
    status, t_end = c["status"], c["t_end_s"]
    with open(os.path.join(out_dir, "timeseries.csv")) as f:
        rows = list(csv.reader(f))[1:]
    for r in rows:
        if not all(math.isfinite(float(x)) for x in r):
            problems.append(f"a non-finite value in the row at t = {r[0]}")
            break
    T = float(case["simulation.duration_s"])
    want = expected_rows(T, float(case["simulation.output_interval_s"]))
    if rc == 0:
        if status != "ok":
            problems.append(f"exit 0 with status {status}")
        if abs(t_end - T) > 1e-9 * T:
            problems.append(f"exit 0 but t_end = {t_end} != {T}")
        if len(rows) != want:
            problems.append(f"exit 0 with {len(rows)} rows, expected {want}")
        elif float(rows[-1][0]) != T and abs(float(rows[-1][0]) - T) > 1e-12:
            problems.append(f"the last row is at t = {rows[-1][0]}, not {T}")
    else:
        if status not in ("diverged", "fault", "unresolved"):
            problems.append(f"exit 3 with status {status}")
        if "diverged" not in p.stderr and "fault" not in p.stderr and "could not meet" not in p.stderr:
            problems.append(f"exit 3 without a reason: {p.stderr!r}")
        if not (0.0 <= t_end <= T * (1 + 1e-9)) or len(rows) > want:
            problems.append(f"exit 3 at t = {t_end} with {len(rows)} rows (horizon {T}, {want} rows)")
    return rc, status, t_end, problems


def check_python(ehsctl_module, case, rc, status, t_end, out_dir):
    problems = []
    try:
        r = ehsctl_module.run(None, overrides={k: v for k, v in case.items()})
    except ehsctl_module.ScenarioError as e:
        if rc != 2:
            problems.append(f"Python refused what the program ran (exit {rc}): {e}")
        return problems
    except Exception as e:  # anything else is a defect
        return [f"Python raised {type(e).__name__}: {e}"]
    if rc == 2:
        return [f"Python ran ({r.status}) what the program refused"]
    if r.status != status or r.t_end_s != t_end:
        problems.append(f"Python: {r.status} at {r.t_end_s}, the program: {status} at {t_end}")
    else:
        with open(os.path.join(out_dir, "timeseries.csv")) as f:
            ys = [float(row[1]) for row in list(csv.reader(f))[1:]]
        if list(r.y) != ys:
            problems.append("Python's y differs from timeseries.csv")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ehsctl")
    ap.add_argument("--cases", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-python", action="store_true")
    a = ap.parse_args()
    mod = None
    if not a.no_python:
        try:
            import ehsctl as mod  # noqa: F401
        except ImportError as e:
            print(f"property: the Python module is not importable ({e}); the program alone is tested")
    keys = schema(a.ehsctl)
    rng = random.Random(a.seed)
    counts = {0: 0, 2: 0, 3: 0}
    failed = 0
    work = tempfile.mkdtemp(prefix="ehs_property_")
    try:
        for i in range(a.cases):
            case = draw(rng, keys)
            out_dir = os.path.join(work, f"case{i}")
            rc, status, t_end, problems = check_cli(a.ehsctl, case, out_dir)
            if mod is not None and rc in (0, 2, 3):
                problems += check_python(mod, case, rc, status, t_end, out_dir)
            counts[rc] = counts.get(rc, 0) + 1
            if problems:
                failed += 1
                print(f"FAIL case {i} (seed {a.seed}): " + "; ".join(problems))
                print("  " + " ".join(f"--set '{k}={toml_text(v)}'" for k, v in case.items()))
            shutil.rmtree(out_dir, ignore_errors=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    summary = ", ".join(f"exit {k}: {v}" for k, v in sorted(counts.items()))
    print(f"property: {a.cases} cases, seed {a.seed} ({summary})")
    print(f"{a.cases - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
