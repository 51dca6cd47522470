"""recorder: every topic of the bus table, raw (no deserialisation), into a rosbag2 bag.

Log time: in lockstep the message's header stamp (simulation time, as rosbag2 records with
use_sim_time); in realtime the receive wall time (rosbag2's default). Publish time: the
header stamp. The run manifest goes into the MCAP as a metadata record.
"""

from __future__ import annotations

import struct
import time
from pathlib import Path

import rclpy
from rclpy.node import Node

from tvsim.bag.schema import schema_text
from tvsim.bag.writer import BagWriter, TopicInfo, qos_yaml
from tvsim.bus.ros import message_class, qos_profile
from tvsim.bus.topics import load_bus

__all__ = ["RecorderNode", "main", "header_stamp_ns"]

READER_DEPTH = 1000  # reader-side history (depth is not part of QoS compatibility)


def header_stamp_ns(cdr: bytes) -> int:
    """Stamp of the leading std_msgs/Header (or Clock) in CDR bytes: int32 sec, uint32 nanosec."""
    sec, nsec = struct.unpack_from("<iI", cdr, 4)
    return sec * 1_000_000_000 + nsec


class RecorderNode(Node):
    """Subscribes raw to every topic of the table and writes the bag."""

    def __init__(self) -> None:
        super().__init__("recorder")
        self.declare_parameter("out", "")
        self.declare_parameter("clock", "lockstep")
        self.declare_parameter("manifest", "")
        out = Path(self.get_parameter("out").value)
        self.lockstep = self.get_parameter("clock").value == "lockstep"
        bus = load_bus()
        topics = [TopicInfo(t.name, t.type, qos_yaml(bus.qos_of(t)), schema_text(t.type)) for t in bus.topics]
        self.bag = BagWriter(out, topics).start()
        manifest = self.get_parameter("manifest").value
        if manifest:
            import json

            self.bag.add_metadata("tvsim_manifest", json.loads(Path(manifest).read_text()))
        self.received = 0
        for t in bus.topics:
            qos = qos_profile(bus.qos_of(t))
            qos.depth = max(qos.depth, READER_DEPTH)  # a busy moment here must not drop what the writer sent
            self.create_subscription(message_class(t.type), t.name, self._make_cb(t.name), qos, raw=True)
        self.get_logger().info(f"recorder: {len(topics)} topics -> {out}")

    def _make_cb(self, topic: str):
        def on_message(data: bytes, info: dict) -> None:
            stamp = header_stamp_ns(data)
            if self.lockstep:
                self.bag.write(topic, data, stamp, stamp)
            else:  # the middleware's receive and send times (as rosbag2): a busy moment here does not shift them
                self.bag.write(topic, data, info.get("received_timestamp") or time.time_ns(), info.get("source_timestamp") or stamp)
            self.received += 1

        return on_message


def main(args=None) -> int:
    from rclpy.executors import ExternalShutdownException

    rclpy.init(args=args)
    node = None
    try:
        node = RecorderNode()
        print("recorder ready", flush=True)
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.bag.finish()
            print(f"recorder wrote {node.received} messages", flush=True)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
