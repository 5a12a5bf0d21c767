"""What the module says about itself: version, controllers, keys."""
import re


def test_version_is_the_programs(ehsctl, cli):
    assert ehsctl.__version__ == cli("--version").stdout.strip()
    assert re.fullmatch(r"\d+\.\d+\.\d+", ehsctl.__version__)


def test_controllers_are_the_schemas_choices(ehsctl, cli):
    # The program lists the allowed controller.type values when given a wrong one.
    p = cli("check", "--set", "controller.type=nope", check=False)
    allowed = re.findall(r'"([^"]+)"', p.stderr.split("must be one of", 1)[1])
    controllers = ehsctl.controllers()
    assert list(controllers) == allowed
    assert "robust_nn_backstepping" in controllers
    for name, line in controllers.items():
        assert line and "\n" not in line and line != "(no description)", name


def test_scenario_keys(ehsctl):
    keys = ehsctl.scenario_keys()
    paper = ehsctl.Scenario.paper()
    assert [k["key"] for k in keys] == paper.keys()
    by_key = {k["key"]: k for k in keys}
    assert by_key["plant.mass_kg"]["unit"] == "kg" and by_key["plant.mass_kg"]["default"] == 3.0
    assert by_key["controller.type"]["choices"] == list(ehsctl.controllers())
    for k in keys:
        assert k["default"] == paper[k["key"]]
