"""A node provided from outside (a rig): examples/external_actuator.py, which uses only rclpy
and tvsim_msgs, takes the place of our actuators node; the supervisor waits for it, checks its
types and QoS against the bus table, and watches it."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "external_actuator.py"
pytestmark = pytest.mark.ros
RUN_TIMEOUT_S = 240.0  # a whole run with set-up on a loaded machine


def _example(env: dict, *args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(EXAMPLE), "--duration", "90", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, cwd=ROOT, env=env)


def test_the_example_external_actuator_runs_in_place_of_ours(tmp_path, ros_env, run_cli):
    env = ros_env()
    ext = _example(env)
    try:
        bag = tmp_path / "ext"
        proc = run_cli("run", "cruise_vector_20", "--clock", "realtime", "--duration", "4", "--external", "actuators",
                       "--record", str(bag), "--quiet", env=env, timeout=RUN_TIMEOUT_S)
        assert proc.returncode == 0, proc.stderr[-2000:]
    finally:
        ext.terminate()
        ext.communicate(timeout=20)
    rep = json.loads(run_cli("analyze", str(bag), "--json", env=env, timeout=RUN_TIMEOUT_S).stdout)
    assert rep["topics"]["/nozzle/actuator_state"]["rate_hz"] == pytest.approx(200.0, rel=0.1)  # its rate, on a loaded machine
    assert rep["health"]["actuators"]["step_count"] > 500  # its heartbeats, on the bus as the ICD says
    assert rep["metrics"]["a8_upper_fluctuation_pct"] > 0  # the loop closed through the outside process


def test_an_external_node_with_the_wrong_qos_is_refused_by_name(ros_env, run_cli):
    env = ros_env()
    ext = _example(env, "--reliability", "best_effort")
    try:
        proc = run_cli("run", "cruise_vector_20", "--clock", "realtime", "--duration", "2", "--external", "actuators",
                       "--no-record", "--quiet", env=env, timeout=RUN_TIMEOUT_S)
    finally:
        ext.terminate()
        ext.communicate(timeout=20)
    assert proc.returncode == 1
    assert "external actuators: /nozzle/actuator_state QoS: reliability best_effort offered, reliable required" in proc.stderr


def test_a_missing_external_node_times_out_with_a_message(ros_env, run_cli):
    proc = run_cli("run", "cruise_vector_20", "--clock", "realtime", "--duration", "2", "--external", "actuators",
                   "--no-record", "--quiet", "--ready-timeout", "8", env=ros_env(), timeout=RUN_TIMEOUT_S)
    assert proc.returncode == 1
    assert "external actuators not found on ROS domain" in proc.stderr and "examples/external_actuator.py" in proc.stderr
    bad = run_cli("run", "cruise_vector_20", "--external", "nosuch", "--no-record", "--quiet", env=ros_env(), timeout=RUN_TIMEOUT_S)
    assert bad.returncode == 2 and "is not a node of the graph" in bad.stderr
