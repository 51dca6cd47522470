"""Shared fixtures: a ROS domain of this test run's own, and a way to run the CLI.

Every run claims a free ROS_DOMAIN_ID (an flock on /tmp/tvsim-ros-domains/<id>.lock held
for the whole session) and keeps discovery on localhost, so runs never cross (``./tvsim test``
runs two pytest processes side by side, each with its own domain).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_held: list = []


def _claim_domain() -> int:
    from tvsim.domains import claim_free

    c = claim_free(1 + os.getpid() % 100)
    _held.append(c)  # held for the whole session
    return c.domain


def pytest_configure(config: pytest.Config) -> None:
    if "TVSIM_TEST_DOMAIN" not in os.environ:
        os.environ["TVSIM_TEST_DOMAIN"] = str(_claim_domain())
    os.environ["ROS_DOMAIN_ID"] = os.environ["TVSIM_TEST_DOMAIN"]
    os.environ["TVSIM_DOMAIN_HELD"] = os.environ["TVSIM_TEST_DOMAIN"]  # the CLI processes run under this claim
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.setdefault("TVSIM_ROOT", str(ROOT))


def pytest_report_header(config: pytest.Config) -> str:
    return f"tvsim: ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']} discovery=LOCALHOST"


@pytest.fixture(scope="session")
def ros_env():
    """A factory: ``ros_env()`` returns an environment on one more ROS domain claimed for this run."""

    def _env() -> dict:
        env = os.environ.copy()
        env["ROS_DOMAIN_ID"] = env["TVSIM_DOMAIN_HELD"] = str(_claim_domain())
        return env

    return _env


@pytest.fixture(scope="session")
def run_cli():
    """Run ``python -m tvsim ARGS`` in a real process; returns the CompletedProcess (stateless: one per session)."""

    def _run(*args: str, timeout: float = 120.0, check_rc: int | None = None, env: dict | None = None) -> subprocess.CompletedProcess:
        proc = subprocess.run(
            [sys.executable, "-m", "tvsim", *args],
            capture_output=True,
            text=True,
            timeout=timeout,
            cwd=ROOT,
            env=env,
        )
        if check_rc is not None:
            assert proc.returncode == check_rc, f"rc {proc.returncode}\n{proc.stdout}\n{proc.stderr}"
        return proc

    return _run


RUN_TIMEOUT_S = 240.0  # a whole run with set-up on a loaded machine
SHARED_LOCKSTEP_S = "1.5"


@pytest.fixture(scope="session")
def lockstep_bag(tmp_path_factory, ros_env, run_cli) -> Path:
    """One lockstep run of cruise_vector_20 (1.5 s, the default lead), recorded: for every test that only
    reads a lockstep bag (lockstep == in-process, analysis, comparison, replay, Rerun conversion)."""
    bag = tmp_path_factory.mktemp("shared") / "ls"
    proc = run_cli("run", "cruise_vector_20", "--duration", SHARED_LOCKSTEP_S, "--record", str(bag), "--quiet",
                   env=ros_env(), timeout=RUN_TIMEOUT_S)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return bag


@pytest.fixture(scope="session")
def realtime_bag(tmp_path_factory, ros_env, run_cli) -> Path:
    """One realtime run of cruise_vector_20 (4 s), recorded, with its live Rerun recording beside it
    (``live.rrd``): for every test that only reads a realtime run (rates, sequences, stamps, timing,
    deadlines, replay, the live Rerun feed)."""
    bag = tmp_path_factory.mktemp("shared") / "rt"
    proc = run_cli("run", "cruise_vector_20", "--clock", "realtime", "--duration", "4", "--record", str(bag),
                   "--rerun", str(bag.parent / "live.rrd"), "--quiet", env=ros_env(), timeout=RUN_TIMEOUT_S)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return bag
