"""ehsctl.linearize() is `ehsctl linearize`: the same models and poles, as numpy arrays."""
import json

import numpy as np
import pytest


def test_linearize_is_the_programs(ehsctl, cli, tmp_path):
    lin = ehsctl.linearize(at="t=2", out_dir=tmp_path / "py", figures=False)
    cli("linearize", "--at", "t=2", "--out", tmp_path / "cli", "--no-figures", "-q")
    d = json.load(open(tmp_path / "cli" / "linearization.json"))
    want = np.array([p["re"] + 1j * p["im"] for p in d["closed_loop_eigenvalues"]])
    assert np.array_equal(lin["closed_loop_poles"]["eigenvalues"], want)
    assert np.array_equal(lin["plant"]["A"], np.array(d["plant"]["A"]))
    assert lin["closed_loop_bandwidth_hz"] == d["closed_loop_bandwidth_hz"]
    assert (tmp_path / "py" / "linearization.json").read_text() == (tmp_path / "cli" / "linearization.json").read_text()
    # The Bode is C (jωI − A)⁻¹ B + D of the returned plant model, by an independent solve.
    p = lin["plant"]
    w = 2 * np.pi * lin["f_hz"][40]
    g = (p["C"] @ np.linalg.solve(1j * w * np.eye(len(p["A"])) - p["A"], p["B"]) + p["D"])[0, 0]
    assert abs(g - lin["plant_bode"][40]) <= 1e-9 * abs(g)


def test_linearize_refusals(ehsctl):
    with pytest.raises(ValueError, match="not understood"):
        ehsctl.linearize(at="x=1")
    with pytest.raises(ValueError, match="equilibrium has v = 0"):
        ehsctl.linearize(at="y=0.02,v=0.1")
    with pytest.raises(ValueError, match="stroke"):
        ehsctl.linearize(at="y=5")


def test_a_refused_argument_is_the_programs_problem_in_pythons_spelling(ehsctl, cli):
    # One validation in the library (freq::run_linearize, run_frf): the command line says
    # "--at y=0.5: <problem>", Python "at=y=0.5: <problem>", with the same problem.
    cases = [({"at": "y=0.5"}, ["linearize", "--at", "y=0.5"], "at=y=0.5: ", "--at y=0.5: "),
             ({"at": "t=1", "per_decade": 0}, ["linearize", "--at", "t=1", "--per-decade", "0"],
              "per_decade=0: ", "--per-decade 0: ")]
    for kwargs, argv, py_head, cli_head in cases:
        with pytest.raises(ValueError) as e:
            ehsctl.linearize(**kwargs)
        said = cli(*argv, check=False)
        assert said.returncode == 2
        line = [l for l in said.stderr.splitlines() if cli_head in l][0]
        assert str(e.value).startswith(py_head), str(e.value)
        assert str(e.value)[len(py_head):] == line.split(cli_head, 1)[1]
    with pytest.raises(ValueError, match=r"^min_coherence=2: allowed \[0, 1\]$"):
        ehsctl.frf("scenarios/small_chirp.toml", min_coherence=2)


def test_frf_is_the_programs(ehsctl, cli, tmp_path):
    import csv

    r = ehsctl.frf("scenarios/small_chirp.toml", out_dir=tmp_path / "py", figures=False)
    cli("frf", "scenarios/small_chirp.toml", "--out", tmp_path / "cli", "--no-figures", "-q")
    assert (tmp_path / "py" / "frf.csv").read_bytes() == (tmp_path / "cli" / "frf.csv").read_bytes()
    s = json.load(open(tmp_path / "cli" / "summary.json"))
    assert r["samples"] == 8001 and r["at_frequency_hz"] > 0
    rows = list(csv.DictReader(open(tmp_path / "cli" / "frf.csv")))
    assert len(rows) == len(r["plant"]["f_hz"]) - 1 and r["plant"]["f_hz"][0] == 0.0  # the CSV leaves out 0 Hz
    assert float(rows[0]["f_hz"]) == r["plant"]["f_hz"][1]
    with pytest.raises(ValueError, match="allowed: chirp, multisine"):
        ehsctl.frf()  # the paper's sinusoid
    with pytest.raises(ValueError, match="allowed are hann, rectangular"):
        ehsctl.frf("scenarios/small_chirp.toml", window="hamming")


def test_margins_are_the_programs_and_numpys(ehsctl, cli, tmp_path):
    # The loop broken at the spool command, for the PID at rest: Python's margins are the
    # program's, and numpy's own solve of the returned loop model gives the same crossover and
    # phase margin (bisection on |L| = 1 of -C (jwI - A)^-1 B).
    over = {"controller.type": "pid"}
    lin = ehsctl.linearize(overrides=over, at="y=0.028,v=0")
    cli("linearize", "--at", "y=0.028,v=0", "--set", 'controller.type="pid"', "--out", tmp_path / "cli",
        "--no-figures", "-q")
    d = json.load(open(tmp_path / "cli" / "linearization.json"))["margins"]
    m = lin["margins"]
    assert m["phase_margin_deg"] == d["phase_margin_deg"] and m["gain_margin_db"] == d["gain_margin_db"]
    assert m["closed_loop_stable"] and d["closed_loop_stable"]
    lm = lin["loop_u"]
    n = len(lm["A"])

    def loop(f):
        w = 2 * np.pi * f
        return -(lm["C"] @ np.linalg.solve(1j * w * np.eye(n) - lm["A"], lm["B"]))[0, 0]

    lo, hi = 1.0, 1000.0
    assert abs(loop(lo)) > 1 > abs(loop(hi))
    for _ in range(100):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if abs(loop(mid)) > 1 else (lo, mid)
    assert abs(lo / m["gain_crossover_f_hz"] - 1) < 1e-9
    assert abs(180 + np.degrees(np.angle(loop(lo))) - m["phase_margin_deg"]) < 1e-6
