#!/usr/bin/env python3
"""An external actuator controller, as a rig team would bring one: it uses only rclpy and the
tvsim_msgs interface package (nothing from the tvsim Python package), and follows docs/ICD.md.

It subscribes to /nozzle/actuator_command and /nozzle/loads and publishes /nozzle/actuator_state at 200 Hz
(reliable, volatile, keep-last 10, deadline 100 ms, automatic liveliness with a 1 s lease: the
ICD's `control` profile), /tvsim/health at 10 Hz (the `health` profile) and /tvsim/faults on
events. As the ICD asks of every consumer, it rejects NaN and out-of-range commands (counted in
NodeHealth.rejected_inputs, reported once as a FaultEvent), holds the last valid command, and
reports a command stale after the control deadline (100 ms) and its recovery.
Its "hardware" is a first-order position loop (time constant TAU_S) per channel, the rig's
stand-in for a real servo. Run it on the graph's domain, then start the graph without ours:

    ./tvsim exec python examples/external_actuator.py &
    ./tvsim run cruise_vector_20 --clock realtime --external actuators

    ./tvsim rehearse actuators --external   # the interface rehearsal against the ICD

Options: --rate HZ (default 200), --reliability reliable|best_effort (to rehearse a wrong QoS).
"""

from __future__ import annotations

import argparse
import math
import time

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy
from tvsim_msgs.msg import ActuatorChannel, ActuatorCommand, ActuatorLoads, ActuatorState, FaultEvent, NodeHealth

TAU_S = 0.03  # first-order position lag of the stand-in servo [s]


STALE_S = 0.1  # the control profile's deadline: a command older than this is stale [s]
STROKE_RANGE_M = (-0.3, 0.3)  # the ICD's valid range of the stroke commands [m]


def _stamp(msg, seq: int) -> None:
    ns = time.time_ns()
    msg.header.stamp.sec, msg.header.stamp.nanosec = ns // 1_000_000_000, ns % 1_000_000_000
    msg.seq = seq


class _Inputs:
    """The command input as the ICD wants it handled: validated, held, watched for staleness, reported."""

    def __init__(self, faults_pub) -> None:
        self.faults_pub = faults_pub
        self.target: list[float] | None = None
        self.last_rx = None
        self.rejected = 0
        self.reported: set[str] = set()
        self.stale = False
        self.seq = 0

    def report(self, kind: str, detail: str, severity: int = 1) -> None:
        ev = FaultEvent(source="actuators", kind=kind, severity=severity, detail=detail)
        _stamp(ev, self.seq)
        self.seq += 1
        self.faults_pub.publish(ev)

    def on_command(self, c) -> None:
        target = [c.a8_upper_m, c.a8_lower_m, c.a9_upper_m, c.a9_lower_m]
        kind = None
        if not all(math.isfinite(x) for x in target):
            kind = "nan_input"
        elif not all(STROKE_RANGE_M[0] <= x <= STROKE_RANGE_M[1] for x in target):
            kind = "range_input"
        if kind is not None:  # rejected: counted, reported once per episode, the last valid command held
            self.rejected += 1
            if kind not in self.reported:
                self.reported.add(kind)
                self.report(kind, f"/nozzle/actuator_command: {kind.split('_')[0]} value rejected, holding the last valid command")
            return
        self.target, self.last_rx = target, time.monotonic()

    def watch(self) -> None:
        if self.last_rx is None:
            return
        age = time.monotonic() - self.last_rx
        if age > STALE_S and not self.stale:
            self.stale = True
            self.report("stale_input", f"/nozzle/actuator_command: no valid sample for {age * 1e3:.0f} ms; holding position")
        elif age <= STALE_S and self.stale:
            self.stale = False
            self.reported.clear()
            self.report("input_recovered", "/nozzle/actuator_command: valid samples again", 0)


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
    events_qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                            liveliness=LivelinessPolicy.AUTOMATIC)
    state_pub = node.create_publisher(ActuatorState, "/nozzle/actuator_state", qos)
    health_pub = node.create_publisher(NodeHealth, "/tvsim/health", health_qos)
    inputs = _Inputs(node.create_publisher(FaultEvent, "/tvsim/faults", events_qos))
    loads = [None]
    node.create_subscription(ActuatorCommand, "/nozzle/actuator_command", inputs.on_command, qos)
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
            inputs.watch()
            target = inputs.target
            if target is not None:
                pos = [p + (x - p) * (1.0 - math.exp(-period / TAU_S)) for p, x in zip(pos, target)]
                out = ActuatorState()
                _stamp(out, seq)
                seq += 1
                for i in range(4):
                    ld = loads[0]
                    f = float((ld.f_a8_upper_n, ld.f_a8_lower_n, ld.f_a9_upper_n, ld.f_a9_lower_n)[i]) if ld is not None else 0.0
                    out.channels.append(ActuatorChannel(channel=i, position_m=pos[i], sensor_m=pos[i], command_m=target[i],
                                                        load_force_n=f, status=3 if inputs.stale else 0))
                state_pub.publish(out)
            if time.monotonic() >= next_health:
                h = NodeHealth(node_name="actuators", step_count=n, rejected_inputs=inputs.rejected,
                               state=NodeHealth.STATE_DEGRADED if inputs.stale else NodeHealth.STATE_RUNNING)
                _stamp(h, hseq)
                hseq += 1
                health_pub.publish(h)
                next_health += 0.1
            n += 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
