"""ehsctl.compare() and ehsctl.sweep() are `ehsctl compare` and `ehsctl sweep`: the same runs,
the same sweep.csv rows, the same refusals."""
import csv

import numpy as np
import pytest

SHORT = {"simulation.duration_s": 3.0, "metrics.windows_s": [[2.0, 3.0]]}


def test_compare_runs_each_controller_as_run_does(ehsctl):
    c = ehsctl.compare(overrides=SHORT, controllers=["pid", "backstepping"])
    assert list(c) == ["pid", "backstepping"]
    alone = ehsctl.run(overrides={**SHORT, "controller.type": "pid"})
    assert c["pid"].controller == "pid" and c["pid"].metrics == alone.metrics
    assert np.array_equal(c["pid"].y, alone.y)
    assert list(ehsctl.compare(overrides=SHORT)) == list(ehsctl.controllers())
    with pytest.raises(ValueError, match="pdi"):
        ehsctl.compare(controllers=["pdi"])


def test_sweep_is_the_programs_sweep_csv(ehsctl, cli, tmp_path):
    vary = {"controller.xi": "logspace(1e-8,1e-4,3)", "plant.mass_kg": [3, 4]}
    sw = ehsctl.sweep(overrides=SHORT, vary=vary, cases="paper", threads=2)
    cli("sweep", "--set", "simulation.duration_s=3.0", "--set", "metrics.windows_s=[[2.0,3.0]]",
        "--vary", "controller.xi=logspace(1e-8,1e-4,3)", "--vary", "plant.mass_kg=3,4", "--cases", "paper",
        "--out", tmp_path, "-q", "--no-figures")
    rows = list(csv.DictReader(open(tmp_path / "sweep.csv")))
    assert list(sw) == list(rows[0])
    assert len(rows) == 12 and sw["case"] == [r["case"] for r in rows]
    for name in ("controller.xi", "plant.mass_kg", "max_abs_error_m", "window_0_max_abs_error_m", "chattering_index"):
        assert list(sw[name]) == [float(r[name]) for r in rows], name
    pd = pytest.importorskip("pandas")
    assert pd.DataFrame(sw).shape == (12, len(rows[0]))


def test_a_sweep_of_texts_keeps_them_as_the_csv_has_them(ehsctl, cli, tmp_path):
    # A string's TOML text ("pid", quotes and all) and a window's, whose comma a CSV must quote:
    # the dict has each value as csv.DictReader reads sweep.csv, not the file's escaped text.
    vary = {"controller.type": ["pid", "backstepping"], "metrics.windows_s": [[[1.0, 2.0]], [[2.0, 3.0]]]}
    sw = ehsctl.sweep(overrides={"simulation.duration_s": 3.0}, vary=vary, threads=2)
    cli("sweep", "--set", "simulation.duration_s=3.0", "--vary", 'controller.type="pid","backstepping"',
        "--vary", "metrics.windows_s=[[1.0, 2.0]],[[2.0, 3.0]]", "--out", tmp_path, "-q", "--no-figures")
    rows = list(csv.DictReader(open(tmp_path / "sweep.csv")))
    assert list(sw) == list(rows[0])
    assert sw["controller.type"] == [r["controller.type"] for r in rows] == ['"pid"'] * 2 + ['"backstepping"'] * 2
    assert [t.replace(" ", "") for t in sw["metrics.windows_s"]] == [
        r["metrics.windows_s"].replace(" ", "") for r in rows]
    assert list(sw["max_abs_error_m"]) == [float(r["max_abs_error_m"]) for r in rows]


def test_sweep_refusals(ehsctl):
    with pytest.raises(ValueError, match="logspace"):
        ehsctl.sweep(vary={"controller.xi": "logspace(0,1,3)"})
    with pytest.raises(ehsctl.ScenarioError, match="plant.mass_kg"):
        ehsctl.sweep(overrides=SHORT, vary={"plant.mass_kg": [3, -1]})
    with pytest.raises(ValueError, match="cases"):
        ehsctl.sweep(overrides={"controller.type": "pid"}, vary={"plant.mass_kg": [3]}, cases="paper")
    with pytest.raises(ValueError, match="at least one key"):
        ehsctl.sweep(vary={})
