"""ehsctl.montecarlo() is `ehsctl montecarlo`: the same runs.csv for the same seed (and any
number of threads), statistics that match the rows, and the same errors."""
import csv
import json
import math
import statistics

import pytest

from conftest import interrupted_after_one_second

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
    # The dict is summary.json's document, name for name, but for the threads and the wall
    # time, with what the file does not hold.
    summary = json.load(open(tmp_path / "cli" / "summary.json"))
    mine = {k: v for k, v in r.items() if k not in ("replaced_runs", "runs_csv", "table", "figures", "figure_error")}
    for d in (mine, summary):
        d.pop("wall_time_s")
        d.pop("threads")
    assert mine == summary
    # The table is runs.csv's rows as data, cell for cell: numbers to the bit, the status as
    # text, an empty cell as NaN.
    assert list(r["table"]) == list(rows[0])
    for name, column in r["table"].items():
        cells = [x[name] for x in rows]
        if name == "status":
            assert column == cells
        else:
            assert [repr(float(v)) for v in column] == [repr(float(c) if c else math.nan) for c in cells], name


def test_montecarlo_without_uncertainty_is_a_value_error(tmp_path, ehsctl):
    with pytest.raises(ehsctl.ScenarioError, match="uncertainty"):
        ehsctl.montecarlo(runs=2, out_dir=str(tmp_path), figures=False)
    with pytest.raises(ValueError, match="uncertainty.mass_kg"):
        ehsctl.montecarlo(overrides={"uncertainty.mass_kg": "gauss 5%"}, runs=2, out_dir=str(tmp_path),
                          figures=False)


def test_an_out_dir_that_cannot_be_a_directory_is_an_os_error(tmp_path, ehsctl):
    (tmp_path / "a_file").write_text("mine")
    for out in (tmp_path / "a_file", tmp_path / "a_file" / "sub"):
        with pytest.raises(OSError, match="a_file"):
            ehsctl.montecarlo(overrides=SHORT, runs=2, out_dir=str(out), figures=False)
    assert [p.name for p in tmp_path.iterdir()] == ["a_file"] and (tmp_path / "a_file").read_text() == "mine"


def test_a_directory_another_batch_is_writing_is_refused(tmp_path, ehsctl):
    # Another batch holds the directory's lock (ehsctl's own flock, taken here) and says who.
    import fcntl
    import os
    out = tmp_path / "busy"
    out.mkdir()
    with open(out / ".ehsctl-lock", "a+") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        lock.write(f"{os.getpid()} {os.uname().nodename}\n")
        lock.flush()
        with pytest.raises(BlockingIOError, match=rf"another ehsctl \(pid {os.getpid()}\) is writing {out}"):
            ehsctl.montecarlo(overrides=SHORT, runs=2, out_dir=str(out), figures=False)
        assert [p.name for p in out.iterdir()] == [".ehsctl-lock"]
    r = ehsctl.montecarlo(overrides=SHORT, runs=2, out_dir=str(out), figures=False)
    assert r["runs"] == 2 and not (out / ".ehsctl-lock").exists()


def test_replacing_an_unfinished_batch_is_said(tmp_path, ehsctl):
    # An unfinished batch's checkpoint (a killed batch leaves one): a fresh start replaces its
    # finished runs, with a warning as the command line's note, never silently.
    partial = tmp_path / ".ehsctl-partial"
    partial.mkdir()
    (partial / "checkpoint.json").write_text('{"version": 2, "rows": 5}')
    with pytest.warns(UserWarning, match=r"held an unfinished batch \(5 runs done\), replaced by this one"):
        r = ehsctl.montecarlo(overrides=SHORT, runs=2, out_dir=str(tmp_path), figures=False)
    assert r["replaced_runs"] == 5 and not partial.exists()


def test_the_per_run_table_is_runs_csv(tmp_path, ehsctl):
    r = ehsctl.montecarlo(overrides=SHORT, runs=5, threads=2, seed=4, out_dir=str(tmp_path), figures=False)
    rows = list(csv.DictReader(open(tmp_path / "runs.csv")))
    table = r["table"]
    assert list(table) == list(rows[0])
    assert table["status"] == [x["status"] for x in rows]
    for name in ("mass_kg", "max_abs_error_m", "rms_error_m"):
        assert list(table[name]) == [float(x[name]) for x in rows], name
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame(table)
    assert frame.shape == (5, len(rows[0]))


INTERRUPTED = """
import sys, time, ehsctl
t0 = time.time()
try:
    ehsctl.montecarlo(overrides={"uncertainty.mass_kg": "uniform 20%", "simulation.integrator": "rk4"},
                      runs=400, threads=2, out_dir=sys.argv[1], figures=False)
except KeyboardInterrupt:
    sys.exit(130)
sys.exit(0)
"""


def test_ctrl_c_stops_a_montecarlo_within_two_seconds(tmp_path, ehsctl):
    # 400 rk4 runs of 40 s take minutes; SIGINT after one second must end it within two, with
    # KeyboardInterrupt, its finished runs kept in the checkpoint (as a killed batch leaves it).
    rc, stopped_after = interrupted_after_one_second(INTERRUPTED, tmp_path / "mc")
    assert rc == 130, rc
    assert stopped_after < 2.0, stopped_after
    assert (tmp_path / "mc" / ".ehsctl-partial" / "checkpoint.json").exists()
    assert not (tmp_path / "mc" / "summary.json").exists()


def test_progress_is_reported_while_it_runs(tmp_path, ehsctl):
    seen = []
    ehsctl.montecarlo(overrides={**SHORT, "simulation.integrator": "rk4"}, runs=12, threads=2, out_dir=str(tmp_path),
                      figures=False, progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (12, 12)
    assert all(total == 12 for _, total in seen)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)  # never backwards, never twice the same
    assert len(set(d for d, _ in seen)) == len(seen)
    pytest.importorskip("tqdm")
    ehsctl.montecarlo(overrides=SHORT, runs=3, out_dir=str(tmp_path / "bar"), figures=False, progress=True)
    with pytest.raises(TypeError, match="progress"):
        ehsctl.montecarlo(overrides=SHORT, runs=3, out_dir=str(tmp_path / "x"), figures=False, progress=3)
