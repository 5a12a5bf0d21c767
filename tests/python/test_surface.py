"""The module's surface as help(), IDEs and type checkers see it: module functions with Python
signatures (no C++ types, no capsule), and python/ehsctl.pyi naming exactly what the module
has, with the same parameters."""
import ast
import inspect
import pathlib
import pydoc

STUB = pathlib.Path(__file__).resolve().parents[2] / "python" / "ehsctl.pyi"
FUNCTIONS = ["run", "reproduce", "montecarlo", "compare", "sweep", "tune", "linearize", "frf", "controllers", "scenario_keys"]


def test_help_shows_python_signatures(ehsctl):
    for name in FUNCTIONS:
        f = getattr(ehsctl, name)
        text = pydoc.render_doc(f, renderer=pydoc.plaintext)
        assert "PyCapsule" not in text and ": handle" not in text, (name, text[:300])
        assert f.__module__ == "ehsctl"
    sig = inspect.signature(ehsctl.run)
    assert list(sig.parameters) == ["scenario", "overrides", "controller", "reference", "out_dir"]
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
