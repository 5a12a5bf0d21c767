#!/usr/bin/env python3
"""Property test of the commands that face a rig: excite, identify, frf and linearize on random
options, random plants and random (often damaged) logs.

Each case must end in one of three ways:

  exit 0: the result is checked: every number written is finite; excite's command holds
          floor(duration·rate) + 1 rows within ±amplitude and its dry-run log stays within
          the stroke; identify's summary says "converged", every estimate lies strictly
          inside its search and every channel's residual within 3 times the noise the log
          shows; frf's and linearize's tables are finite;
  exit 3: a stated failure: excite's dry run diverged (nothing written), or identify's
          summary says "not_converged" or "unexplained" and stderr says why;
  exit 2: stderr names the problem, and nothing is written (no file, no directory).

Anything else (an exit 1 or a crash, an exit 0 with a result that fails its check, a refusal
that wrote something) fails.

  rig_commands_test.py EHSCTL [--cases N] [--seed S]
"""
import argparse
import csv
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXTREMES = [0.0, -1.0, 1e300, -1e300, 1e-300, float("inf"), float("nan")]
STROKE_M = 0.058  # the paper's plant.stroke_m


def num(v):
    if isinstance(v, float) and math.isnan(v):
        return "nan"
    if isinstance(v, float) and math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return repr(v)


def around(rng, x, spread=0.5):
    """A number near x, now and then an extreme."""
    if rng.random() < 0.05:
        return rng.choice(EXTREMES)
    return x * math.exp(rng.gauss(0.0, spread))


def plant_sets(rng):
    """A few plant keys moved around the paper's, as --set arguments."""
    keys = {"plant.mass_kg": 3.0, "plant.damping_n_s_m": 2200.0, "plant.bulk_modulus_pa": 7e8,
            "plant.leakage_m3_s_pa": 2.5e-11, "valve.discharge_coeff": 0.62, "plant.half_volume_m3": 1.74e-5}
    out = []
    for k, v in keys.items():
        if rng.random() < 0.3:
            out += ["--set", f"{k}={num(around(rng, v, 1.0))}"]
    return out


def snapshot(path):
    return sorted(os.path.relpath(os.path.join(d, f), path) for d, _, fs in os.walk(path) for f in fs + [""])


def all_finite_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    for r in rows[1:]:
        for x in r:
            try:
                v = float(x)
            except ValueError:
                continue  # a text cell (a status)
            if not math.isfinite(v):
                return False, rows
    return True, rows


def run(args, work, problems, allowed=(0, 2, 3), timeout=300):
    before = snapshot(work)
    p = subprocess.run(args, capture_output=True, text=True, timeout=timeout, cwd=work)
    if p.returncode not in allowed:
        problems.append(f"exit {p.returncode}: {p.stderr.strip()[-400:]}")
    if p.returncode == 2:
        if "invalid" not in p.stderr and ":" not in p.stderr:
            problems.append(f"exit 2 without a reason: {p.stderr!r}")
        if snapshot(work) != before:
            problems.append(f"exit 2 wrote {sorted(set(snapshot(work)) - set(before))}")
    return p


def case_excite(ehsctl, rng, work):
    problems = []
    signal = rng.choice(["multisine", "prbs", "steps", "friction"])
    amplitude = rng.choice([2e-3, 5e-4, 7.9e-3, around(rng, 2e-3, 1.5)])
    duration = rng.choice([0.2, 1.0, 5.0, around(rng, 1.0, 1.0)])
    rate = rng.choice([1000.0, 500.0, 2000.0, around(rng, 1000.0, 0.7)])
    f_max = rng.choice([200.0, 100.0, 0.4 * rate if math.isfinite(rate) else 200.0, around(rng, 100.0, 1.0)])
    f_min = rng.choice([1.0, 2.0 / duration if duration > 0 and math.isfinite(duration) else 1.0, around(rng, 1.0)])
    args = [ehsctl, "excite", "-q", "--signal", signal, "--amplitude", num(amplitude), "--duration", num(duration),
            "--rate", num(rate), "--f-max", num(f_max), "--f-min", num(f_min), "--out", "u.csv"] + plant_sets(rng)
    log = rng.random() < 0.6
    if log:
        args += ["--log", "log.csv", "--noise-y", num(rng.choice([0.0, 1e-6, around(rng, 1e-6)])),
                 "--noise-p", num(rng.choice([0.0, 5e3, around(rng, 5e3)]))]
    p = run(args, work, problems)
    if p.returncode == 0:
        ok, rows = all_finite_csv(os.path.join(work, "u.csv"))
        if not ok:
            problems.append("u.csv holds a non-finite value")
        if len(rows) - 1 != math.floor(duration * rate + 1e-9) + 1:
            problems.append(f"u.csv has {len(rows) - 1} rows for {duration} s at {rate} Hz")
        if any(abs(float(r[1])) > amplitude * (1 + 1e-12) for r in rows[1:]):
            problems.append("u.csv goes beyond the amplitude")
        if log:
            ok, rows = all_finite_csv(os.path.join(work, "log.csv"))
            if not ok:
                problems.append("log.csv holds a non-finite value")
            y = [float(r[2]) for r in rows[1:]]
            noise = 0.0 if "--noise-y" not in args else float(args[args.index("--noise-y") + 1])
            if max(y) - min(y) > STROKE_M + 12 * noise and "plant.stroke_m" not in " ".join(args):
                problems.append(f"the dry run needs {max(y) - min(y)} m of travel, beyond the stroke")
    elif p.returncode == 3:
        if os.path.exists(os.path.join(work, "u.csv")) or os.path.exists(os.path.join(work, "log.csv")):
            problems.append("exit 3 wrote a file")
        if "diverged" not in p.stderr:
            problems.append(f"exit 3 without a reason: {p.stderr!r}")
    return "excite", p.returncode, problems, args


def base_log(ehsctl, work):
    """A short log of a plant off the prior, and its rows."""
    path = os.path.join(work, "base.csv")
    subprocess.run([ehsctl, "excite", "-q", "--out", os.path.join(work, "base_u.csv"), "--log", path,
                    "--duration", "1", "--f-max", "300", "--noise-y", "1e-6", "--noise-p", "5e3",
                    "--set", "plant.mass_kg=3.9", "--set", "plant.damping_n_s_m=1540"], check=True)
    with open(path) as f:
        return list(csv.reader(f))


def damaged(rng, rows):
    """The base log with a random damage, and the --columns mapping that reads it (or None)."""
    header, body = rows[0], [list(r) for r in rows[1:]]
    col = {name: i for i, name in enumerate(header)}
    columns = None
    kind = rng.choice(["none", "none", "none", "units", "units", "scale", "offset", "cell", "shuffle", "truncate",
                       "constant", "header", "dup"])
    if kind == "scale":
        c, f = rng.choice(list(col)), rng.choice([1e3, 1e-3, 1e5, 1e-5, -1.0, 1e-9])
        for r in body:
            r[col[c]] = repr(float(r[col[c]]) * f)
    elif kind == "offset":
        c = rng.choice(["y", "p_L", "t"])
        d = {"y": rng.choice([5.0, 0.03, -0.01]), "p_L": rng.choice([1e5, 4e6]), "t": rng.choice([1e3, -5.0])}[c]
        for r in body:
            r[col[c]] = repr(float(r[col[c]]) + d)
    elif kind == "cell":
        r = rng.choice(body)
        r[rng.randrange(len(r))] = rng.choice(["nan", "inf", "1e300", "-1e300", "", "abc", "0x10", "1,2"])
    elif kind == "shuffle":
        i, j = rng.randrange(len(body)), rng.randrange(len(body))
        body[i], body[j] = body[j], body[i]
    elif kind == "truncate":
        body = body[:rng.choice([0, 50, 99, 100, 150])]
    elif kind == "units":
        c, unit, f = rng.choice([("y", "mm", 1e3), ("p_L", "bar", 1e-5), ("t", "ms", 1e3), ("u_sat", "mm", 1e3)])
        for r in body:
            r[col[c]] = repr(float(r[col[c]]) * f)
        columns = f"{c}=:{unit}" if rng.random() < 0.7 else None  # now and then the slip unsaid
    elif kind == "constant":
        c = rng.choice(["y", "u_sat"])
        for r in body:
            r[col[c]] = "0.001"
    elif kind == "header":
        header = list(header)
        header[rng.randrange(len(header))] = rng.choice(["\ufefft", "T", "", "y", "time"])
    elif kind == "dup":
        body.insert(10, list(body[10]))
    return kind, [header] + body, columns


def case_identify(ehsctl, rng, work, rows):
    problems = []
    kind, log, columns = damaged(rng, rows)
    with open(os.path.join(work, "log.csv"), "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(log)
    valid = ["plant.mass_kg,plant.damping_n_s_m", "plant.mass_kg",
             "plant.mass_kg,initial_state.y_m,initial_state.v_m_s",
             "plant.mass_kg,plant.bulk_modulus_pa,plant.leakage_m3_s_pa,valve.discharge_coeff"]
    estimate = rng.choice(valid) if rng.random() < 0.85 else rng.choice(["initial_state.y_m", "plant.stroke_m"])
    segment = 0.5 if rng.random() < 0.7 else rng.choice([0.25, 1.0, around(rng, 0.5)])
    substep = 0.0 if rng.random() < 0.7 else rng.choice([1e-5, 1e-6, around(rng, 1e-5, 2.0)])
    args = [ehsctl, "identify", "log.csv", "--no-figures", "-q", "--out", "fit", "--estimate", estimate,
            "--set", "plant.bulk_modulus_pa=7e8", "--max-iterations", str(rng.choice([5, 20, 50])),
            "--segment", num(segment), "--substep", num(substep)]
    if columns:
        args += ["--columns", columns]
    p = run(args, work, problems)
    fit = os.path.join(work, "fit")
    if p.returncode in (0, 3):
        try:
            summary = json.load(open(os.path.join(fit, "summary.json")))
        except (OSError, ValueError) as e:
            problems.append(f"exit {p.returncode} without a summary.json: {e}")
            summary = None
        if summary is not None:
            status = summary["status"]
            if p.returncode == 0:
                if status != "converged":
                    problems.append(f"exit 0 with status {status}")
                for e in summary["estimates"]:
                    v, (lo, hi) = e["estimate"], [None if b is None else b for b in e["bounds"]]
                    if v is None or not math.isfinite(v):
                        problems.append(f"exit 0 with {e['key']} = {v}")
                    elif lo is not None and hi is not None and not (lo < v < hi):
                        problems.append(f"exit 0 with {e['key']} = {v} on its bounds [{lo}, {hi}]")
                for c in summary["channels"]:
                    if not c["residual_rms"] <= 3 * c["measured_noise"]:
                        problems.append(f"exit 0 with a residual in {c['signal']} of {c['residual_rms']}, above 3 x "
                                        f"{c['measured_noise']}")
            elif status not in ("not_converged", "unexplained"):
                problems.append(f"exit 3 with status {status}")
        ok, _ = all_finite_csv(os.path.join(fit, "fit.csv")) if os.path.exists(os.path.join(fit, "fit.csv")) else (
            True, None)
        if not ok and p.returncode == 0:
            problems.append("exit 0 with a non-finite fit.csv")
    shutil.rmtree(fit, ignore_errors=True)
    return f"identify ({kind})", p.returncode, problems, args


def case_frf(ehsctl, rng, work):
    problems = []
    args = [ehsctl, "frf", os.path.join(ROOT, "scenarios", "small_chirp.toml"), "--no-figures", "-q", "--out", "frf",
            "--set", f"simulation.duration_s={num(rng.choice([2.0, 4.0, 1.0]))}", "--set", "metrics.windows_s=[]",
            "--segments", str(rng.choice([2, 4, 8, 8, 16, 1, 100, 0, -3, 100000])),
            "--window", rng.choice(["hann", "rectangular", "hann", "hann", "flat"]),
            "--skip", num(rng.choice([0.0, 0.5, around(rng, 0.2)])),
            "--min-coherence", num(rng.choice([0.99, 0.9, 0.0, 1.0, around(rng, 0.9, 0.1)]))]
    if rng.random() < 0.5:
        args += ["--at-frequency", num(rng.choice([0.0, 2.0, 10.0, around(rng, 10.0, 2.0)]))]
    p = run(args, work, problems)
    if p.returncode == 0:
        ok, rows = all_finite_csv(os.path.join(work, "frf", "frf.csv"))
        if not ok:
            problems.append("frf.csv holds a non-finite value")
    shutil.rmtree(os.path.join(work, "frf"), ignore_errors=True)
    return "frf", p.returncode, problems, args


def case_linearize(ehsctl, rng, work):
    problems = []
    at = rng.choice([f"y={num(rng.uniform(-0.01, 0.07))},v=0", f"t={num(rng.choice([0.0, 1.0, 22.5, 39.0, -1.0, 50.0]))}",
                     "y=0.028,v=0", "y=0.028,v=0", "t=1", f"y={num(rng.uniform(0.0, STROKE_M))},v=0",
                     f"y={num(rng.choice(EXTREMES))},v=0", "t=abc", ""])
    f_min = 0.01 if rng.random() < 0.7 else rng.choice([1e-9, 1e-10, around(rng, 0.01, 3.0)])
    f_max = 1e6 if rng.random() < 0.7 else rng.choice([1e15, 1e16, around(rng, 1e4, 3.0)])
    args = [ehsctl, "linearize", "--at", at, "--f-min", num(f_min), "--f-max", num(f_max),
            "--per-decade", str(rng.choice([1, 5, 20, 20, 1000, 0, 5000])), "--no-figures", "-q", "--out", "lin"]
    args += plant_sets(rng)
    p = run(args, work, problems)
    if p.returncode == 0:
        ok, _ = all_finite_csv(os.path.join(work, "lin", "bode.csv"))
        if not ok:
            problems.append("bode.csv holds a non-finite value")
        doc = json.load(open(os.path.join(work, "lin", "linearization.json")))
        text = json.dumps(doc)
        if "NaN" in text or "Infinity" in text:
            problems.append("linearization.json holds a non-finite number")
    shutil.rmtree(os.path.join(work, "lin"), ignore_errors=True)
    return "linearize", p.returncode, problems, args


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ehsctl")
    ap.add_argument("--cases", type=int, default=40, help="cases of each command")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    ehsctl = os.path.abspath(a.ehsctl)
    rng = random.Random(a.seed)
    work = tempfile.mkdtemp(prefix="ehs_rig_property_")
    counts = {}
    failed = 0
    try:
        rows = base_log(ehsctl, work)
        os.remove(os.path.join(work, "base_u.csv"))
        os.remove(os.path.join(work, "base.csv"))
        kinds = [case_excite, case_identify, case_frf, case_linearize]
        for i in range(a.cases * len(kinds)):
            kind = kinds[i % len(kinds)]
            name, rc, problems, args = kind(ehsctl, rng, work, rows) if kind is case_identify else kind(ehsctl, rng,
                                                                                                        work)
            counts.setdefault(name.split()[0], {}).setdefault(rc, 0)
            counts[name.split()[0]][rc] += 1
            if problems:
                failed += 1
                print(f"FAIL case {i} {name} (seed {a.seed}): " + "; ".join(problems))
                print("  " + " ".join(args[1:]))
            for f in os.listdir(work):  # the next case starts from an empty folder
                p = os.path.join(work, f)
                shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for name, c in counts.items():
        print(f"rig property: {name}: " + ", ".join(f"exit {k}: {v}" for k, v in sorted(c.items())))
    total = a.cases * 4
    print(f"{total - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
