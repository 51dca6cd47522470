"""Shared fixtures: a ROS domain of this test run's own, and a way to run the CLI.

Every run claims a free ROS_DOMAIN_ID (an flock on /tmp/tvsim-ros-domains/<id>.lock held
for the whole session) and keeps discovery on localhost, so runs never cross.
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
