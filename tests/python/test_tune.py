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


def test_a_refused_tune_argument_is_the_programs_problem_in_pythons_spelling(ehsctl, cli, tmp_path):
    # One check in the library (tune::check_options, parse_algorithm): the command line says
    # "--robust 4: <problem>", Python "robust=4: <problem>", with the same problem; a robust
    # count above the bound is refused by both, as it once was by the command line alone.
    cases = [({"robust": 4}, ["--robust", "4"], "robust=4: ", "--robust 4: "),
             ({"robust": 200000}, ["--robust", "200000"], "robust=200000: ", "--robust 200000: "),
             ({"max_evals": 3}, ["--max-evals", "3"], "max_evals=3: ", "--max-evals 3: "),
             ({"starts": 0}, ["--starts", "0"], "starts=0: ", "--starts 0: "),
             ({"algorithm": "none+none"}, ["--algorithm", "none+none"], "algorithm=none+none: ",
              "--algorithm none+none: "),
             ({"algorithm": "crs2+newton"}, ["--algorithm", "crs2+newton"], "algorithm=crs2+newton: ",
              "--algorithm crs2+newton: "),
             ({"objective": "rms_error_m +"}, ["--objective", "rms_error_m +"], "objective='rms_error_m +': ",
              "--objective 'rms_error_m +': "),
             ({"constraints": ["chattering"]}, ["--constraint", "chattering"], "constraints='chattering': ",
              "--constraint 'chattering': ")]
    for kwargs, argv, py_head, cli_head in cases:
        with pytest.raises(ValueError) as e:
            ehsctl.tune(overrides=SHORT, **kwargs)
        said = cli("tune", "--set", "simulation.duration_s=4.0", "--set", "metrics.windows_s=[[3.0,4.0]]", *argv,
                   "--no-figures", "--out", tmp_path / "never", check=False)
        assert said.returncode == 2, (argv, said.stderr)
        line = [l for l in said.stderr.splitlines() if cli_head in l][0]
        assert str(e.value).startswith(py_head), str(e.value)
        assert str(e.value)[len(py_head):] == line.split(cli_head, 1)[1]
    assert not (tmp_path / "never").exists()


def test_benchmark_is_the_programs(ehsctl, cli, tmp_path):
    """ehsctl.benchmark() writes what `ehsctl benchmark` writes and returns its summary.json."""
    args = dict(laws=["pid", "adrc"], overrides={"simulation.duration_s": 1}, max_evals=12, robust=2, held_out=3,
                threads=1)
    d = ehsctl.benchmark("scenarios/benchmark/rig.toml", out_dir=str(tmp_path / "py"), **args)
    cli("benchmark", "scenarios/benchmark/rig.toml", "--laws", "pid,adrc", "--set", "simulation.duration_s=1",
        "--max-evals", "12", "--robust", "2", "--held-out", "3", "--threads", "1", "--no-figures", "-q",
        "--out", tmp_path / "cli")
    assert (tmp_path / "py" / "table.csv").read_bytes() == (tmp_path / "cli" / "table.csv").read_bytes()
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for key in ("laws", "tasks", "max_evals", "robust", "held_out", "constraints"):
        assert d[key] == summary[key], key
    assert [c["held_out"]["rms_mean_m"] for c in d["cells"]] == [c["held_out"]["rms_mean_m"] for c in summary["cells"]]
    assert d["table_md"] == (tmp_path / "cli" / "table.md").read_text()
    with pytest.raises(ValueError, match="held_out=0: must be between 1"):
        ehsctl.benchmark("scenarios/benchmark/rig.toml", out_dir=str(tmp_path / "bad"), **dict(args, held_out=0))
    assert not (tmp_path / "bad").exists()
