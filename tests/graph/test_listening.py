"""What a running graph listens on (issue 28): with localhost discovery every socket of every tvsim process,
the live Rerun server's included, is on loopback; with --peer, only on the interface that reaches the peer.
(A plain lockstep run is checked in test_graph.py's SIGINT test; the two-host run in test_two_hosts.py.)"""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from listening import beyond, bound_sockets, host_address

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.ros
HANG_S = 180.0  # only to catch a hang


def _sample(proc: subprocess.Popen, until, timeout: float = HANG_S) -> set:
    """The union of the process tree's bound sockets, sampled every 0.2 s until ``until(socks)`` or the process ends."""
    seen: set = set()
    end = time.monotonic() + timeout
    while proc.poll() is None and time.monotonic() < end:
        seen |= bound_sockets(proc.pid)
        if until(seen):
            return seen
        time.sleep(0.2)
    return seen


def _graph_up(socks: set) -> bool:
    """Every node, the recorder and the supervisor have their participants (one per process: 8 DDS processes)."""
    return len({s.process for s in socks if s.proto == "udp"}) >= 8


def test_a_realtime_run_served_live_listens_on_loopback_only(ros_env):
    proc = subprocess.Popen([sys.executable, "-m", "tvsim", "run", "cruise_vector_20", "--clock", "realtime", "--duration", "60",
                             "--no-record", "--rerun-serve"], cwd=ROOT, env=ros_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        socks = _sample(proc, lambda s: _graph_up(s) and any(x.proto == "tcp" for x in s))
        more = _sample(proc, lambda s: False, timeout=2.0)  # a while longer: the sockets opened as discovery goes on
    finally:
        proc.send_signal(signal.SIGINT)
        out = proc.communicate(timeout=HANG_S)[0]
    socks |= more
    assert _graph_up(socks), out[-3000:]
    assert not beyond(socks, ["127.0.0.0/8"]), beyond(socks, ["127.0.0.0/8"])
    grpc = re.search(r"rerun --connect rerun\+http://127\.0\.0\.1:(\d+)/proxy", out)
    web = re.search(r"web viewer at http://127\.0\.0\.1:(\d+)/\?url=rerun%2Bhttp%3A%2F%2F127\.0\.0\.1%3A(\d+)", out)
    assert grpc and web and web.group(2) == grpc.group(1), out[-3000:]  # the printed URLs are the real ones
    tcp = {s.port for s in socks if s.proto == "tcp"}
    assert {int(grpc.group(1)), int(web.group(1))} <= tcp, (tcp, out[-2000:])
    assert "WARNING" not in out


def test_with_a_peer_the_graph_listens_only_on_the_interface_to_it(ros_env):
    addr = host_address()
    if addr is None:
        pytest.skip("this host has no IPv4 address but loopback")
    env = {**ros_env(), "FASTDDS_BUILTIN_TRANSPORTS": "UDPv4"}  # the rig's transport: UDP (shared memory opens no socket)
    proc = subprocess.Popen([sys.executable, "-m", "tvsim", "run", "cruise_vector_20", "--clock", "lockstep", "--duration", "2",
                             "--no-record", "--peer", addr, "--quiet"], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        socks = _sample(proc, lambda s: False)  # to the end of the run
    finally:
        if proc.poll() is None:
            proc.kill()
        out = proc.communicate(timeout=HANG_S)[0]
    assert proc.returncode == 0, out[-3000:]
    assert len({s.process for s in socks}) >= 7, socks  # the supervisor, the fork server's six nodes
    assert not beyond(socks, [addr]), beyond(socks, [addr])
