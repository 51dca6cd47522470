"""recorder: every topic of the bus table, raw (no deserialisation), into a rosbag2 bag.

It also feeds the live Rerun stream when asked (``rerun_out``, ``rerun_serve``), so a live
view adds no subscriber to the bus; with ``out`` empty it writes no bag (``--no-record``).

Log time: in lockstep the message's header stamp (simulation time, as rosbag2 records with
use_sim_time); in realtime the DDS reception timestamp of the sample (``received_timestamp``, set
by the middleware's receive thread: rosbag2's default). Publish time: the header stamp. The run
manifest goes into the MCAP as a metadata record.

No executor: every ``POLL_PERIOD_S`` the recorder takes what waits in each subscription's reader
queue, with its MessageInfo (Jazzy's EventsExecutor cannot hand a raw message with it, and loses
events under bursts: tvsim.bus.ros.Spinner). The readers keep up to ``READER_DEPTH`` samples, so
nothing is lost between polls, and the log time does not depend on when Python got to the
message. That lets the recorder's Python thread run at a lower priority (``nice`` in its
config/bus.yaml entry, realtime only) without moving any time it writes: it yields the CPUs to the
nodes' steps (docs/REALTIME.md).
"""

from __future__ import annotations

import time
from pathlib import Path

import rclpy
from rclpy.node import Node

from tvsim.bag.schema import schema_text
from tvsim.bag.timing import header_stamp_ns
from tvsim.bag.writer import BagWriter, TopicInfo, qos_yaml
from tvsim.bus.ros import message_class, qos_profile
from tvsim.bus.topics import load_bus

__all__ = ["RecorderNode", "main", "header_stamp_ns"]

READER_DEPTH = 1000  # reader-side history (depth is not part of QoS compatibility)
MATCH_TIMEOUT_S = 60.0  # the supervisor's own readiness timeout reports what is missing after that
POLL_PERIOD_S = 0.002  # how often the reader queues are emptied



class RecorderNode(Node):
    """Subscribes raw to every topic of the table and writes the bag."""

    def __init__(self) -> None:
        super().__init__("recorder")
        self.declare_parameter("out", "")
        self.declare_parameter("clock", "lockstep")
        self.declare_parameter("manifest", "")
        self.declare_parameter("rerun_out", "")
        self.declare_parameter("rerun_serve", False)
        self.declare_parameter("wait_for", "")
        out_text = self.get_parameter("out").value
        self.lockstep = self.get_parameter("clock").value == "lockstep"
        bus = load_bus()
        topics = [TopicInfo(t.name, t.type, qos_yaml(bus.qos_of(t)), schema_text(t.type)) for t in bus.topics]
        self.bag = BagWriter(Path(out_text), topics).start() if out_text else None
        self.live = None
        rerun_out, serve = self.get_parameter("rerun_out").value, bool(self.get_parameter("rerun_serve").value)
        if rerun_out or serve:
            from tvsim.viz.live import LiveRerun

            self.live = LiveRerun(rerun_out, serve)
            if self.live.url:
                print(f"rerun live: connect a viewer with  ./tvsim exec rerun --connect {self.live.url}", flush=True)
                print("rerun live: or open the web viewer at http://localhost:9090 (it connects itself)", flush=True)
        manifest = self.get_parameter("manifest").value
        if manifest and self.bag is not None:
            import json

            self.bag.add_metadata("tvsim_manifest", json.loads(Path(manifest).read_text()))
        self.received = 0
        self.wait_for = [x for x in str(self.get_parameter("wait_for").value).split(",") if x]
        self._subs = []
        self._bus = bus
        for t in bus.topics:
            self._subscribe(t)
        self.get_logger().info(f"recorder: {len(topics)} topics -> {out_text or 'no bag'}" + (" + rerun" if self.live else ""))

    def _subscribe(self, t) -> None:
        qos = qos_profile(self._bus.qos_of(t))
        qos.depth = max(qos.depth, READER_DEPTH)  # a busy moment here must not drop what the writer sent
        self._subs.append((t.name, self.create_subscription(message_class(t.type), t.name, _never_called, qos, raw=True)))

    def unmatched(self) -> list[str]:
        """The ``wait_for`` topics whose reader here has not matched a publisher yet.

        A writer can see the recorder's reader before that reader sees the writer (discovery runs
        both ways, apart), and a reliable volatile reader that matches late misses what was sent
        before. So the recorder says "recorder ready" (which the supervisor waits for before the
        run starts) only once each of these readers has matched a publisher."""
        subs = dict(self._subs)
        return [name for name in self.wait_for if name in subs and subs[name].get_publisher_count() < 1]

    def poll(self) -> int:
        """Take and write every waiting message of every topic; how many there were."""
        n = 0
        for topic, sub in self._subs:
            while True:
                with sub.handle:
                    got = sub.handle.take_message(sub.msg_type, True)
                if got is None:
                    break
                data, info = got
                if self.bag is not None:
                    stamp = header_stamp_ns(data)
                    # lockstep: the simulated time of the stamp; realtime: when the middleware received it
                    self.bag.write(topic, data, stamp if self.lockstep else int(info["received_timestamp"]), stamp)
                if self.live is not None:
                    self.live.feed(topic, data)
                n += 1
        self.received += n
        return n


def _never_called(_data: bytes) -> None:
    """The subscriptions' callback: no executor runs them, :meth:`RecorderNode.poll` takes the messages."""


DRAIN_QUIET_S = 0.3  # after the stop signal: record until nothing has arrived for this long
DRAIN_MAX_S = 3.0


def main(args=None) -> int:
    """Record until SIGINT/SIGTERM, then drain what is still in flight, close the bag."""
    import signal

    stop: list[int] = []
    try:
        rclpy.init(args=args, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    except Exception as exc:  # noqa: BLE001 - bad --ros-args: one line, not a traceback
        print(f"recorder error: {type(exc).__name__}: {exc}", flush=True)
        return 2
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, lambda signum, _f: stop.append(signum))
    node = None
    try:
        node = RecorderNode()
        if not node.lockstep:  # after the middleware's threads started: the nice value is this thread's alone
            from tvsim.graph.rt_host import apply_rt_settings

            for line in apply_rt_settings(load_bus().nodes["recorder"], "recorder"):
                print(f"recorder: {line}", flush=True)
        t_match = time.monotonic()
        while not stop and rclpy.ok() and node.unmatched() and time.monotonic() - t_match < MATCH_TIMEOUT_S:
            if not node.poll():
                time.sleep(POLL_PERIOD_S)
        if node.unmatched():
            print(f"recorder: no publisher matched after {MATCH_TIMEOUT_S:g} s on {', '.join(node.unmatched())}", flush=True)
        print("recorder ready", flush=True)
        while not stop and rclpy.ok():
            if not node.poll():
                time.sleep(POLL_PERIOD_S)
        t_end = time.monotonic() + DRAIN_MAX_S
        quiet_since = time.monotonic()
        while rclpy.ok() and time.monotonic() < t_end and time.monotonic() - quiet_since < DRAIN_QUIET_S:
            if node.poll():
                quiet_since = time.monotonic()
            else:
                time.sleep(POLL_PERIOD_S)
    finally:
        if node is not None:
            if node.bag is not None:
                node.bag.finish()
            if node.live is not None:
                node.live.close()
            print(f"recorder wrote {node.received} messages", flush=True)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
