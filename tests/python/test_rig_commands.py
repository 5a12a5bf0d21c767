"""bounds(), identify() and fmu(): the program's bounds, identify and fmu commands as Python
functions, held against the program's own output on the same input."""
import json
import math
import re
import warnings
import zipfile

import numpy as np
import pytest

from conftest import interrupted_after_one_second

TRUTH = ["--set", "plant.mass_kg=3.9", "--set", "plant.damping_n_s_m=1540"]  # the prior: 3 kg, 2200 N·s/m


def test_bounds_are_the_programs(ehsctl, cli):
    b = ehsctl.bounds(run=False)
    assert b["run"] is None
    printed = cli("bounds", "--no-run").stdout
    for name in ("b1", "b2", "b3", "b5"):
        value = float(re.search(rf"^  {name} = (\S+)", printed, re.M).group(1))
        assert b[name] == pytest.approx(value, rel=1e-5), name
    # The proof's relations, by hand: (46) b4 = kappa_q/b2, (47) b5 = kappa_q b3/b2 + eps_n,
    # (48) V -> b5/b4, |e| -> sqrt(2 b5/(b1 b4)).
    assert b["b4_per_s"] == pytest.approx(b["kappa_q"] / b["b2"], rel=1e-12)
    assert b["b5"] == pytest.approx(b["kappa_q"] * b["b3"] / b["b2"] + b["eps_n"], rel=1e-12)
    assert b["v_ultimate"] == pytest.approx(b["b5"] / b["b4_per_s"], rel=1e-12)
    assert b["e_ultimate_bound_m"] == pytest.approx(math.sqrt(2 * b["b5"] / (b["b1"] * b["b4_per_s"])), rel=1e-12)
    # The paper's gains meet (29), but its ŵ has no projection, so the theorem does not apply
    # as stated; a weight_bound of at least w_bar makes it apply (the program says the same).
    assert b["condition_29_met"] and not b["projection_on"] and not b["theorem_applies"]
    assert "hold: no (no projection" in printed
    bounded = ehsctl.bounds(overrides={"controller.weight_bound": 20.0}, run=False)
    assert bounded["projection_on"] and bounded["theorem_applies"] and bounded["w_hat_bar"] == 20.0
    # kappa_z='max' takes all of (29)'s margin.
    top = ehsctl.bounds(kappa_z="max", run=False)
    assert top["assumed"]["kappa_z"] == pytest.approx(b["kappa_z_max"], rel=1e-12)
    assert top["k_z_margin"] == pytest.approx(0.0, abs=1e-12 * top["k_z"])
    with pytest.raises(ValueError, match="w_bar"):
        ehsctl.bounds(w_bar=-1.0, run=False)
    with pytest.raises(ValueError, match="kappa_z"):
        ehsctl.bounds(kappa_z="most", run=False)


def test_bounds_with_a_run_match_the_program(ehsctl, cli):
    over = {"simulation.duration_s": 2.0, "metrics.windows_s": []}
    b = ehsctl.bounds(overrides=over)
    printed = cli("bounds", "--set", "simulation.duration_s=2.0", "--set", "metrics.windows_s=[]").stdout
    sup, tail = map(float, re.search(r"sup \|e\| = (\S+) mm over the run, (\S+) mm", printed).groups())
    r = b["run"]
    assert r["status"] == "ok" and r["t_end_s"] == pytest.approx(2.0)
    assert r["sup_abs_error_m"] * 1e3 == pytest.approx(sup, abs=6e-5)
    assert r["sup_abs_error_tail_m"] * 1e3 == pytest.approx(tail, abs=6e-5)
    assert r["sup_abs_error_tail_m"] <= r["sup_abs_error_m"]
    assert r["respects_ultimate_bound"] is True
    f_r = float(re.search(r"sup \|f_r\| = (\S+) Pa", printed).group(1))
    assert r["sup_f_r_pa"] == pytest.approx(f_r, rel=1e-5)
    assert 0.0 <= r["f_r_over_rho_fraction"] <= 1.0


@pytest.fixture(scope="module")
def rig_log(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("rig")
    cli("excite", "-q", "--out", d / "u.csv", "--log", d / "log.csv", "--duration", "1.0", "--f-max", "300", *TRUTH)
    return d / "log.csv"


def test_identify_from_a_file_and_from_arrays_is_the_programs(ehsctl, cli, rig_log, tmp_path):
    py = ehsctl.identify(str(rig_log), estimate="plant.mass_kg,plant.damping_n_s_m", segment_s=0.5,
                         out_dir=tmp_path / "py", figures=False)
    cli("identify", rig_log, "--estimate", "plant.mass_kg,plant.damping_n_s_m", "--segment", "0.5", "--no-figures",
        "-q", "--out", tmp_path / "cli")
    assert py["status"] == "converged"
    summary = json.load(open(tmp_path / "cli" / "summary.json"))
    # Recovered: the log is the truth's noise-free response.
    est = {e["key"]: e for e in py["estimates"]}
    assert est["plant.mass_kg"]["estimate"] == pytest.approx(3.9, rel=1e-3)
    assert est["plant.damping_n_s_m"]["estimate"] == pytest.approx(1540, rel=1e-3)
    assert est["plant.mass_kg"]["symbol"] == "m" and est["plant.mass_kg"]["unit"] == "kg"
    assert (tmp_path / "py" / "identified.toml").read_text().split("\n", 3)[3] == \
        (tmp_path / "cli" / "identified.toml").read_text().split("\n", 3)[3]
    # The dict is summary.json's document, name for name and to the bit, but for the run's own
    # log path, its wall time and what a file cannot hold (the arrays, the Scenario).
    mine = {k: v for k, v in py.items() if k not in ("simulated", "scenario", "log")}
    theirs = {k: v for k, v in summary.items() if k != "log"}
    mine["solver"].pop("wall_time_s")
    theirs["solver"].pop("wall_time_s")
    assert mine == theirs
    assert py["scenario"]["plant.mass_kg"] == est["plant.mass_kg"]["estimate"]
    # The same log as arrays (a dict; a DataFrame works alike): the same estimates.
    cols = np.genfromtxt(rig_log, delimiter=",", names=True)
    arrays = {name: cols[name] for name in cols.dtype.names}
    again = ehsctl.identify(arrays, estimate="plant.mass_kg,plant.damping_n_s_m", segment_s=0.5)
    assert again["estimates"] == py["estimates"]
    assert np.array_equal(again["simulated"]["y"], py["simulated"]["y"])
    # Bad logs name the row; a bad key is a ValueError.
    bad = dict(arrays)
    bad["t"] = bad["t"].copy()
    bad["t"][5] = bad["t"][4]
    with pytest.raises(ValueError, match=r"log \(arrays\):7:1: t = 0.004 is not after"):
        ehsctl.identify(bad)
    with pytest.raises(ValueError, match="plant.mass"):
        ehsctl.identify(arrays, estimate="plant.mass")
    with pytest.raises(TypeError, match="log must be"):
        ehsctl.identify(42)


def test_identify_validates_on_a_held_out_log_as_the_program_does(ehsctl, cli, rig_log, tmp_path):
    # Held out: the same plant driven by a PRBS it was not fitted to, as a file and as arrays.
    held = tmp_path / "held.csv"
    cli("excite", "-q", "--signal", "prbs", "--amplitude", "1e-3", "--out", tmp_path / "u2.csv", "--log", held,
        "--duration", "1.0", *TRUTH)
    args = dict(estimate="plant.mass_kg,plant.damping_n_s_m", segment_s=0.5)
    py = ehsctl.identify(str(rig_log), validate=str(held), **args)
    cli("identify", rig_log, "--estimate", args["estimate"], "--segment", "0.5", "--validate", held, "--no-figures",
        "-q", "--out", tmp_path / "cli")
    summary = json.load(open(tmp_path / "cli" / "summary.json"))
    assert py["validation"] == summary["validation"]
    fits = {c["signal"]: c["fit_percent"] for c in py["validation"]["channels"]}
    assert fits["y"] > 99.9 and fits["p_L"] > 99.0, fits
    cols = np.genfromtxt(held, delimiter=",", names=True)
    arrays = {name: cols[name] for name in cols.dtype.names}
    again = ehsctl.identify(str(rig_log), validate=arrays, **args)["validation"]
    assert again["log"] == "validate (arrays)" and again["channels"] == py["validation"]["channels"]
    assert ehsctl.identify(str(rig_log), **args)["validation"] is None
    with pytest.raises(TypeError, match="validate must be"):
        ehsctl.identify(str(rig_log), validate=42, **args)
    with pytest.raises(ValueError, match="missing.csv"):
        ehsctl.identify(str(rig_log), validate=str(tmp_path / "missing.csv"), **args)


def test_identify_fits_a_rigs_physics_as_the_program_does(ehsctl, cli, tmp_path):
    # The rig preset's own log (second-order spool, two chambers, Stribeck friction), and the
    # spool's f_n and the friction's F_C back from a prior 20 % off, as the program finds them.
    rig = "scenarios/rig_servo_valve.toml"
    sets = {"initial_state.y_m": 0.04, "pressure_limits.enabled": False}
    flags = [a for k, v in sets.items() for a in ("--set", f"{k}={str(v).lower()}")]
    log = tmp_path / "rig.csv"
    cli("excite", "-q", rig, *flags, "--duration", "0.5", "--f-min", "2", "--f-max", "30", "--amplitude", "5e-3",
        "--out", tmp_path / "u.csv", "--log", log)
    prior = dict(sets, **{"valve.natural_frequency_hz": 34.9, "friction.coulomb_force_n": 51.0})
    args = dict(estimate="valve.natural_frequency_hz,friction.coulomb_force_n", segment_s=0.5, max_substep_s=1e-5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the notes and the noise-free log's correlated round-off
        py = ehsctl.identify(str(log), scenario=str(rig), overrides=prior, **args)
    assert py["status"] == "converged", py["message"]
    est = {e["key"]: e["estimate"] for e in py["estimates"]}
    assert est["valve.natural_frequency_hz"] == pytest.approx(43.6, rel=1e-3)
    assert est["friction.coulomb_force_n"] == pytest.approx(60.0, rel=1e-3)
    assert [c["signal"] for c in py["channels"]] == ["y", "p_A", "p_B", "x_v"]
    cli("identify", log, "--scenario", rig, *[a for k, v in prior.items() for a in ("--set", f"{k}={str(v).lower()}")],
        "--estimate", args["estimate"], "--segment", "0.5", "--substep", "1e-5", "--no-figures", "-q",
        "--out", tmp_path / "cli")
    summary = json.load(open(tmp_path / "cli" / "summary.json"))
    assert [e["estimate"] for e in summary["estimates"]] == [e["estimate"] for e in py["estimates"]]
    # A number of a component the prior lacks is a ValueError naming the --set's key.
    with pytest.raises(ValueError, match='valve.dynamics = "first_order"'):
        ehsctl.identify(str(log), scenario=str(rig), overrides=prior, estimate="valve.time_constant_s")


def test_identify_refuses_an_argument_as_the_program_does(ehsctl, cli, rig_log, tmp_path):
    # One validation in the library (fit::plan_identify): the command line says
    # "--segment 0 s: <problem>", Python "segment_s=0 s: <problem>", with the same problem.
    cases = [({"segment_s": 0}, ["--segment", "0"], "segment_s=0 s: ", "--segment 0 s: "),
             ({"max_substep_s": 0.5}, ["--substep", "0.5"], "max_substep_s=0.5 s: ", "--substep 0.5 s: "),
             ({"max_iterations": 0}, ["--max-iterations", "0"], "max_iterations=0: ", "--max-iterations 0: "),
             ({"threads": 0}, ["--threads", "0"], "threads=0: ", "--threads 0: "),
             ({"input_hold": "cubic"}, ["--input-hold", "cubic"], "input_hold='cubic': ", "--input-hold 'cubic': "),
             ({"derivatives": "guess"}, ["--derivatives", "guess"], "derivatives='guess': ",
              "--derivatives 'guess': "),
             ({"estimate": "plant.stroke_m"}, ["--estimate", "plant.stroke_m"], "estimate=plant.stroke_m: ",
              "--estimate plant.stroke_m: "),
             ({"estimate": "initial_state.y_m"}, ["--estimate", "initial_state.y_m"],
              'estimate="initial_state.y_m": ', '--estimate "initial_state.y_m": '),
             ({"columns": "q=pos"}, ["--columns", "q=pos"], 'columns="q=pos": ', '--columns "q=pos": ')]
    for kwargs, argv, py_head, cli_head in cases:
        with pytest.raises(ValueError) as e:
            ehsctl.identify(str(rig_log), **kwargs)
        said = cli("identify", rig_log, "--no-figures", "--out", tmp_path / "never", *argv, check=False)
        assert said.returncode == 2, (argv, said.stderr)
        line = [l for l in said.stderr.splitlines() if cli_head in l][0]
        assert str(e.value).startswith(py_head), str(e.value)
        assert str(e.value)[len(py_head):] == line.split(cli_head, 1)[1]
    assert not (tmp_path / "never").exists()


def test_identify_says_what_the_program_says_before_the_fit(ehsctl, cli, rig_log, tmp_path):
    # A segment longer than the log: the command line's note is Python's UserWarning, word
    # for word; a prior that starts elsewhere: its warning is a RuntimeWarning.
    args = dict(estimate="plant.mass_kg,plant.damping_n_s_m", segment_s=5.0, max_iterations=3)
    said = cli("identify", rig_log, "--estimate", args["estimate"], "--segment", "5", "--max-iterations", "3",
               "--set", "initial_state.y_m=0.01", "--no-figures", "--out", tmp_path / "cli", check=False)
    notes = [l.split(": note: ", 1)[1] for l in said.stderr.splitlines() if ": note: " in l]
    warnings_said = [l.split(": warning: ", 1)[1] for l in said.stderr.splitlines() if ": warning: " in l]
    assert any("covers the whole log" in n for n in notes), said.stderr
    assert any("initial_state.y_m = 0.01 m" in w for w in warnings_said), said.stderr
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ehsctl.identify(str(rig_log), overrides={"initial_state.y_m": 0.01}, **args)
    user = [str(w.message) for w in caught if w.category is UserWarning]
    runtime = [str(w.message) for w in caught if w.category is RuntimeWarning]
    assert ["ehsctl.identify: " + n for n in notes] == [u for u in user if "covers" in u]
    assert all("ehsctl.identify: " + w in runtime for w in warnings_said), (runtime, warnings_said)


def test_fmu_writes_the_programs_fmus(ehsctl, cli, tmp_path):
    interfaces = ehsctl.fmu()
    assert set(interfaces) == {"ehs_controller", "ehs_plant", "ehs_reference"}
    assert interfaces["ehs_plant"]["path"] is None
    names = [v["name"] for v in interfaces["ehs_plant"]["variables"]]
    assert "F_L" in names and "plant.mass_kg" in names
    written = ehsctl.fmu(out_dir=tmp_path / "py", model="plant")
    cli("fmu", "--model", "plant", "-q", "--out", tmp_path / "cli")
    path = written["ehs_plant"]["path"]
    assert path.endswith("ehs_plant.fmu")
    with zipfile.ZipFile(path) as a, zipfile.ZipFile(tmp_path / "cli" / "ehs_plant.fmu") as b:
        assert a.read("modelDescription.xml") == b.read("modelDescription.xml")
        assert a.read("binaries/linux64/ehs_plant.so") == b.read("binaries/linux64/ehs_plant.so")
    assert written["ehs_plant"]["guid"] == interfaces["ehs_plant"]["guid"]
    with pytest.raises(ValueError, match="model must be"):
        ehsctl.fmu(model="valve")
    with pytest.raises(FileNotFoundError, match="no ehs_controller.so"):
        ehsctl.fmu(out_dir=tmp_path / "x", binaries=tmp_path)
    assert not (tmp_path / "x").exists()


BOUNDS_INTERRUPTED = """
import sys, ehsctl
try:
    ehsctl.bounds(overrides={"simulation.duration_s": 4000.0})  # every step of 4000 s: about a minute
except KeyboardInterrupt:
    sys.exit(130)
sys.exit(0)
"""


def test_ctrl_c_stops_bounds_within_two_seconds(ehsctl):
    rc, stopped_after = interrupted_after_one_second(BOUNDS_INTERRUPTED)
    assert rc == 130, rc
    assert stopped_after < 2.0


def test_identify_reports_progress_that_never_goes_back(ehsctl, rig_log):
    # The fit runs passes, each counting its iterations from 0: the progress counts them all.
    seen = []
    ehsctl.identify(str(rig_log), estimate="plant.mass_kg,plant.damping_n_s_m", segment_s=0.5, max_iterations=50,
                    progress=lambda done, total: seen.append((done, total)))
    assert seen, "progress was never called"
    assert all(total == 50 for _, total in seen)
    done = [d for d, _ in seen]
    assert done == sorted(done) and 0 < done[-1] <= 50, done
    with pytest.raises(TypeError, match="progress"):
        ehsctl.identify(str(rig_log), progress=3)


def test_logs_the_plant_cannot_have_made_are_refused_and_a_bad_fit_is_said(ehsctl, rig_log, monkeypatch, tmp_path):
    cols = np.genfromtxt(rig_log, delimiter=",", names=True)
    arrays = {name: cols[name].copy() for name in cols.dtype.names}
    # y logged in millimetres: refused with its row and the slip, as the program refuses it.
    in_mm = dict(arrays, y=arrays["y"] * 1e3)
    with pytest.raises(ValueError, match=r'y looks like millimetres: columns="y=y:mm"'):
        ehsctl.identify(in_mm)
    assert ehsctl.identify(in_mm, columns="y=:mm", segment_s=0.5)["status"] == "converged"
    with pytest.raises(ValueError, match="u_sat is 0 m at every row"):
        ehsctl.identify(dict(arrays, u_sat=np.zeros_like(arrays["u_sat"])))
    with pytest.raises(ValueError, match="initial_state"):  # once a Ceres CHECK that killed the interpreter
        ehsctl.identify(arrays, estimate="initial_state.y_m")
    # A fit the model does not explain returns what it reached, and warns.
    ripple = dict(arrays, y=arrays["y"] + 20e-6 * np.sin(2 * np.pi * 7 * arrays["t"]))
    with pytest.warns(RuntimeWarning, match="does not explain the log|did not converge"):
        r = ehsctl.identify(ripple, estimate="plant.mass_kg,plant.damping_n_s_m", segment_s=0.5)
    assert r["status"] in ("unexplained", "not_converged")
    y = next(c for c in r["channels"] if c["signal"] == "y")
    assert y["residual_rms"] > 3 * y["measured_noise"]
    # Figures without gnuplot: refused before any work, nothing written.
    monkeypatch.setenv("PATH", str(tmp_path / "no-bin"))
    with pytest.raises(RuntimeError, match="gnuplot"):
        ehsctl.identify(arrays, out_dir=tmp_path / "deep" / "fit")
    with pytest.raises(RuntimeError, match="gnuplot"):
        ehsctl.linearize(out_dir=tmp_path / "deep" / "lin")
    assert not (tmp_path / "deep").exists()


def test_analyses_refuse_what_has_no_answer(ehsctl):
    with pytest.raises(ValueError, match="segments=1: allowed 2"):
        ehsctl.frf("scenarios/small_chirp.toml", segments=1)
    with pytest.raises(ValueError, match="f_min_hz=1e-200 Hz, f_max_hz=1e[+]200 Hz: need"):
        ehsctl.linearize(f_min_hz=1e-200, f_max_hz=1e200)
