"""ehsctl.run() against `ehsctl run`: the same library, so the same numbers, bit for bit.

timeseries.csv holds shortest round-trip decimal text, which Python's float() reads back to
the very double written; summary.json (nlohmann-json) round-trips its doubles the same way.
So the comparisons below are exact, not approximate.
"""
import json
import math

import numpy as np
import pytest

from conftest import interrupted_after_one_second, read_csv


@pytest.fixture(scope="module")
def cli_paper(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_paper")
    cli("run", "scenarios/paper.toml", "--out", out, "-q")
    header, columns = read_csv(out / "timeseries.csv")
    with open(out / "summary.json") as f:
        summary = json.load(f)
    return header, columns, summary


@pytest.fixture(scope="module")
def py_paper(ehsctl):
    return ehsctl.run("scenarios/paper.toml")


def test_columns_are_the_csv_header(cli_paper, py_paper):
    header, _, _ = cli_paper
    assert list(py_paper.columns) == header
    assert len(header) == 15


@pytest.mark.parametrize(
    "name",
    ["t", "y", "y_d", "e", "u", "u_sat", "p_L", "p_Ld", "z", "r", "w_hat",
     "y_dot", "sigma", "delta_hat", "theta_z0"],
)
def test_every_column_equals_the_csv_exactly(cli_paper, py_paper, name):
    _, columns, _ = cli_paper
    a = getattr(py_paper, name)
    assert isinstance(a, np.ndarray) and a.dtype == np.float64
    assert a is py_paper[name] or np.array_equal(a, py_paper[name])
    # 40 s at one row per millisecond, both ends included: 40 001 rows.
    assert a.shape == (40001,)
    assert np.array_equal(a, columns[name]), f"{name}: first difference at row {np.argmax(a != columns[name])}"


def test_metrics_equal_summary_json_exactly(cli_paper, py_paper):
    _, _, summary = cli_paper
    case = summary["cases"][0]
    assert py_paper.metrics == case["metrics"]
    assert py_paper.status == case["status"] == "ok"
    assert py_paper.t_end_s == case["t_end_s"] == 40.0
    assert py_paper.steps == case["steps"]
    assert py_paper.controller == case["controller"] == "robust_nn_backstepping"


def test_series_hold_together(py_paper):
    r = py_paper
    # The default integrator lands on every output time t_k = k·Δ (Δ = 1e-3 s), computed the
    # loop's way (SimConfig::output_time).
    assert np.array_equal(r.t, np.arange(40001, dtype=np.float64) * 1e-3)
    # e = y_d − y (eq. 11) and u_sat = sat(u) with the paper's ±7.9 mm (eq. 8).
    assert np.array_equal(r.e, r.y_d - r.y)
    assert np.array_equal(r.u_sat, np.clip(r.u, -7.9e-3, 7.9e-3))
    # y_d = 28 + 24.5 sin(2π·0.1·t − π/2) mm (docs/design.md §5), and y(0) = 0.
    assert np.allclose(r.y_d, 0.028 + 0.0245 * np.sin(2 * math.pi * 0.1 * r.t - math.pi / 2), rtol=0, atol=1e-15)
    assert r.y[0] == 0.0 and r.e[0] == r.y_d[0]


def test_metrics_agree_with_the_recorded_series(py_paper):
    r, m = py_paper, py_paper.metrics
    # The metrics see every integration step and every row: the series' maximum can only be
    # smaller, and the largest error is the initial one, y_d(0) − y(0) = 3.5 mm.
    assert m["max_abs_error_m"] == np.max(np.abs(r.e)) == abs(r.e[0])
    assert m["max_abs_error_m"] == pytest.approx(3.5e-3, abs=1e-15)
    (w,) = m["windows"]
    inside = (r.t >= 22.0) & (r.t <= 23.0)
    assert (w["t0"], w["t1"]) == (22.0, 23.0)
    # Every accepted step inside the window, and at least the 1001 rows there.
    assert w["samples"] >= np.count_nonzero(inside) == 1001
    assert np.max(np.abs(r.e[inside])) <= w["max_abs_error_m"] <= np.max(np.abs(r.e[inside])) * 1.01
    # RMS from the samples by the trapezoidal rule, as the metrics do it from the steps.
    e2 = r.e**2
    rms = math.sqrt(np.sum((e2[1:] + e2[:-1]) / 2 * np.diff(r.t)) / 40.0)
    assert m["rms_error_m"] == pytest.approx(rms, rel=1e-4)
    # Every accepted step, and every output row a step lands on or (ros34pw2's dense output)
    # that lies inside a step: steps + 1 ≤ samples ≤ steps + rows, and rows ≤ samples.
    assert r.steps + 1 <= m["samples"] <= r.steps + len(r.t) and m["samples"] >= len(r.t)
    assert m["duration_s"] == 40.0
    # Saturated rows: the fraction of time u is outside its limits, within a row's worth.
    assert m["saturation_time_fraction"] == pytest.approx(np.mean(r.u != r.u_sat), abs=2e-3)


def test_the_window_error_is_the_documented_one(py_paper):
    # README.md: max |e| over [22, 23] s = 2.1251 mm with the paper's scenario (the default
    # integrator, ros34pw2 with the relay's equivalent control), 2.1254 mm with rk4 at
    # dt = 1e-5 s and 2.1251 mm with rk4 at dt = 1e-6 s (docs/reproduction.md).
    assert py_paper.metrics["windows"][0]["max_abs_error_m"] * 1e3 == pytest.approx(2.1251, abs=5e-5)


def test_arrays_own_their_memory(py_paper, ehsctl):
    # Each array keeps its buffer alive by itself (no copy, no dangling pointer).
    e = ehsctl.run(overrides={"simulation.duration_s": 0.01, "metrics.windows_s": []}).e
    import gc

    gc.collect()
    assert e.shape == (11,) and np.isfinite(e).all()
    assert e.flags["OWNDATA"] is False and e.base is not None


def test_run_takes_a_scenario_a_path_a_dict_or_none(ehsctl, tmp_path):
    short = {"simulation": {"duration_s": 0.05}, "metrics": {"windows_s": [[0.0, 0.05]]}}
    a = ehsctl.run(short)
    b = ehsctl.run(ehsctl.Scenario.from_dict(short))
    c = ehsctl.run(None, overrides={"simulation.duration_s": 0.05, "metrics.windows_s": [(0, 0.05)]})
    p = tmp_path / "short.toml"
    p.write_text("[simulation]\nduration_s = 0.05\n[metrics]\nwindows_s = [[0.0, 0.05]]\n")
    d = ehsctl.run(p)  # an os.PathLike
    e = ehsctl.run(str(p))
    for other in (b, c, d, e):
        assert np.array_equal(a.y, other.y)
        assert a.metrics == other.metrics
    assert a.y.shape == (51,)
    with pytest.raises(TypeError):
        ehsctl.run(42)


def test_a_diverged_run_says_so(ehsctl, cli, tmp_path):
    # A tiny divergence limit: |y| exceeds 1 mm well before the end (y_d starts at 3.5 mm).
    sets = {"simulation.divergence_position_m": 1e-3, "simulation.duration_s": 2.0,
            "metrics.windows_s": [[0.0, 1.0]]}
    r = ehsctl.run(overrides=sets)
    assert r.status == "diverged"
    assert 0 < r.t_end_s < 2.0
    assert r.t[-1] <= r.t_end_s
    p = cli("run", "--out", tmp_path, "-q", *[f"--set={k}={v}" for k, v in
                                              [("simulation.divergence_position_m", "1e-3"),
                                               ("simulation.duration_s", "2.0"),
                                               ("metrics.windows_s", "[[0.0, 1.0]]")]], check=False)
    assert p.returncode == 3
    with open(tmp_path / "summary.json") as f:
        case = json.load(f)["cases"][0]
    assert case["status"] == "diverged" and case["t_end_s"] == r.t_end_s
    assert case["metrics"] == r.metrics


@pytest.mark.parametrize("integrator", ["bs3", "ros34pw2"])
def test_the_fast_paths_equal_the_cli_too(ehsctl, cli, tmp_path, integrator):
    # The fast paths through an override: the same library, so again bit for bit, and each
    # records the integrator it ran with.
    cli("run", "scenarios/paper.toml", "--integrator", integrator, "--out", tmp_path, "-q")
    header, columns = read_csv(tmp_path / "timeseries.csv")
    with open(tmp_path / "summary.json") as f:
        case = json.load(f)["cases"][0]
    r = ehsctl.run("scenarios/paper.toml", overrides={"simulation.integrator": integrator})
    for name in header:
        assert np.array_equal(r[name], columns[name]), name
    assert r.metrics == case["metrics"]
    assert r.steps == case["steps"]
    assert r.steps < 1_000_000  # adaptive: rk4 takes 4e6 steps of dt over the 40 s


def test_the_rig_preset_has_the_rig_columns_as_the_csv_does(ehsctl, cli, tmp_path):
    short = {"simulation.duration_s": 2.0, "metrics.windows_s": [[1.0, 2.0]]}
    r = ehsctl.run("scenarios/rig_servo_valve.toml", overrides=short)
    out = tmp_path / "rig"
    cli("run", "scenarios/rig_servo_valve.toml", "--set", "simulation.duration_s=2",
        "--set", "metrics.windows_s=[[1.0,2.0]]", "--out", out, "-q")
    header, columns = read_csv(out / "timeseries.csv")
    assert list(r.columns) == header
    assert header[-3:] == ["x_v", "p_A", "p_B"]
    for name in ("x_v", "p_A", "p_B", "p_L"):
        assert np.array_equal(r[name], np.array(columns[name])), name
    # The controller's p_L of two chambers: p_A − (A_B/A_A) p_B.
    alpha = 1.2252e-4 / 2.0106e-4
    assert np.allclose(r["p_L"], r["p_A"] - alpha * r["p_B"], rtol=0, atol=1e-6 * np.max(np.abs(r["p_A"])))
    with pytest.raises(KeyError, match="x_v,p_A,p_B"):
        r["x_w"]


def test_a_laws_own_signals_are_columns_of_its_runs_as_in_the_csv(ehsctl, cli, tmp_path, py_paper):
    # The PID declares the four terms of its command (kSignals): its runs have them, after the
    # plant's columns, equal to the CSV's, and their sum is its u; the paper's law has none.
    short = {"controller.type": "pid", "simulation.duration_s": 2.0, "metrics.windows_s": []}
    r = ehsctl.run(overrides=short)
    out = tmp_path / "pid"
    cli("run", "--set", "controller.type=pid", "--set", "simulation.duration_s=2", "--set", "metrics.windows_s=[]",
        "--out", out, "-q")
    header, columns = read_csv(out / "timeseries.csv")
    assert list(r.columns) == header
    assert header[-4:] == ["pid_p", "pid_i", "pid_d", "pid_ff"]
    for name in header[-4:]:
        assert np.array_equal(r[name], np.array(columns[name])), name
    assert np.array_equal(r["pid_p"] + r["pid_i"] + r["pid_d"] + r["pid_ff"], r["u"])
    assert "pid_p" not in py_paper.columns


def test_result_is_a_mapping_of_its_columns(py_paper):
    assert len(py_paper) == 40001
    assert list(py_paper.keys()) == list(py_paper.columns)
    assert "p_L" in py_paper and "nope" not in py_paper
    d = py_paper.to_dict()
    assert list(d) == list(py_paper.columns) and d["y"] is py_paper["y"]


def test_to_pandas_is_timeseries_csv(cli_paper, py_paper):
    pd = pytest.importorskip("pandas")
    header, columns, _ = cli_paper
    frame = py_paper.to_pandas()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == header and len(frame) == 40001
    for name in header:
        assert np.array_equal(frame[name].to_numpy(), columns[name]), name


def test_results_and_scenarios_pickle(ehsctl, py_paper):
    import pickle

    back = pickle.loads(pickle.dumps(py_paper))
    assert repr(back) == repr(py_paper)
    assert back.metrics == py_paper.metrics and back.status == py_paper.status
    assert back.scenario == py_paper.scenario
    for name in py_paper.columns:
        assert np.array_equal(back[name], py_paper[name]), name
    s = ehsctl.Scenario.from_file("scenarios/scurve_load_step.toml", {"plant.mass_kg": 4.5})
    s2 = pickle.loads(pickle.dumps(s))
    assert s2 == s and s2["plant.mass_kg"] == 4.5 and s2.to_toml() == s.to_toml()


def _window_error(mass):
    import ehsctl

    r = ehsctl.run(overrides={"plant.mass_kg": mass, "simulation.duration_s": 2.0, "metrics.windows_s": [[1.0, 2.0]]})
    return r  # pickled back to the parent


def test_runs_in_worker_processes(ehsctl):
    # concurrent.futures with processes pickles the Result back: the same numbers as here.
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=2) as pool:
        remote = list(pool.map(_window_error, [3.0, 4.0]))
    local = _window_error(4.0)
    assert remote[1].metrics == local.metrics
    assert np.array_equal(remote[1].y, local.y)
    assert remote[0].metrics != remote[1].metrics


def test_a_reference_given_as_arrays_is_a_csv_reference(ehsctl, cli, tmp_path):
    # The same samples as a CSV file and as arrays: the same run, bit for bit.
    t = np.linspace(0.0, 2.0, 21)
    y = 0.02 + 0.01 * np.sin(2 * np.pi * 0.5 * t)
    csv = tmp_path / "ref.csv"
    csv.write_text("t,y_d\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(t, y)))
    scenario = tmp_path / "s.toml"
    scenario.write_text(f'[reference]\ntype = "csv"\nfile = "{csv}"\n[simulation]\nduration_s = 2.0\n')
    from_file = ehsctl.run(str(scenario))
    from_arrays = ehsctl.run(overrides={"simulation.duration_s": 2.0}, reference=(t, y))
    assert np.array_equal(from_arrays.y_d, from_file.y_d)
    assert np.array_equal(from_arrays.y, from_file.y)
    # Checked as the file's samples are: they must cover the horizon, times increasing.
    with pytest.raises(ehsctl.ScenarioError, match="reference"):
        ehsctl.run(overrides={"simulation.duration_s": 3.0}, reference=(t, y))
    with pytest.raises(ehsctl.ScenarioError):
        ehsctl.run(overrides={"simulation.duration_s": 2.0}, reference=(t[::-1], y))
    with pytest.raises(TypeError, match="pair"):
        ehsctl.run(reference=t)


def test_a_load_given_as_arrays_is_a_csv_load(ehsctl, cli, tmp_path):
    # The same samples as load.file and as arrays: the same run, bit for bit; and the load acts
    # (the error differs from the unloaded run's).
    t = np.linspace(0.0, 2.0, 41)
    f = 300.0 * np.sin(2 * np.pi * 1.0 * t)
    csv = tmp_path / "force.csv"
    csv.write_text("t,F_L\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(t, f)))
    scenario = tmp_path / "s.toml"
    scenario.write_text(f'[load]\ntype = "csv"\nfile = "{csv}"\n[simulation]\nduration_s = 2.0\n')
    from_file = ehsctl.run(str(scenario))
    over = {"simulation.duration_s": 2.0}
    from_arrays = ehsctl.run(overrides=over, load=(t, f))
    assert np.array_equal(from_arrays.y, from_file.y)
    assert np.array_equal(from_arrays.p_L, from_file.p_L)
    cli("run", scenario, "--out", tmp_path / "cli", "-q")
    assert np.array_equal(np.loadtxt(tmp_path / "cli" / "timeseries.csv", delimiter=",", skiprows=1)[:, 1],
                          from_file.y)
    unloaded = ehsctl.run(overrides=over)
    assert not np.array_equal(unloaded.y, from_arrays.y)
    # A constant table is plant.load_force_n: the same run exactly (F_L = 0 + 150 against 150 + 0).
    constant = ehsctl.run(overrides=over, load=([0.0, 2.0], [150.0, 150.0]))
    assert np.array_equal(constant.y, ehsctl.run(overrides={**over, "plant.load_force_n": 150.0}).y)
    # The Result's scenario keeps its own load; the samples are checked as the file's are.
    assert from_arrays.scenario["load.type"] == "constant"
    with pytest.raises(ehsctl.ScenarioError, match="load.file.*covers \\[0, 2\\] s but simulation.duration_s = 3"):
        ehsctl.run(overrides={"simulation.duration_s": 3.0}, load=(t, f))
    with pytest.raises(ehsctl.ScenarioError, match="F_L = nan must be finite"):
        ehsctl.run(overrides=over, load=(t, np.where(t > 1.0, np.nan, f)))
    with pytest.raises(ehsctl.ScenarioError, match="times must strictly increase"):
        ehsctl.run(overrides=over, load=(t[::-1], f))
    with pytest.raises(TypeError, match="pair"):
        ehsctl.run(load=f)


def test_run_with_out_dir_writes_what_the_program_writes(ehsctl, cli, tmp_path):
    import json

    over = {"simulation.duration_s": 2.0, "metrics.windows_s": [[1.0, 2.0]]}
    r = ehsctl.run("scenarios/paper.toml", overrides=over, out_dir=tmp_path / "py")
    cli("run", "scenarios/paper.toml", "--set", "simulation.duration_s=2.0", "--set", "metrics.windows_s=[[1.0,2.0]]",
        "--out", tmp_path / "cli", "-q")
    assert (tmp_path / "py" / "timeseries.csv").read_bytes() == (tmp_path / "cli" / "timeseries.csv").read_bytes()
    py_s = json.load(open(tmp_path / "py" / "summary.json"))
    cli_s = json.load(open(tmp_path / "cli" / "summary.json"))
    for s in (py_s, cli_s):
        for c in s["cases"]:
            c.pop("wall_time_s")
    assert py_s == cli_s
    assert r.metrics == py_s["cases"][0]["metrics"]
    with pytest.raises(OSError):
        ehsctl.run(overrides=over, out_dir=tmp_path / "py" / "timeseries.csv")  # a file, not a directory


def test_run_format_npy_is_the_csv_in_numpys_binary(cli, tmp_path):
    # The same run as timeseries.csv and as timeseries.npy: the same columns and the same
    # doubles, bit for bit (the CSV's text round-trips); summary.json names the .npy.
    import json

    args = ["run", "--set", "simulation.duration_s=3", "-q"]
    cli(*args, "--out", tmp_path / "csv")
    cli(*args, "--format", "npy", "--out", tmp_path / "npy")
    assert not (tmp_path / "npy" / "timeseries.csv").exists()
    records = np.load(tmp_path / "npy" / "timeseries.npy")
    header = (tmp_path / "csv" / "timeseries.csv").read_text().split("\n", 1)[0].split(",")
    table = np.loadtxt(tmp_path / "csv" / "timeseries.csv", delimiter=",", skiprows=1)
    assert list(records.dtype.names) == header
    assert records.shape == (table.shape[0],)
    for j, name in enumerate(header):
        assert np.array_equal(records[name], table[:, j]), name
    s = json.load(open(tmp_path / "npy" / "summary.json"))
    assert s["cases"][0]["timeseries"] == "timeseries.npy"
    bad = cli(*args, "--format", "npy", "--plot", "--out", tmp_path / "plot", check=False)
    assert bad.returncode == 2 and "--format npy" in bad.stderr and not (tmp_path / "plot").exists()


RUN_INTERRUPTED = """
import sys, ehsctl
try:  # the default integrator (ros34pw2, dense output): 20 000 s take several seconds
    ehsctl.run(overrides={"simulation.duration_s": 20000.0, "simulation.output_interval_s": 0.01,
                          "metrics.windows_s": []})
except KeyboardInterrupt:
    sys.exit(130)
sys.exit(0)
"""


def test_ctrl_c_stops_a_long_run_within_two_seconds(ehsctl):
    # Before: the interrupt was raised from the dense-output samples, inside a noexcept
    # function of the loop, and Python died with SIGABRT (std::terminate).
    rc, stopped_after = interrupted_after_one_second(RUN_INTERRUPTED)
    assert rc == 130, rc
    assert stopped_after < 2.0
