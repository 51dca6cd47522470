"""The nodes are lifecycle nodes (issue 26, item 4): started with autostart false, a node waits
unconfigured and silent; configure (model, trim, wiring, warm-up) and activate through the standard
services /NODE/change_state and /NODE/get_state, from another process, make it step and publish.
./tvsim run drives its nodes so (every graph test); a plain external node is still watched through
its topics (tests/graph/test_external.py)."""

from __future__ import annotations

from pathlib import Path

import pytest
from nodeproc import probe_a_node

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.ros

MANAGER = r"""
import json, time
import rclpy
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
from rclpy.qos import QoSProfile, ReliabilityPolicy
from tvsim_msgs.msg import NodeHealth
rclpy.init(args=["--ros-args", "--disable-external-lib-logs"])
node = rclpy.create_node("lifecycle_probe")
heard = []
node.create_subscription(NodeHealth, "/tvsim/health", lambda m: heard.append(m.node_name),
                         QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
get = node.create_client(GetState, "/controller/get_state")
change = node.create_client(ChangeState, "/controller/change_state")
assert get.wait_for_service(timeout_sec=120.0) and change.wait_for_service(timeout_sec=60.0)
def call(client, req):
    fut = client.call_async(req)
    rclpy.spin_until_future_complete(node, fut, timeout_sec=120.0)
    return fut.result()
def spin(seconds):
    t = time.monotonic() + seconds
    while time.monotonic() < t:
        rclpy.spin_once(node, timeout_sec=0.05)
out = {"states": [call(get, GetState.Request()).current_state.label]}
spin(1.0)
out["heard_before"] = heard.count("controller")
for tid in (Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_ACTIVATE):
    out.setdefault("ok", []).append(call(change, ChangeState.Request(transition=Transition(id=tid))).success)
    out["states"].append(call(get, GetState.Request()).current_state.label)
spin(1.5)
out["heard_after"] = heard.count("controller")
print(json.dumps(out), flush=True)
"""


def test_a_managed_node_waits_unconfigured_until_driven_through_its_services(ros_env):
    out, log = probe_a_node(["node", "controller", "--clock", "realtime", "--ros-args", "-p", "autostart:=false"], MANAGER, ros_env())
    assert out["states"] == ["unconfigured", "inactive", "active"], log[-2000:]
    assert out["ok"] == [True, True]
    assert out["heard_before"] == 0 and out["heard_after"] > 5  # silent until active, then its 10 Hz heartbeat
    assert "controller ready" in log
