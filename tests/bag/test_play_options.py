"""``./tvsim play`` with the options of ``ros2 bag play`` (--clock HZ, --delay, --start-paused,
--exclude-topics, --remap), heard by a separate listener process on a domain of its own; and
playback from a cut file, record by record."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tvsim.bag.reader import iter_raw

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.ros
RUN_TIMEOUT_S = 240.0

LISTENER = r"""
import json, signal, sys, time
import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from tvsim_msgs.msg import FlightCondition, LockstepTick
rclpy.init(args=["--ros-args", "--disable-external-lib-logs"])
node = rclpy.create_node("play_listener")
seen = {"/rig/flight": [], "/fcc/flight_condition": [], "/tvsim/tick": [], "/clock": []}
def keep(topic, stamp):
    seen[topic].append((time.time(), stamp))
rel = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
stamp = lambda m: m.header.stamp.sec * 10**9 + m.header.stamp.nanosec
node.create_subscription(FlightCondition, "/rig/flight", lambda m: keep("/rig/flight", stamp(m)), rel)
node.create_subscription(FlightCondition, "/fcc/flight_condition", lambda m: keep("/fcc/flight_condition", 0), rel)
node.create_subscription(LockstepTick, "/tvsim/tick", lambda m: keep("/tvsim/tick", 0), rel)
node.create_subscription(Clock, "/clock", lambda m: keep("/clock", m.clock.sec * 10**9 + m.clock.nanosec),
                         QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT))
stop = []
signal.signal(signal.SIGINT, lambda *a: stop.append(1))
print("listening", flush=True)
while not stop:
    rclpy.spin_once(node, timeout_sec=0.05)
# then what is still queued: the executor serves the first subscription with a sample first, so on a
# loaded machine the /clock samples wait behind the flights (CI once saw only the paused clock)
count, quiet = -1, time.monotonic()
while time.monotonic() - quiet < 0.5:
    if sum(map(len, seen.values())) != count:
        count, quiet = sum(map(len, seen.values())), time.monotonic()
    rclpy.spin_once(node, timeout_sec=0.05)
print(json.dumps(seen), flush=True)
"""


def test_play_options_act_as_ros2_bag_plays(lockstep_bag, ros_env):
    env = ros_env()
    listener = subprocess.Popen([sys.executable, "-c", LISTENER], cwd=ROOT, env=env, stdout=subprocess.PIPE, text=True)
    try:
        assert listener.stdout.readline().strip() == "listening"
        play = subprocess.Popen([sys.executable, "-m", "tvsim", "play", str(lockstep_bag), "--quiet", "--start-paused", "--delay",
                                 "0.3", "--clock", "20", "--exclude-topics", "/tvsim/tick", "--remap",
                                 "/fcc/flight_condition:=/rig/flight", "--rate", "2"], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        line = play.stderr.readline()
        assert line.startswith("paused at 0.000 s"), line  # it says so, with how to resume
        time.sleep(1.5)  # paused: /clock ticks (frozen), no message
        assert play.poll() is None
        resumed = time.time()
        play.send_signal(signal.SIGUSR1)
        out, err = play.communicate(timeout=RUN_TIMEOUT_S)
        assert play.returncode == 0, err
    finally:
        if listener.poll() is None:
            listener.send_signal(signal.SIGINT)
        seen = json.loads(listener.communicate(timeout=60)[0].strip().splitlines()[-1])
    recorded = sum(1 for _ in iter_raw(lockstep_bag, ["/fcc/flight_condition"]))
    assert len(seen["/rig/flight"]) == recorded  # remapped: every message, under the new name
    assert seen["/fcc/flight_condition"] == [] and seen["/tvsim/tick"] == []  # remapped away; excluded
    assert min(t for t, _ in seen["/rig/flight"]) > resumed  # nothing before the resume
    clock = [c for _, c in seen["/clock"]]
    before = [c for t, c in seen["/clock"] if t < resumed]
    assert len(before) >= 5 and len(set(before)) == 1  # ticking while paused, the time frozen
    assert clock == sorted(clock) and clock[-1] > clock[0]  # then the bag's time, rising
    assert len(clock) < sum(1 for _ in iter_raw(lockstep_bag, ["/clock"]))  # ours at 20 Hz, not the bag's 200 Hz /clock
    assert "paused" in out and "/clock" in out and "resumed" in err


def test_a_cut_file_plays_up_to_the_cut(lockstep_bag, tmp_path, ros_env, run_cli):
    src = next(lockstep_bag.glob("*.mcap"))
    cut = tmp_path / "cut"
    cut.mkdir()
    data = src.read_bytes()
    (cut / "cut_0.mcap").write_bytes(data[: len(data) // 2])
    readable = sum(1 for _ in iter_raw(cut))
    proc = run_cli("play", str(cut), "--quiet", "--rate", "10", env=ros_env(), timeout=RUN_TIMEOUT_S)
    assert proc.returncode == 0, proc.stderr
    assert f"played {readable} messages" in proc.stdout
