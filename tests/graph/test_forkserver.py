"""The fork server: nodes forked from one warm process, held as processes (real processes, real DDS)."""

from __future__ import annotations

import signal
import time

import psutil
import pytest

from tvsim.graph.forkserver import ForkServer
from tvsim.graph.registry import node_ros_args

pytestmark = pytest.mark.ros


def _lines_until(proc, text: str, timeout_s: float = 60.0) -> list[str]:
    """The node's output up to the line ``text`` (its stdout is a real pipe)."""
    out = []
    t0 = time.monotonic()
    for line in proc.stdout:
        out.append(line.rstrip("\n"))
        if line.strip() == text:
            return out
        assert time.monotonic() - t0 < timeout_s, out
    raise AssertionError(f"no {text!r} line; got {out}")


def test_a_forked_node_is_ready_named_stopped_and_reaped(ros_env):
    server = ForkServer("cruise_vector_20", None, "", ros_env())
    try:
        node = server.spawn("nozzle_kinematics", node_ros_args("cruise_vector_20", "lockstep"))
        assert node.poll() is None
        out = _lines_until(node, "nozzle_kinematics ready")
        assert server.note == ""  # the runner was prebuilt: the node took it
        assert not [x for x in out if "error" in x.lower()], out
        p = psutil.Process(node.pid)
        assert p.name() == "nozzle_kinemati"  # its node name, as far as Linux keeps it
        assert p.ppid() == server.proc.pid  # forked by the server, not started by us
        assert psutil.Process(server.proc.pid).num_threads() <= 4  # no DDS in the server: OpenBLAS only
        node.send_signal(signal.SIGINT)
        assert node.wait(timeout=30) == 0  # a clean stop, its exit code relayed
        assert node.poll() == 0 and not psutil.pid_exists(node.pid) or psutil.Process(node.pid).status() == "zombie"
    finally:
        server.close()
    assert server.proc.returncode == 0


def test_a_killed_node_reports_its_signal_and_closing_the_server_ends_the_rest(ros_env):
    server = ForkServer("cruise_vector_20", None, "", ros_env())
    a = server.spawn("controller", node_ros_args("cruise_vector_20", "lockstep"))
    b = server.spawn("engine", node_ros_args("cruise_vector_20", "lockstep"))
    _lines_until(a, "controller ready")
    a.kill()
    assert a.wait(timeout=30) == -signal.SIGKILL
    assert b.poll() is None  # the other lives on
    server.close()
    assert b.wait(timeout=30) in (-signal.SIGKILL, -signal.SIGTERM)  # the server's SIGKILL or the kernel's SIGTERM
    assert not psutil.pid_exists(b.pid) or psutil.Process(b.pid).status() == psutil.STATUS_ZOMBIE


def test_a_node_that_cannot_build_reports_as_a_cold_node_does(ros_env):
    server = ForkServer("no_such_scenario", None, "", ros_env())
    try:
        node = server.spawn("controller", node_ros_args("no_such_scenario", "lockstep"))
        assert node.wait(timeout=60) == 1
        out = node.stdout.read()
        assert "node error:" in out and "no_such_scenario" in out, out
        assert "no_such_scenario" in server.note  # the server said what it could not prebuild
    finally:
        server.close()
