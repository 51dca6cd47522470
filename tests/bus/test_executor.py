"""The nodes' executor delivers every message of a burst to a busy process (real DDS, two processes).

Jazzy's EventsExecutor loses new-message events when messages arrive while the process is not
spinning; tvsim.bus.ros.Spinner takes what waits in the reader queues. Without it (the sweep
switched off), the subscriber below got 221 of the 1500 messages through its callback.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.ros
N = 1500

_PUBLISHER = textwrap.dedent("""
    import sys, time
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from tvsim_msgs.msg import ActuatorState
    rclpy.init()
    node = rclpy.create_node("burst_publisher")
    pub = node.create_publisher(ActuatorState, sys.argv[1], QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    t0 = time.monotonic()
    while pub.get_subscription_count() < 1 and time.monotonic() - t0 < 30:
        time.sleep(0.01)
    time.sleep(0.3)
    msg = ActuatorState()
    for i in range(int(sys.argv[2])):  # bursts of 5 messages, 1 ms apart
        msg.seq = i
        pub.publish(msg)
        if i % 5 == 4:
            time.sleep(0.001)
    time.sleep(1.0)
""")

_SUBSCRIBER = textwrap.dedent("""
    import json, subprocess, sys, time
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from tvsim_msgs.msg import ActuatorState
    from tvsim.bus.ros import own_executor
    topic, n, publisher = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    rclpy.init()
    node = rclpy.create_node("busy_subscriber")
    seqs = []
    node.create_subscription(ActuatorState, topic, lambda data: seqs.append(1),
                             QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE), raw=True)
    ex = own_executor(node)
    pub = subprocess.Popen([sys.executable, "-c", publisher, topic, str(n)])
    k, t_end = 0, time.monotonic() + 60
    while pub.poll() is None and time.monotonic() < t_end:
        ex.spin_once(timeout_sec=0.01)
        k += 1
        if k % 5 == 0:
            time.sleep(0.05)  # busy elsewhere: not spinning
    for _ in range(20):
        ex.spin_once(timeout_sec=0.01)
    print(json.dumps({"callbacks": len(seqs), "stranded": ex.stranded, "publisher_rc": pub.wait(10)}))
""")


def test_a_busy_subscriber_gets_every_message_of_a_burst():
    topic = f"/exec_{os.getpid()}/burst"
    proc = subprocess.run([sys.executable, "-c", _SUBSCRIBER, topic, str(N), _PUBLISHER], capture_output=True, text=True,
                          timeout=120, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-2000:]
    res = json.loads(proc.stdout.strip().splitlines()[-1])
    assert res["publisher_rc"] == 0
    assert res["callbacks"] == N, res
