"""ehsctl.reproduce() writes what `ehsctl reproduce` writes, and returns its numbers."""
import json
import shutil

import pytest

# The study on a short horizon: both cases, every file, in a fraction of the 40 s run.
SHORT = {"simulation.duration_s": 2.0, "metrics.windows_s": [[1.0, 2.0]]}
SETS = ["--set=simulation.duration_s=2.0", "--set=metrics.windows_s=[[1.0, 2.0]]"]


@pytest.fixture(scope="module")
def study(ehsctl, tmp_path_factory):
    if shutil.which("gnuplot") is None:
        pytest.skip("gnuplot is not installed (Debian: gnuplot-nox)")
    out = tmp_path_factory.mktemp("reproduce")
    return out, ehsctl.reproduce(out_dir=str(out), overrides=SHORT)


def test_it_writes_every_file(study):
    out, rep = study
    for name in ["summary.json", "table.md", "figures.gp", "proposed/timeseries.csv", "without_nn/timeseries.csv"]:
        assert (out / name).is_file(), name
    expected = [str(out / f"fig{i}.{ext}") for i in range(1, 8) for ext in ("png", "svg")]
    assert rep.figures == expected
    for f in expected:
        with open(f, "rb") as fh:
            head = fh.read(8)
        assert head.startswith(b"\x89PNG") if f.endswith(".png") else b"<" in head
    assert rep.figure_error == "" and rep.status == "ok" and rep.out_dir == str(out)


def test_it_returns_what_it_wrote(study):
    out, rep = study
    with open(out / "summary.json") as f:
        summary = json.load(f)
    assert [c["name"] for c in summary["cases"]] == list(rep.cases) == ["proposed", "without_nn"]
    for c in summary["cases"]:
        mine = rep.cases[c["name"]]
        assert mine["metrics"] == c["metrics"]
        assert (mine["status"], mine["t_end_s"], mine["steps"], mine["controller"]) == (
            c["status"], c["t_end_s"], c["steps"], c["controller"])
    assert rep.table_markdown == (out / "table.md").read_text()
    # The table is of the paper's window, [22, 23] s, which a 2 s run does not reach.
    assert rep.table_markdown.count("not reached") == 2


def test_it_matches_the_cli(study, cli, tmp_path):
    out, rep = study
    cli("reproduce", "--out", tmp_path, "--no-figures", "-q", *SETS)
    for case in ("proposed", "without_nn"):
        assert (out / case / "timeseries.csv").read_bytes() == (tmp_path / case / "timeseries.csv").read_bytes()
    with open(tmp_path / "summary.json") as f:
        theirs = json.load(f)
    for c in theirs["cases"]:
        assert rep.cases[c["name"]]["metrics"] == c["metrics"]
    assert (tmp_path / "table.md").read_text() == rep.table_markdown
    # The NN term changes the run: the two cases differ.
    assert rep.cases["proposed"]["metrics"] != rep.cases["without_nn"]["metrics"]


def test_without_figures(ehsctl, tmp_path):
    rep = ehsctl.reproduce(out_dir=str(tmp_path), scenario=ehsctl.Scenario.paper(SHORT), figures=False)
    assert rep.figures == [] and rep.figure_error == ""
    assert not (tmp_path / "fig1.png").exists() and (tmp_path / "summary.json").is_file()


def test_an_unwritable_directory_is_refused_before_running(ehsctl, tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    with pytest.raises(OSError, match="a_file"):
        ehsctl.reproduce(out_dir=str(blocker / "out"), overrides=SHORT, figures=False)
    with pytest.raises(ValueError, match="out_dir"):
        ehsctl.reproduce(out_dir="", overrides=SHORT)
    with pytest.raises(ValueError, match="did you mean"):
        ehsctl.reproduce(out_dir=str(tmp_path / "x"), overrides={"simulation.duraton_s": 2.0})
    assert not (tmp_path / "x" / "summary.json").exists()
