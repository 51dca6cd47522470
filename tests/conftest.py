"""Shared fixtures: a ROS domain of this test run's own, and a way to run the CLI.

Every run claims a free ROS_DOMAIN_ID (an flock on /tmp/tvsim-ros-domains/<id>.lock held
for the whole session) and keeps discovery on localhost, so runs never cross.
"""

from __future__ import annotations

import fcntl
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_DOMAIN_DIR = Path("/tmp/tvsim-ros-domains")
_held: list = []


def _claim_domain() -> int:
    _DOMAIN_DIR.mkdir(parents=True, exist_ok=True)
    start = os.getpid() % 100
    for k in range(100):
        domain = 1 + (start + k) % 100
        fh = open(_DOMAIN_DIR / f"{domain}.lock", "w")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            continue
        _held.append(fh)
        return domain
    raise RuntimeError("no free ROS domain id in 1..100")


def pytest_configure(config: pytest.Config) -> None:
    if "TVSIM_TEST_DOMAIN" not in os.environ:
        os.environ["TVSIM_TEST_DOMAIN"] = str(_claim_domain())
    os.environ["ROS_DOMAIN_ID"] = os.environ["TVSIM_TEST_DOMAIN"]
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.setdefault("TVSIM_ROOT", str(ROOT))


def pytest_report_header(config: pytest.Config) -> str:
    return f"tvsim: ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']} discovery=LOCALHOST"


@pytest.fixture(scope="session")
def ros_env():
    """A factory: ``ros_env()`` returns an environment on one more ROS domain claimed for this run."""

    def _env() -> dict:
        env = os.environ.copy()
        env["ROS_DOMAIN_ID"] = str(_claim_domain())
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
