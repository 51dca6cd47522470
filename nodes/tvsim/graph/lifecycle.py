"""The supervisor's side of the nodes' lifecycle (REP 2002 managed nodes): each node it launches
starts unconfigured (``autostart`` false) and is driven through the standard services
``/NODE/change_state`` (configure: build the model, trim, wire, warm up; then activate: step and
publish) and ``/NODE/get_state``, without waiting on the call: :meth:`LifecycleDriver.poll` runs in
the supervisor's loop. An external node is driven too if it offers the services and is not active
yet; one without them is a plain node, watched through its topics.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from tvsim.errors import BusError

__all__ = ["LifecycleDriver", "LifecycleFailed"]


class LifecycleFailed(BusError):
    """A node refused or failed a transition."""


@dataclass
class _Drive:
    name: str
    change: Any
    get: Any
    step: str = "service"  # service -> state -> configure -> activate -> active (or plain: not a lifecycle node)
    future: Any = None
    since: float = field(default_factory=time.monotonic)


class LifecycleDriver:
    """Configures and activates nodes through their lifecycle services.

    Parameters
    ----------
    node : rclpy.node.Node
        The supervisor's node (its executor spins the replies).
    plain_after_s : float
        An external node whose services have not appeared after this long is taken for a plain node.
    retry_s : float
        A request unanswered this long is given up and the node's state asked again (a node that is configuring
        answers after it; a restarted node's old services linger in discovery and never answer).
    """

    def __init__(self, node, plain_after_s: float = 5.0, retry_s: float = 2.0) -> None:
        self.node, self.plain_after_s, self.retry_s = node, plain_after_s, retry_s
        self.drives: dict[str, _Drive] = {}
        self.external: set[str] = set()

    def start(self, name: str, external: bool = False) -> None:
        """Drive ``name`` from whatever state it is in to active (again after a restart)."""
        from lifecycle_msgs.srv import ChangeState, GetState

        old = self.drives.pop(name, None)
        if old is not None:
            self.node.destroy_client(old.change)
            self.node.destroy_client(old.get)
        from tvsim.bus.ros import ros_name

        self.drives[name] = _Drive(name, self.node.create_client(ChangeState, ros_name(f"/{name}/change_state")),
                                   self.node.create_client(GetState, ros_name(f"/{name}/get_state")))
        if external:
            self.external.add(name)

    def active(self, name: str) -> bool:
        """Whether ``name`` is active (or a plain node)."""
        d = self.drives.get(name)
        return d is None or d.step in ("active", "plain")

    def _transition(self, d: _Drive, label: str) -> None:
        from lifecycle_msgs.msg import Transition
        from lifecycle_msgs.srv import ChangeState

        ids = {"configure": Transition.TRANSITION_CONFIGURE, "activate": Transition.TRANSITION_ACTIVATE}
        d.future = d.change.call_async(ChangeState.Request(transition=Transition(id=ids[label])))
        d.step, d.since = label, time.monotonic()

    def _on_state(self, d: _Drive, state_id: int) -> None:
        from lifecycle_msgs.msg import State

        if state_id == State.PRIMARY_STATE_ACTIVE:
            d.step = "active"
        elif state_id == State.PRIMARY_STATE_INACTIVE:
            self._transition(d, "activate")
        elif state_id == State.PRIMARY_STATE_UNCONFIGURED:
            self._transition(d, "configure")
        else:  # finalized or in a transition: ask again
            d.step, d.future = "service", None

    def poll(self) -> None:
        """Advance every drive by what has come back; LifecycleFailed when a node refuses a transition."""
        from lifecycle_msgs.srv import GetState

        for d in self.drives.values():
            if d.step in ("active", "plain"):
                continue
            if d.step == "service":
                if d.get.service_is_ready() and d.change.service_is_ready():
                    d.future, d.step, d.since = d.get.call_async(GetState.Request()), "state", time.monotonic()
                elif d.name in self.external and time.monotonic() - d.since > self.plain_after_s:
                    d.step = "plain"
                continue
            if d.future is None or not d.future.done():
                if time.monotonic() - d.since > self.retry_s:  # no answer (a restarted node's old server, still in
                    d.step, d.since, d.future = "service", time.monotonic(), None  # discovery): ask its state again
                continue
            result = d.future.result()
            if d.step == "state":
                self._on_state(d, result.current_state.id)
            elif not result.success:
                raise LifecycleFailed(f"{d.name}: the {d.step} transition failed (see its output above)")
            elif d.step == "configure":
                self._transition(d, "activate")
            else:
                d.step = "active"
