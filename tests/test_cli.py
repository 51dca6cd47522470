"""The command line and the bootstrap: doctor, help, errors, and no rebuild on a second call."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_doctor_reports_current_build(run_cli):
    proc = run_cli("doctor", "--json", check_rc=0)
    report = json.loads(proc.stdout)
    assert report["problems"] == []
    facts = report["facts"]
    assert facts["tvsim_msgs build"].startswith("current")
    assert facts["RMW_IMPLEMENTATION"] == "rmw_fastrtps_cpp"
    assert facts["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert facts["python"].startswith("CPython 3.11")


def test_help_has_examples(run_cli):
    top = run_cli("--help", check_rc=0).stdout
    assert "Examples" in top and "doctor" in top and "icd" in top
    assert "./tvsim icd --out" in run_cli("icd", "--help", check_rc=0).stdout


def test_help_shows_the_units_in_brackets(run_cli):
    """rich would take [m], [deg], [s] for markup and drop them; every command's help is escaped at registration."""
    loads = run_cli("loads", "--help", check_rc=0, env={**os.environ, "COLUMNS": "200"}).stdout
    assert "Altitude [m]." in loads and "Power-lever angle [deg]." in loads
    euler = run_cli("euler", "--help", check_rc=0, env={**os.environ, "COLUMNS": "200"}).stdout
    assert "Altitude [m]." in euler  # an option object shared with loads, escaped once
    step = run_cli("actuator", "step", "--help", check_rc=0, env={**os.environ, "COLUMNS": "200"}).stdout
    assert "Hold time of each step [s]." in step


def test_bad_cli_argument_is_a_usage_error(run_cli):
    proc = run_cli("bus-probe", "--timeout", "-3")
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and "timeout" in proc.stderr.lower()
    proc = run_cli("no-such-command")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr


def test_second_bootstrap_call_rebuilds_nothing():
    proc = subprocess.run(["bash", str(ROOT / "tvsim"), "exec", "true"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "[tvsim] step" not in proc.stderr, proc.stderr
