#!/usr/bin/env python3
"""The paper's Figure 6 from Python: the tracking error e = y_d - y with and without the NN
term, over the whole run and zoomed on [22, 23] s, where the spool is held at its upper limit.

    python3 examples/paper.py                      # writes results/python/fig6.png
    python3 examples/paper.py out.png --scenario scenarios/paper.toml

Both cases run at once in two threads: ehsctl.run() releases the GIL while it simulates.
"""
import argparse
import os
from concurrent.futures import ThreadPoolExecutor

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

try:
    import ehsctl  # noqa: E402  (installed: pip, or ehsctl.pth)
except ImportError:  # this checkout's build (scripts/build.sh), as PYTHONPATH=build/release/python
    import sys

    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.join(here, "..", "build", "release", "python"))
    import ehsctl  # noqa: E402

PAPER_MM = {"proposed": 2.27, "without_nn": 2.83}  # the paper's max |e| over [22, 23] s
COLOURS = {"proposed": "#1f77b4", "without_nn": "#d62728"}
LABELS = {"proposed": "with NN (proposed)", "without_nn": "without NN"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default="results/python/fig6.png", help="PNG to write")
    ap.add_argument("--scenario", help="scenario file (default: the paper's Section V)")
    args = ap.parse_args()

    base = ehsctl.Scenario.from_file(args.scenario) if args.scenario else ehsctl.Scenario.paper()
    cases = {
        "proposed": base.with_overrides({"controller.nn_enabled": True}),
        "without_nn": base.with_overrides({"controller.nn_enabled": False}),
    }
    # The paper's numbers belong beside the paper's scenario only.
    paper = cases["proposed"] == ehsctl.Scenario.paper()
    with ThreadPoolExecutor(max_workers=2) as pool:
        runs = dict(zip(cases, pool.map(ehsctl.run, cases.values())))

    fig, (whole, zoom) = plt.subplots(2, 1, figsize=(10, 7), constrained_layout=True)
    fig.suptitle("Figure 6: tracking error e = y_d - y of both cases")
    for name in ("without_nn", "proposed"):
        r = runs[name]
        if r.status != "ok":
            print(f"{name}: the simulation diverged at t = {r.t_end_s:g} s")
        window = next((w for w in r.metrics["windows"] if (w["t0"], w["t1"]) == (22.0, 23.0)), None)
        label = LABELS[name]
        if window and window["samples"]:
            label += f", max |e| over [22, 23] s = {window['max_abs_error_m'] * 1e3:.2f} mm"
            print(f"{name:>10}: max |e| over [22, 23] s = {window['max_abs_error_m'] * 1e3:.4f} mm"
                  + (f"   (paper: {PAPER_MM[name]:.2f} mm)" if paper else ""))
        for ax in (whole, zoom):
            ax.plot(r.t, r.e * 1e3, color=COLOURS[name], lw=1.2, label=label)

    whole.set_title("whole run")
    whole.set_xlim(0, runs["proposed"].t[-1])
    whole.legend(loc="upper right")
    zoom.set_title("zoom on the paper's window [22, 23] s")
    zoom.set_xlim(22, 23)
    inside = (runs["proposed"].t >= 22) & (runs["proposed"].t <= 23)
    if inside.any():
        lo = min(float(runs[n].e[inside].min()) for n in runs) * 1e3
        hi = max(float(runs[n].e[inside].max()) for n in runs) * 1e3
        hi = max(hi, max(PAPER_MM.values())) if paper else hi
        zoom.set_ylim(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo))
    for name, mm in PAPER_MM.items() if paper else ():
        zoom.axhline(mm, color=COLOURS[name], ls="--", lw=1, label=f"paper's max |e|, {LABELS[name]}: {mm} mm")
    zoom.legend(loc="lower right", fontsize=9)
    for ax in (whole, zoom):
        ax.set_xlabel("t [s]")
        ax.set_ylabel("e [mm]")
        ax.grid(alpha=0.3)

    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
