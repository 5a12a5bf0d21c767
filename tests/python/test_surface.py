"""The module's surface as help(), IDEs and type checkers see it: module functions with Python
signatures (no C++ types, no capsule), and python/ehsctl.pyi naming exactly what the module
has, with the same parameters."""
import ast
import inspect
import pathlib
import pydoc

STUB = pathlib.Path(__file__).resolve().parents[2] / "python" / "ehsctl.pyi"
FUNCTIONS = ["run", "reproduce", "montecarlo", "compare", "sweep", "tune", "benchmark", "linearize", "frf", "bounds", "identify", "fmu",
             "controllers", "scenario_keys"]


def test_help_shows_python_signatures(ehsctl):
    for name in FUNCTIONS:
        f = getattr(ehsctl, name)
        text = pydoc.render_doc(f, renderer=pydoc.plaintext)
        assert "PyCapsule" not in text and ": handle" not in text, (name, text[:300])
        assert f.__module__ == "ehsctl"
    sig = inspect.signature(ehsctl.run)
    assert list(sig.parameters) == ["scenario", "overrides", "controller", "reference", "load", "out_dir"]
    assert all(p.default is None for p in sig.parameters.values())
    assert inspect.signature(ehsctl.tune).parameters["max_evals"].default == 400


def test_the_stub_is_the_module(ehsctl):
    tree = ast.parse(STUB.read_text())
    stub_functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    stub_classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    public = {n for n in dir(ehsctl) if not n.startswith("_")}
    assert public == set(stub_functions) | set(stub_classes), public ^ (set(stub_functions) | set(stub_classes))
    for name in FUNCTIONS:
        stub_params = [a.arg for a in stub_functions[name].args.args]
        assert stub_params == list(inspect.signature(getattr(ehsctl, name)).parameters), name
    for cls in ("Scenario", "Result", "Reproduction"):
        declared = {n.name for n in stub_classes[cls].body if isinstance(n, ast.FunctionDef)}
        declared |= {n.target.id for n in stub_classes[cls].body if isinstance(n, ast.AnnAssign)}
        have = {n for n in dir(getattr(ehsctl, cls)) if not n.startswith("_")}
        assert have <= declared, (cls, have - declared)


def test_class_methods_show_python_signatures(ehsctl):
    # The static constructors were "method of builtins.PyCapsule instance" with "path: object";
    # now plain functions with the stub's parameters.
    tree = ast.parse(STUB.read_text())
    stub_classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    for cls_name in ("Scenario", "Result"):
        cls = getattr(ehsctl, cls_name)
        text = pydoc.render_doc(cls, renderer=pydoc.plaintext)
        assert "PyCapsule" not in text and ": object" not in text and "ehsctl.Scenario," not in text, text[:2000]
        for node in stub_classes[cls_name].body:
            if not isinstance(node, ast.FunctionDef) or node.name.startswith("_"):
                continue
            if any(getattr(d, "id", "") == "property" for d in node.decorator_list):
                continue
            params = [a.arg for a in node.args.args if a.arg != "self"]  # self: bound, so not in the signature
            sig = list(inspect.signature(getattr(cls, node.name)).parameters)
            assert sig == params, (cls_name, node.name, sig, params)
    assert inspect.signature(ehsctl.Scenario.from_toml).parameters["source"].default == "<string>"
    s = ehsctl.Scenario.from_file("scenarios/paper.toml", {"plant.mass_kg": 3.5})
    assert s["plant.mass_kg"] == 3.5 and s.with_overrides({"plant.mass_kg": 4.0})["plant.mass_kg"] == 4.0
