"""Scenarios from Python: the values a file gives, the resolved TOML `ehsctl check` prints,
overrides resolved as the command line resolves them."""
import tomllib

import numpy as np
import pytest


def check_toml(cli, *args):
    """The resolved scenario `ehsctl check ARGS` prints, without its two header lines."""
    out = cli("check", *args).stdout
    first, blank, rest = out.split("\n", 2)
    assert first.startswith("# ehsctl check:") and blank == ""
    return rest


def test_values_are_those_of_the_file(ehsctl):
    with open("scenarios/paper.toml", "rb") as f:
        doc = tomllib.load(f)  # Python's own TOML parser, not toml++
    s = ehsctl.Scenario.from_file("scenarios/paper.toml")
    n = 0
    for section, value in doc.items():
        if not isinstance(value, dict):
            assert s[section] == value
            n += 1
            continue
        for key, v in value.items():
            got = s[f"{section}.{key}"]
            assert got == v, f"{section}.{key}: {got!r} != {v!r}"
            assert type(got) is (float if isinstance(v, (int, float)) and not isinstance(v, bool) else type(v))
            n += 1
    assert n >= 45
    assert s["plant.mass_kg"] == 3.0 and s.name == "paper" and s.source == "scenarios/paper.toml"


def test_to_toml_is_what_check_prints(ehsctl, cli):
    assert ehsctl.Scenario.from_file("scenarios/paper.toml").to_toml() == check_toml(cli, "scenarios/paper.toml")
    assert ehsctl.Scenario.paper().to_toml() == check_toml(cli)


@pytest.mark.parametrize(
    "overrides, sets",
    [
        ({"plant.mass_kg": 4.5}, ["plant.mass_kg=4.5"]),
        # The controller's p_s follows the plant's unless set (scenario_file.hpp).
        ({"plant": {"supply_pressure_pa": 5e6}}, ["plant.supply_pressure_pa=5e6"]),
        ({"simulation.mode": "sampled", "simulation.sample_time_s": 2e-4},
         ["simulation.mode=sampled", "simulation.sample_time_s=2e-4"]),
        ({"controller.nn_enabled": False, "metrics.windows_s": [[1, 2], [22.5, 23]]},
         ["controller.nn_enabled=false", "metrics.windows_s=[[1, 2], [22.5, 23]]"]),
        ({"name": "heavy", "controller": {"weight_bound": float("inf"), "k_e": 2}},
         ["name=heavy", "controller.weight_bound=inf", "controller.k_e=2"]),
    ],
)
def test_overrides_resolve_as_set_does(ehsctl, cli, overrides, sets):
    flags = [f"--set={a}" for a in sets]
    expected = check_toml(cli, *flags)
    assert ehsctl.Scenario.paper(overrides=overrides).to_toml() == expected
    assert ehsctl.Scenario.from_dict(overrides).to_toml() == expected
    assert ehsctl.Scenario.paper().with_overrides(overrides).to_toml() == expected
    assert ehsctl.Scenario.paper(overrides=sets).to_toml() == expected  # CLI-style strings
    assert ehsctl.Scenario.from_file("scenarios/paper.toml", overrides).to_toml() == check_toml(
        cli, "scenarios/paper.toml", *flags)


def test_supply_pressure_follows_the_plant_through_with_overrides(ehsctl):
    # Adding an override resolves the whole again, so the controller's default still follows.
    s = ehsctl.Scenario.paper().with_overrides({"plant.supply_pressure_pa": 5e6})
    assert s["controller.supply_pressure_pa"] == 5e6
    # ...but not past a value that was set.
    t = ehsctl.Scenario.paper({"controller.supply_pressure_pa": 4.2e6}).with_overrides({"plant.supply_pressure_pa": 5e6})
    assert t["controller.supply_pressure_pa"] == 4.2e6


def test_scenarios_are_values(ehsctl):
    s = ehsctl.Scenario.paper()
    heavy = s.with_overrides({"plant.mass_kg": 4.5})
    assert s["plant.mass_kg"] == 3.0 and heavy["plant.mass_kg"] == 4.5
    assert s != heavy and s == ehsctl.Scenario.from_file("scenarios/paper.toml")
    with pytest.raises(TypeError):
        s["plant.mass_kg"] = 4.0


def test_round_trips(ehsctl):
    s = ehsctl.Scenario.paper({"plant.mass_kg": 4.5, "simulation.mode": "sampled"})
    d = s.to_dict()
    assert d["plant"]["mass_kg"] == 4.5 and d["name"] == "paper"
    assert d["metrics"]["windows_s"] == [[22.0, 23.0]]
    assert d["controller"]["weight_bound"] == float("inf")
    assert ehsctl.Scenario.from_dict(d) == s
    assert ehsctl.Scenario.from_toml(s.to_toml(), "again.toml") == s
    assert ehsctl.Scenario.from_toml(s.to_toml()).to_toml() == s.to_toml()
    flat = [sec if not isinstance(val, dict) else f"{sec}.{k}"
            for sec, val in d.items() for k in (val if isinstance(val, dict) else [None])]
    assert s.keys() == flat


def test_numpy_values_are_accepted(ehsctl):
    s = ehsctl.Scenario.paper({
        "plant.mass_kg": np.float64(4.5),
        "controller.k_e": np.int64(2),
        "controller.nn_enabled": np.bool_(False),
        "metrics.windows_s": np.array([[1.0, 2.0]]),
    })
    assert (s["plant.mass_kg"], s["controller.k_e"], s["controller.nn_enabled"]) == (4.5, 2.0, False)
    assert s["metrics.windows_s"] == [[1.0, 2.0]]


def test_keys(ehsctl, cli):
    s = ehsctl.Scenario.paper()
    # The keys `ehsctl check` prints, section by section.
    printed, section = [], ""
    for line in check_toml(cli).splitlines():
        if line.startswith("["):
            section = line.strip("[]")
        elif "=" in line:
            key = line.split("=", 1)[0].strip()
            printed.append(f"{section}.{key}" if section else key)
    assert s.keys() == printed
    assert "plant.mass_kg" in s and "plant.mas_kg" not in s
    with pytest.raises(KeyError, match=r"did you mean plant\.mass_kg"):
        s["plant.mas_kg"]
