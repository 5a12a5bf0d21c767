"""Shared fixtures of the Python module's tests.

The module is the one on sys.path (CTest sets PYTHONPATH to the build's python/ directory);
the program it is compared with is $EHSCTL_CLI, else build/release/ehsctl. Every test runs
from the repository root, so that paths in messages read as a user would type them.
"""
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def _at_repo_root(monkeypatch):
    monkeypatch.chdir(REPO)


@pytest.fixture(scope="session")
def cli():
    """Runs the ehsctl program: cli("run", "scenarios/paper.toml", ...) -> CompletedProcess."""
    exe = os.environ.get("EHSCTL_CLI") or str(REPO / "build" / "release" / "ehsctl")
    if not os.access(exe, os.X_OK):
        pytest.fail(f"the ehsctl program is needed to compare with: {exe} (set EHSCTL_CLI)")

    def run(*args, check=True):
        p = subprocess.run([exe, *map(str, args)], cwd=REPO, capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"ehsctl {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def ehsctl():
    import ehsctl as module  # the one under test, from PYTHONPATH or the .pth of scripts/build.sh

    return module


def read_csv(path):
    """timeseries.csv as {column: numpy array}, every number read by Python's own float()."""
    import numpy as np

    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [line.rstrip("\n").split(",") for line in f]
    return header, {name: np.array([float(r[i]) for r in rows]) for i, name in enumerate(header)}


def interrupted_after_one_second(code, *args):
    """Runs `code` in a new Python (not a shell's background job, which would ignore SIGINT),
    sends it SIGINT after one second, and returns (its exit code, seconds from SIGINT to exit)."""
    import os
    import signal
    import subprocess
    import sys
    import time

    p = subprocess.Popen([sys.executable, "-c", code, *map(str, args)], env=dict(os.environ))
    time.sleep(1.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    rc = p.wait(timeout=120)
    return rc, time.monotonic() - sent
