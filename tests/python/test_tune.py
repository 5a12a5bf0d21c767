"""ehsctl.tune() is `ehsctl tune`: the same search for the same seed, the tuned scenario
reproducing its objective, the same refusals."""
import json

import pytest

SHORT = {"simulation.duration_s": 4.0, "metrics.windows_s": [[3.0, 4.0]]}


def test_tune_is_the_programs_tune(ehsctl, cli, tmp_path):
    r = ehsctl.tune(overrides=SHORT, max_evals=30, threads=2, out_dir=tmp_path / "py")
    cli("tune", "--set", "simulation.duration_s=4.0", "--set", "metrics.windows_s=[[3.0,4.0]]", "--max-evals", 30,
        "--threads", 1, "--no-figures", "-q", "--out", tmp_path / "cli")
    summary = json.load(open(tmp_path / "cli" / "summary.json"))
    assert r["gains"] == {g["key"]: g["after"] for g in summary["gains"]}
    assert r["gains_before"] == {g["key"]: g["before"] for g in summary["gains"]}
    assert r["status"] == summary["status"] == "improved"
    assert r["evaluations"] == summary["evaluations"] == len(r["history_objective"]) - 1  # the start apart
    assert (tmp_path / "py" / "tuned.toml").read_text() != ""
    # The tuned scenario, run, gives the tuned objective (rms_error_m) exactly.
    assert ehsctl.run(r["scenario"]).metrics["rms_error_m"] == r["objective"] < r["objective_before"]


def test_tune_refusals(ehsctl):
    with pytest.raises(ValueError, match="plant.mass_kg"):
        ehsctl.tune(overrides=SHORT, gains={"plant.mass_kg": (1, 2)}, max_evals=30)
    with pytest.raises(ValueError):
        ehsctl.tune(overrides=SHORT, objective="rms_eror_m", max_evals=30)
    with pytest.raises(ValueError, match="crs3"):
        ehsctl.tune(overrides=SHORT, algorithm="crs3", max_evals=30)
