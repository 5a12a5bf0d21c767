"""ehsctl.montecarlo() is `ehsctl montecarlo`: the same runs.csv for the same seed (and any
number of threads), statistics that match the rows, and the same errors."""
import csv
import statistics

import pytest

SHORT = {
    "simulation.integrator": "dopri5",
    "simulation.duration_s": 2.0,
    "metrics.windows_s": [[1.0, 2.0]],
    "uncertainty.mass_kg": "uniform 20%",
    "uncertainty.bulk_modulus_pa": "normal 10%",
}
SHORT_CLI = ["--set", "simulation.integrator=dopri5", "--set", "simulation.duration_s=2.0",
             "--set", "metrics.windows_s=[[1.0,2.0]]", "--set", 'uncertainty.mass_kg="uniform 20%"',
             "--set", 'uncertainty.bulk_modulus_pa="normal 10%"']


def test_montecarlo_matches_the_cli(tmp_path, ehsctl, cli):
    r = ehsctl.montecarlo(overrides=SHORT, runs=6, threads=2, seed=3, out_dir=str(tmp_path / "py"), figures=False)
    cli("montecarlo", *SHORT_CLI, "--runs", 6, "--threads", 1, "--seed", 3, "-q", "--no-figures",
        "--out", tmp_path / "cli")
    assert (tmp_path / "py" / "runs.csv").read_bytes() == (tmp_path / "cli" / "runs.csv").read_bytes()
    rows = list(csv.DictReader(open(tmp_path / "py" / "runs.csv")))
    errs = [float(x["max_abs_error_m"]) for x in rows if x["status"] == "ok"]
    assert r["runs"] == 6 and r["failed_runs"] == 6 - len(errs)
    assert r["metrics"]["max_abs_error_m"]["max"] == max(errs)
    assert abs(r["metrics"]["max_abs_error_m"]["mean"] - statistics.fmean(errs)) < 1e-15


def test_montecarlo_without_uncertainty_is_a_value_error(tmp_path, ehsctl):
    with pytest.raises(ValueError, match="uncertainty"):
        ehsctl.montecarlo(runs=2, out_dir=str(tmp_path), figures=False)
    with pytest.raises(ValueError, match="uncertainty.mass_kg"):
        ehsctl.montecarlo(overrides={"uncertainty.mass_kg": "gauss 5%"}, runs=2, out_dir=str(tmp_path),
                          figures=False)
