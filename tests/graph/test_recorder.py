"""The recorder says it is ready only once its readers have matched the publishers it waits for."""

from __future__ import annotations

import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.ros

_PUBLISHER = r"""
import time, rclpy
from tvsim.bus.ros import qos_profile
from tvsim.bus.topics import load_bus
from tvsim_msgs.msg import FlightCondition
bus = load_bus()
rclpy.init(); n = rclpy.create_node("late_publisher")
n.create_publisher(FlightCondition, "/fcc/flight_condition", qos_profile(bus.qos_of(bus.topic("/fcc/flight_condition"))))
print("publishing", flush=True)
time.sleep(60)
"""


def _lines(proc: subprocess.Popen) -> queue.Queue:
    q: queue.Queue = queue.Queue()
    threading.Thread(target=lambda: [q.put(line.strip()) for line in proc.stdout], daemon=True).start()
    return q


def _wait_line(q: queue.Queue, text: str, timeout: float) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            if q.get(timeout=max(end - time.monotonic(), 0.01)) == text:
                return True
        except queue.Empty:
            pass
    return False


def test_recorder_ready_waits_for_its_readers_to_match(tmp_path, ros_env):
    env = ros_env()
    rec = subprocess.Popen([sys.executable, "-m", "tvsim", "record", "--out", str(tmp_path / "bag"), "--clock", "realtime",
                            "--wait-for", "/fcc/flight_condition"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, cwd=ROOT, env=env)
    pub = None
    try:
        out = _lines(rec)
        assert not _wait_line(out, "recorder ready", 8.0), "ready with no publisher of the topic it waits for"
        pub = subprocess.Popen([sys.executable, "-c", _PUBLISHER], stdout=subprocess.PIPE, text=True, cwd=ROOT, env=env)
        assert pub.stdout.readline().strip() == "publishing"
        assert _wait_line(out, "recorder ready", 30.0), "not ready after its publisher appeared"
    finally:
        for p in (pub, rec):
            if p is not None and p.poll() is None:
                p.send_signal(signal.SIGINT)
                try:
                    p.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    p.kill()
