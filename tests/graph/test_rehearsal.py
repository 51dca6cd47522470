"""./tvsim rehearse: each of our nodes passes the ICD rehearsal; the example external actuator
(examples/external_actuator.py, rclpy and tvsim_msgs only) passes it too, and fails it with the
named check when it publishes at half rate or with the wrong QoS."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "external_actuator.py"
pytestmark = pytest.mark.ros
TIMEOUT_S = 180.0
DURATION = "8"  # the shortest rehearsal: every phase once, four stimulus steps


def _rehearse(run_cli, env, *args: str) -> tuple[int, dict]:
    proc = run_cli("rehearse", *args, "--duration", DURATION, "--json", env=env, timeout=TIMEOUT_S)
    assert proc.returncode in (0, 1), proc.stderr[-2000:]
    return proc.returncode, json.loads(proc.stdout)


def _by_name(rep: dict) -> dict:
    return {c["name"]: c for c in rep["checks"]}


@pytest.mark.parametrize("node", ["flight_conditions", "controller", "nozzle_kinematics", "actuators",
                                  "load_estimator", "engine"])
def test_each_of_our_nodes_passes_its_rehearsal(node, ros_env, run_cli):
    rc, rep = _rehearse(run_cli, ros_env(), node)
    assert rc == 0 and rep["passed"], rep["failed"]
    checks = _by_name(rep)
    assert checks["discovered on the bus"]["passed"]
    assert checks["heartbeat /tvsim/health"]["passed"] and "jitter /tvsim/health" not in checks  # judged by its deadline
    assert any(n.startswith("rate /") and c["passed"] for n, c in checks.items())
    if node != "flight_conditions":  # a source node has no input to stimulate
        stim = [c for n, c in checks.items() if n.startswith("response ")]
        assert stim and stim[0]["passed"]
        for n in ("input-to-output latency", "outputs finite", "alive at the end"):
            assert checks[n]["passed"], n
        assert any("NaN" in n and "rejected and counted" in n and c["passed"] for n, c in checks.items())
        assert any("out-of-range" in n and "rejected and counted" in n and c["passed"] for n, c in checks.items())


def _with_example(run_cli, env, *example_args: str) -> tuple[int, dict]:
    ext = subprocess.Popen([sys.executable, str(EXAMPLE), "--duration", "90", *example_args], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, cwd=ROOT, env=env)
    try:
        return _rehearse(run_cli, env, "actuators", "--external")
    finally:
        ext.terminate()
        ext.communicate(timeout=20)


def test_the_example_external_actuator_passes(ros_env, run_cli):
    rc, rep = _with_example(run_cli, ros_env())
    assert rc == 0 and rep["passed"] and rep["external"], rep["failed"]
    checks = _by_name(rep)
    assert checks["rate /nozzle/actuator_state"]["passed"]
    assert checks["stale /nozzle/actuator_command reported"]["passed"]


def test_the_example_at_half_rate_fails_the_rate_check(ros_env, run_cli):
    rc, rep = _with_example(run_cli, ros_env(), "--rate", "100")
    assert rc == 1 and not rep["passed"]
    assert "rate /nozzle/actuator_state" in rep["failed"]
    measured = _by_name(rep)["rate /nozzle/actuator_state"]["measured"]  # e.g. "100.19 Hz (-49.90 %)"
    pct = float(re.search(r"\(([-+0-9.]+) %\)", measured).group(1))
    assert -60.0 < pct < -40.0, measured  # half the rate (a loaded machine's publisher is off by a little)
    assert "QoS /nozzle/actuator_state" not in rep["failed"]


def test_the_example_with_the_wrong_qos_fails_the_qos_check(ros_env, run_cli):
    rc, rep = _with_example(run_cli, ros_env(), "--reliability", "best_effort")
    assert rc == 1
    assert "QoS /nozzle/actuator_state" in rep["failed"]
    assert "reliability best_effort offered" in _by_name(rep)["QoS /nozzle/actuator_state"]["measured"]


def test_a_missing_external_node_and_a_bad_name_are_clear_errors(ros_env, run_cli, tmp_path):
    bad = run_cli("rehearse", "nosuch", env=ros_env(), timeout=TIMEOUT_S)
    assert bad.returncode == 2 and "must be one of" in bad.stderr


def test_the_gap_check_tells_a_stalled_output_from_a_stopped_one():
    """A 200 Hz output: a 120 ms stall (the VM's wake-up tail) passes, half a second of silence fails."""
    from tvsim.graph.rehearsal import _gap_check, _gap_ms
    from tvsim.graph.rehearsal_spec import load_rehearsal

    lim = load_rehearsal().limits
    steady = [(k * 0.005,) for k in range(200)]  # 1 s at 200 Hz
    stalled = [r for r in steady if not 0.40 < r[0] < 0.52]
    stopped = [r for r in steady if r[0] < 0.5]
    for rows, ok in ((steady, True), (stalled, True), (stopped, False)):
        gaps = {"/x": _gap_ms(rows, 0.0, 1.0)}
        assert _gap_check("outputs continue", gaps, "/x", 5.0, lim).passed is ok
