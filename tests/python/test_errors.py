"""Bad input raises ValueError (ehsctl.ScenarioError) with the lines `ehsctl check` prints."""
import pathlib

import pytest

BAD = sorted(pathlib.Path("tests/data/bad_scenarios").glob("*.toml"), key=str)


def cli_message(cli, *args):
    """What `ehsctl check ARGS` prints on stderr, without the "ehsctl check: " prefix."""
    p = cli("check", *args, check=False)
    assert p.returncode == 2, p.stdout + p.stderr
    assert p.stderr.startswith("ehsctl check: ")
    return p.stderr[len("ehsctl check: "):].rstrip("\n")


def test_scenario_error_is_a_value_error(ehsctl):
    assert issubclass(ehsctl.ScenarioError, ValueError)


def test_unknown_key_suggests_the_right_one(ehsctl, cli):
    with pytest.raises(ValueError) as info:
        ehsctl.run("scenarios/paper.toml", overrides={"plant.mas_kg": 3.5})
    msg = str(info.value)
    assert msg == ("invalid scenario: overrides['plant.mas_kg']: "
                   "plant.mas_kg: unknown key (did you mean plant.mass_kg?)")
    # The same text as the command line's, after the origin.
    assert cli_message(cli, "scenarios/paper.toml", "--set", "plant.mas_kg=3.5") == msg.replace(
        "overrides['plant.mas_kg']", "--set plant.mas_kg=3.5")
    (d,) = info.value.diagnostics
    assert d == {"location": "overrides['plant.mas_kg']", "key": "plant.mas_kg",
                 "text": "plant.mas_kg: unknown key (did you mean plant.mass_kg?)"}


def test_negative_mass_names_the_key(ehsctl, cli):
    with pytest.raises(ValueError) as info:
        ehsctl.Scenario.from_dict({"plant": {"mass_kg": -3}})
    assert str(info.value) == "invalid scenario: dict['plant']['mass_kg']: plant.mass_kg = -3: must be finite and > 0"
    assert cli_message(cli, "--set", "plant.mass_kg=-3") == (
        "invalid scenario: --set plant.mass_kg=-3: plant.mass_kg = -3: must be finite and > 0")
    with pytest.raises(ValueError, match=r"plant\.mass_kg = -3\.5: must be finite and > 0"):
        ehsctl.run(overrides={"plant.mass_kg": -3.5})


def test_a_bad_file_names_file_line_column(ehsctl):
    with pytest.raises(ValueError) as info:
        ehsctl.Scenario.from_file("tests/data/bad_scenarios/negative_mass.toml")
    # negative_mass.toml: line 3 is "mass_kg = -3.0", the key at column 1.
    assert str(info.value) == ("invalid scenario: tests/data/bad_scenarios/negative_mass.toml:3:1: "
                               "plant.mass_kg = -3: must be finite and > 0")


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.name)
def test_every_bad_file_reads_as_the_cli_says(ehsctl, cli, path):
    expected = cli_message(cli, path)
    with pytest.raises(ValueError) as info:
        ehsctl.Scenario.from_file(str(path))
    assert str(info.value) == expected
    # And the key each file names in its "# expect:" line (tests/cli/scenario_test.sh).
    first = path.read_bytes().split(b"\n", 1)[0].decode("utf-8", "replace")
    if first.startswith("# expect: "):
        assert first[len("# expect: "):] in str(info.value)


def test_a_missing_file(ehsctl, cli):
    with pytest.raises(ValueError) as info:
        ehsctl.run("no/such/scenario.toml")
    assert str(info.value) == "invalid scenario: no/such/scenario.toml: cannot read the scenario file: no such file"
    assert cli_message(cli, "no/such/scenario.toml") == str(info.value)


def test_every_problem_at_once(ehsctl, cli):
    sets = {"plant.mass_kg": -1, "controller.xi": 0, "simulation.mode": "sampeld"}
    with pytest.raises(ValueError) as info:
        ehsctl.Scenario.paper(sets)
    lines = str(info.value).split("\n")
    assert lines[0] == "invalid scenario (3 problems):"
    assert len(info.value.diagnostics) == 3
    expected = cli_message(cli, *[f"--set={k}={v}" for k, v in
                                  [("plant.mass_kg", -1), ("controller.xi", 0), ("simulation.mode", "sampeld")]])
    for key, v in [("plant.mass_kg", -1), ("controller.xi", 0), ("simulation.mode", "sampeld")]:
        expected = expected.replace(f"--set {key}={v}", f"overrides['{key}']")
    assert str(info.value) == expected
    assert 'did you mean "sampled"' in lines[3]


def test_wrong_python_types_are_type_errors(ehsctl):
    with pytest.raises(TypeError, match=r"dict\['plant'\]\['mass_kg'\]: a scenario value is"):
        ehsctl.Scenario.from_dict({"plant": {"mass_kg": None}})
    with pytest.raises(TypeError, match=r"'plant' is a section"):
        ehsctl.Scenario.from_dict({"plant": 3.0})
    with pytest.raises(TypeError, match=r"overrides\[0\]"):
        ehsctl.Scenario.paper([3.5])
    with pytest.raises(TypeError):
        ehsctl.Scenario.paper("plant.mass_kg=3.5")  # a str is not a list of overrides


def test_a_string_where_a_number_goes_is_a_value_error(ehsctl, cli):
    with pytest.raises(ValueError) as info:
        ehsctl.Scenario.paper({"plant.mass_kg": "heavy"})
    assert str(info.value).replace("overrides['plant.mass_kg']", "--set plant.mass_kg=heavy") == cli_message(
        cli, "--set", "plant.mass_kg=heavy")


def test_unknown_column(ehsctl):
    r = ehsctl.run(overrides={"simulation.duration_s": 0.01, "metrics.windows_s": []})
    with pytest.raises(KeyError, match="no such column"):
        r["x"]


def test_from_file_takes_a_path(ehsctl):
    with pytest.raises(TypeError, match="path"):
        ehsctl.Scenario.from_file({"plant": {"mass_kg": 3.0}})


SHORT = {"simulation.duration_s": 0.05, "metrics.windows_s": []}


def test_a_non_finite_reference_is_a_fault_as_in_the_program(ehsctl, cli, tmp_path):
    # (2π·1e103)³ overflows: the run stops at t = 0 and says which signal, never "ok".
    r = ehsctl.run(None, overrides={**SHORT, "reference.frequency_hz": 1e103})
    assert r.status == "fault" and r.t_end_s == 0.0 and len(r.t) == 0
    p = cli("run", "--set", "simulation.duration_s=0.05", "--set", "metrics.windows_s=[]",
            "--set", "reference.frequency_hz=1e103", "-q", "--out", str(tmp_path), check=False)
    assert p.returncode == 3 and "d3y_d/dt3 is not finite" in p.stderr


def test_a_monte_carlo_with_no_finished_run_has_no_statistics(ehsctl, tmp_path):
    mc = ehsctl.montecarlo(None, overrides={**SHORT, "controller.k_r": 1e300, "uncertainty.mass_kg": "uniform 20%"},
                           runs=2, out_dir=str(tmp_path), figures=False)
    assert mc["failed_runs"] == 2
    assert mc["metrics"]["max_abs_error_m"] is None


# A refusal that names or suggests an argument says it as each front-end takes it: the same
# problem, with --cases/--window/--set on the command line and cases=/window=/overrides= here.
@pytest.mark.parametrize("call, args, python_says, cli_says", [
    (lambda e: e.sweep(vary={"plant.mass_kg": [2, 3]}, cases="x"),
     ["sweep", "--vary", "plant.mass_kg=2,3", "--cases", "x", "--out", "{tmp}/s"], "cases=x: ", "--cases x: "),
    (lambda e: e.frf("scenarios/small_chirp.toml", window="box"),
     ["frf", "scenarios/small_chirp.toml", "--window", "box", "--out", "{tmp}/f"], "window=box: ", "--window box: "),
    (lambda e: e.montecarlo(runs=2),
     ["montecarlo", "--runs", "2", "--out", "{tmp}/m"],
     "give e.g. overrides={'uncertainty.mass_kg': 'uniform 20%'}",
     "give e.g. --set 'uncertainty.mass_kg=\"uniform 20%\"'"),
])
def test_a_suggested_argument_is_spelled_by_its_front_end(ehsctl, cli, tmp_path, call, args, python_says, cli_says):
    with pytest.raises(ValueError) as info:
        call(ehsctl)
    said = str(info.value)
    assert python_says in said and "--" not in said, said
    p = cli(*[a.replace("{tmp}", str(tmp_path)) for a in args], check=False)
    assert p.returncode == 2, p.stderr
    assert cli_says in p.stderr, p.stderr
    # The same problem after the argument.
    assert said.split(python_says, 1)[1].strip() in p.stderr.split(cli_says, 1)[1], (said, p.stderr)
