"""Losing each node of a realtime run (kill, hang): with the abort policy the run stops with a clear
reason and a readable bag; with the restart policy it completes and the bag shows the gap and the
recovery. The supervisor's decisions are FaultEvents in the bag beside the injector's."""

from __future__ import annotations

import json

import pytest

from tvsim.bag.reader import iter_raw
from tvsim.graph.recorder_node import header_stamp_ns
from tvsim.graph.supervisor import GRAPH_NODES

pytestmark = pytest.mark.ros
TIMEOUT_S = 300.0
OUTPUT = {"flight_conditions": "/fcc/flight_condition", "controller": "/fadec/command", "nozzle_kinematics": "/nozzle/state",
          "actuators": "/nozzle/actuator_state", "load_estimator": "/nozzle/loads", "engine": "/engine/state"}
KILL_EVERY_S = 3.5
REJOIN_S = 9.0  # after the last kill: back-off 1 s plus a forked start-up (about 1 s quiet, 2-4 s loaded) and margin


def _faults(run_cli, env, bag) -> list[tuple[str, str, str]]:
    proc = run_cli("analyze", str(bag), "--json", env=env, timeout=TIMEOUT_S)
    assert proc.returncode == 0, proc.stderr[-2000:]  # the bag is readable and complete
    rep = json.loads(proc.stdout)
    assert rep["state"]["complete"], rep["state"]
    return [(e["source"], e["kind"], e["detail"]) for e in rep["faults"]]


# The supervisor watches every node the same way (its process, its heartbeat), and the restart test below kills
# each node in turn; so the abort policy runs on one node per kind of loss and one more (each run about 20 s of
# the suite's 15 min budget).
@pytest.mark.parametrize("kind,node", [("kill", "actuators"), ("kill", "load_estimator"), ("hang", "engine")])
def test_abort_policy_stops_the_run_with_the_reason_and_a_readable_bag(kind, node, tmp_path, ros_env, run_cli):
    env = ros_env()
    bag = tmp_path / "bag"
    proc = run_cli("run", "cruise_vector_20", "--clock", "realtime", "--duration", "8", "--fault", f"{kind}:{node}@1.5",
                   "--record", str(bag), "--quiet", env=env, timeout=TIMEOUT_S)
    reason = (f"process {node} exited with code 70 (the injected kill)" if kind == "kill"
              else f"no heartbeat from {node} for 1 s")
    assert proc.returncode == 1 and f"tvsim run: {reason}" in proc.stderr, proc.stderr[-2000:]
    ev = _faults(run_cli, env, bag)
    assert ("injector", f"inject_{kind}", f"{kind}:{node}@1.5 ({node})") in ev
    assert ("supervisor", "node_exit" if kind == "kill" else "node_silent", reason) in ev
    assert ("supervisor", "run_aborted", reason) in ev
    stamps = [header_stamp_ns(d) for _, _, _, _, d in iter_raw(bag, [OUTPUT[node]])]
    assert len(stamps) > 50  # it ran before it was lost


def test_restart_policy_brings_each_killed_node_back_in_turn(tmp_path, ros_env, run_cli):
    env = ros_env()
    bag = tmp_path / "bag"
    kills = {n: 2.0 + KILL_EVERY_S * i for i, n in enumerate(GRAPH_NODES)}
    args = [a for n in GRAPH_NODES for a in ("--restart", n)] + [a for n, t in kills.items() for a in ("--fault", f"kill:{n}@{t:g}")]
    proc = run_cli("run", "cruise_vector_20", "--clock", "realtime", "--duration", f"{max(kills.values()) + REJOIN_S:g}",
                   "--record", str(bag), "--quiet", *args, env=env, timeout=TIMEOUT_S)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "restart 1/3" in proc.stdout + proc.stderr and "rejoined" in proc.stdout  # said on the command line too
    ev = _faults(run_cli, env, bag)
    said = "\n".join(f"{s} {k}: {d}" for s, k, d in ev) + "\n--- supervisor:\n" + proc.stderr[-3000:]  # what happened instead
    for n in GRAPH_NODES:
        assert ("supervisor", "node_exit", f"process {n} exited with code 70 (the injected kill)") in ev, f"{n}\n{said}"
        assert any(s == "supervisor" and k == "node_restart" and d.startswith(f"{n}:") for s, k, d in ev), n
        assert ("supervisor", "node_rejoined", f"{n} rejoined the run") in ev, n
        st = [header_stamp_ns(d) for _, _, _, _, d in iter_raw(bag, [OUTPUT[n]])]
        gaps = [(b - a) * 1e-9 for a, b in zip(st, st[1:])]
        i = max(range(len(gaps)), key=gaps.__getitem__)
        assert gaps[i] > 1.0, (n, gaps[i])  # the gap while it was down (back-off 1 s plus its start-up)
        assert len(st) - i - 1 > 20, n  # and it published again after rejoining
        assert all(b > a for a, b in zip(st, st[1:])), n  # in order: the restarted node joins at the current tick
