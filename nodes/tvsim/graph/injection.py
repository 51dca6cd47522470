"""Fault injection by a node (realtime; docs/FAULTS.md): on the topics it publishes (drop, delay,
freeze, bias, noise, NaN) and on itself (kill, hang), each announced as a FaultEvent from
"injector" at its onset. No ROS here: it publishes and announces through callbacks.
"""

from __future__ import annotations

import os
import time
from typing import Any, Callable

import rclpy
from rclpy.executors import ExternalShutdownException

from tvsim.sim.faults import KILL_EXIT_CODE, NODE_KINDS, FaultSpec, TopicFaults

__all__ = ["FaultInjector"]

Publish = Callable[[str, Any, int], None]  # (wire key, object, stamp [ns])
Announce = Callable[[FaultSpec, int], None]  # (fault, severity)


class FaultInjector:
    """The faults one node applies.

    Parameters
    ----------
    node_name : str
        The node (its node faults, and the seed of its noise).
    faults : tuple of FaultSpec
        The scenario's and the command line's faults.
    outputs : dict
        Wire key -> topic of the node's outputs (the topics its topic faults act on).
    seed : int
        Seed of the noise faults.
    realtime : bool
        Topic faults act only on a realtime clock (lockstep publishes everything unchanged).
    publish, announce : callable
        Send one output; announce a fault at its onset (severity 1) or a node fault (2).
    """

    def __init__(self, node_name: str, faults: tuple[FaultSpec, ...], outputs: dict[str, str], seed: int,
                 realtime: bool, publish: Publish, announce: Announce) -> None:
        self.outputs = outputs
        self.topic_faults = TopicFaults(faults, set(outputs.values()), seed)
        self.node_faults = [f for f in faults if f.kind in NODE_KINDS and f.target == node_name]
        self.applied = list(self.topic_faults.specs)  # announced at their onset (a node adds those of its model)
        self.realtime = realtime
        self._publish, self._announce = publish, announce
        self._announced: set[int] = set()
        self._delayed: list[tuple[float, str, Any, int]] = []  # (release monotonic, key, obj, stamp)
        self._frozen_stamp: dict[str, int] = {}

    def announce_onsets(self, t_s: float) -> None:
        """Announce each applied fault once, at its onset."""
        for i, f in enumerate(self.applied):
            if i not in self._announced and f.active(t_s):
                self._announced.add(i)
                self._announce(f, 1)

    def act_on_node(self, t_s: float, first_t_s: float, before_exit: Callable[[], Any]) -> None:
        """Kill or hang this process at a node fault's onset, if it was running before it (not after a
        restart: ``first_t_s`` is the time of its first step); ``before_exit`` flushes what was sent."""
        for f in self.node_faults:
            if f.active(t_s) and first_t_s <= f.at_s:
                self._announce(f, 2)
                before_exit()
                if f.kind == "kill":
                    os._exit(KILL_EXIT_CODE)
                while rclpy.ok():  # hang: no steps, no heartbeats, no spinning, until a signal shuts the context
                    time.sleep(0.1)
                raise ExternalShutdownException()

    def send(self, key: str, obj: Any, stamp_ns: int, t_s: float) -> bool:
        """Publish one output through the topic faults. Returns False if the fault dropped it (the caller
        skips its sequence number, so the gap shows)."""
        tf = self.topic_faults
        if not tf.specs or not self.realtime:
            self._publish(key, obj, stamp_ns)
            return True
        out, delay_s, stale = tf.apply(self.outputs[key], obj, t_s)
        if out is None:
            return False
        if stale:
            stamp_ns = self._frozen_stamp.setdefault(key, stamp_ns)
        else:
            self._frozen_stamp.pop(key, None)
        if delay_s > 0.0:
            self._delayed.append((time.monotonic() + delay_s, key, out, stamp_ns))
        else:
            self._publish(key, out, stamp_ns)
        return True

    @property
    def next_release(self) -> float | None:
        """Monotonic time the next delayed sample is due, or None."""
        return self._delayed[0][0] if self._delayed else None

    def release_delayed(self) -> None:
        """Publish the delayed samples that are due."""
        now = time.monotonic()
        while self._delayed and self._delayed[0][0] <= now:
            _, key, obj, stamp = self._delayed.pop(0)
            self._publish(key, obj, stamp)
