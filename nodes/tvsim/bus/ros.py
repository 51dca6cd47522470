"""rclpy glue for the bus: message classes and QoS profiles from the topic table.

This module imports rclpy; the rest of :mod:`tvsim.bus` does not.
"""

from __future__ import annotations

import importlib
from typing import Any

from rclpy.duration import Duration
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
)

from tvsim.bus.topics import QosSpec
from tvsim.errors import BusError

__all__ = ["message_class", "qos_profile", "qos_problems"]

_RELIABILITY = {"reliable": ReliabilityPolicy.RELIABLE, "best_effort": ReliabilityPolicy.BEST_EFFORT}
_DURABILITY = {"volatile": DurabilityPolicy.VOLATILE, "transient_local": DurabilityPolicy.TRANSIENT_LOCAL}
_HISTORY = {"keep_last": HistoryPolicy.KEEP_LAST, "keep_all": HistoryPolicy.KEEP_ALL}
_LIVELINESS = {"automatic": LivelinessPolicy.AUTOMATIC, "manual_by_topic": LivelinessPolicy.MANUAL_BY_TOPIC}


def message_class(type_name: str) -> Any:
    """The generated Python class of ``pkg/msg/Name`` (or ``pkg/Name``).

    Raises
    ------
    BusError
        When the package is not built or has no such message.
    """
    parts = type_name.split("/")
    pkg, name = parts[0], parts[-1]
    try:
        return getattr(importlib.import_module(f"{pkg}.msg"), name)
    except (ImportError, AttributeError) as exc:
        raise BusError(f"message type {type_name!r} cannot be imported ({exc}); run ./tvsim doctor") from None


def _duration(ms: float | None) -> Duration:
    if ms is None:
        return Duration()  # zero = infinite / unset for deadline, lifespan and lease
    return Duration(nanoseconds=int(round(ms * 1e6)))


def qos_profile(q: QosSpec) -> QoSProfile:
    """The rclpy profile of a validated :class:`QosSpec`."""
    return QoSProfile(
        reliability=_RELIABILITY[q.reliability],
        durability=_DURABILITY[q.durability],
        history=_HISTORY[q.history],
        depth=q.depth,
        deadline=_duration(q.deadline_ms),
        lifespan=_duration(q.lifespan_ms),
        liveliness=_LIVELINESS[q.liveliness],
        liveliness_lease_duration=_duration(q.liveliness_lease_ms),
    )


def own_executor(node: Any) -> Any:
    """An executor of the node's own, with the node added for good; loops call its ``spin_once``.

    rclpy's EventsExecutor (``rclpy.experimental``, Jazzy) where it exists, else a
    SingleThreadedExecutor. The default executor rebuilds its wait set in Python on every
    ``spin_once`` (a third of a lockstep node's CPU here, ./tvsim bench); the events executor
    takes ready entities from the middleware's callbacks. Measured on the lockstep graph
    (cruise_vector_20, same machine, same run): 0.75-0.89x real time -> 1.41-1.47x.
    (``rclpy.spin_once(node)`` with the global executor also added and removed the node on
    every call, rebuilding everything each time.) (In the Jazzy EventsExecutor a raw subscription whose callback takes the MessageInfo fails
    with "SystemError: null argument to internal routine"; a callback of the data alone works.)
    """
    try:
        from rclpy.experimental import EventsExecutor as _Executor
    except ImportError:  # an rclpy without it
        from rclpy.executors import SingleThreadedExecutor as _Executor
    ex = _Executor()
    ex.add_node(node)
    return ex


def qos_problems(offered: QoSProfile, spec: QosSpec) -> list[str]:
    """Why an offered QoS does not serve subscribers requesting the table's profile (DDS request/offer rules)."""
    out = []
    if spec.reliability == "reliable" and offered.reliability != ReliabilityPolicy.RELIABLE:
        out.append("reliability best_effort offered, reliable required")
    if spec.durability == "transient_local" and offered.durability != DurabilityPolicy.TRANSIENT_LOCAL:
        out.append("durability volatile offered, transient_local required")
    if spec.deadline_ms is not None:
        got = offered.deadline.nanoseconds * 1e-6
        if got <= 0 or got > spec.deadline_ms:
            out.append(f"deadline {'infinite' if got <= 0 else f'{got:g} ms'} offered, at most {spec.deadline_ms:g} ms required")
    if spec.liveliness_lease_ms is not None:
        got = offered.liveliness_lease_duration.nanoseconds * 1e-6
        if got <= 0 or got > spec.liveliness_lease_ms:
            out.append(f"liveliness lease {'infinite' if got <= 0 else f'{got:g} ms'} offered, at most {spec.liveliness_lease_ms:g} ms required")
    return out
