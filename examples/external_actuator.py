#!/usr/bin/env python3
"""An external actuator controller, as a rig team would bring one: it uses only rclpy and the
tvsim_msgs interface package (nothing from the tvsim Python package), and follows docs/ICD.md.

It subscribes to /nozzle/actuator_command and /nozzle/loads and publishes /nozzle/actuator_state at 200 Hz
(reliable, volatile, keep-last 10, deadline 100 ms, automatic liveliness with a 1 s lease: the
ICD's `control` profile) and /tvsim/health at 10 Hz (the `health` profile).
Its "hardware" is a first-order position loop (time constant TAU_S) per channel, the rig's
stand-in for a real servo. Run it on the graph's domain, then start the graph without ours:

    ./tvsim exec python examples/external_actuator.py &
    ./tvsim run cruise_vector_20 --clock realtime --external actuators

Options: --rate HZ (default 200), --reliability reliable|best_effort (to rehearse a wrong QoS).
"""

from __future__ import annotations

import argparse
import math
import time

import rclpy
from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy
from tvsim_msgs.msg import ActuatorChannel, ActuatorCommand, ActuatorLoads, ActuatorState, NodeHealth

TAU_S = 0.03  # first-order position lag of the stand-in servo [s]


def _stamp(msg, seq: int) -> None:
    ns = time.time_ns()
    msg.header.stamp.sec, msg.header.stamp.nanosec = ns // 1_000_000_000, ns % 1_000_000_000
    msg.seq = seq


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rate", type=float, default=200.0, help="publication rate of /nozzle/actuator_state [Hz]")
    ap.add_argument("--reliability", choices=("reliable", "best_effort"), default="reliable")
    ap.add_argument("--duration", type=float, default=0.0, help="stop after this many seconds (0: until Ctrl-C)")
    args = ap.parse_args()
    rclpy.init()
    node = rclpy.create_node("actuators")  # the ICD's node name, so the supervisor watches its heartbeat
    rel = ReliabilityPolicy.RELIABLE if args.reliability == "reliable" else ReliabilityPolicy.BEST_EFFORT
    # the ICD's profiles: a finite offered deadline and lease are part of the contract (a subscriber that
    # requests a 100 ms deadline does not match a writer offering none)
    qos = QoSProfile(depth=10, reliability=rel, durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST,
                     deadline=Duration(seconds=0.1), liveliness=LivelinessPolicy.AUTOMATIC,
                     liveliness_lease_duration=Duration(seconds=1.0))
    health_qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                            deadline=Duration(seconds=0.5), liveliness=LivelinessPolicy.AUTOMATIC,
                            liveliness_lease_duration=Duration(seconds=2.0))
    state_pub = node.create_publisher(ActuatorState, "/nozzle/actuator_state", qos)
    health_pub = node.create_publisher(NodeHealth, "/tvsim/health", health_qos)
    cmd = [None]
    loads = [None]
    node.create_subscription(ActuatorCommand, "/nozzle/actuator_command", lambda m: cmd.__setitem__(0, m), qos)
    # the ICD lists the actuators among the readers of the loads (a rig's load simulator would use them)
    node.create_subscription(ActuatorLoads, "/nozzle/loads", lambda m: loads.__setitem__(0, m), qos)
    pos = [0.0, 0.0, 0.0, 0.0]
    period = 1.0 / args.rate
    t0 = time.monotonic()
    n = seq = hseq = 0
    next_health = t0
    try:
        while rclpy.ok() and (args.duration <= 0 or time.monotonic() - t0 < args.duration):
            deadline = t0 + n * period
            while time.monotonic() < deadline:
                rclpy.spin_once(node, timeout_sec=max(deadline - time.monotonic(), 0.0))
            c = cmd[0]
            if c is not None:
                target = [c.a8_upper_m, c.a8_lower_m, c.a9_upper_m, c.a9_lower_m]
                if all(math.isfinite(x) for x in target):
                    pos = [p + (x - p) * (1.0 - math.exp(-period / TAU_S)) for p, x in zip(pos, target)]
                out = ActuatorState()
                _stamp(out, seq)
                seq += 1
                for i in range(4):
                    ld = loads[0]
                    f = float((ld.f_a8_upper_n, ld.f_a8_lower_n, ld.f_a9_upper_n, ld.f_a9_lower_n)[i]) if ld is not None else 0.0
                    out.channels.append(ActuatorChannel(channel=i, position_m=pos[i], sensor_m=pos[i], command_m=target[i],
                                                        load_force_n=f))
                state_pub.publish(out)
            if time.monotonic() >= next_health:
                h = NodeHealth(node_name="actuators", step_count=n, state=NodeHealth.STATE_RUNNING)
                _stamp(h, hseq)
                hseq += 1
                health_pub.publish(h)
                next_health += 0.1
            n += 1
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
