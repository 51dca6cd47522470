"""actuators: the four electro-hydraulic servo channels (or one, for a single-actuator rig)."""

from __future__ import annotations

from tvsim.graph._setup import stepper_for
from tvsim.graph.base import BusNode, run_node
from tvsim.models.hydraulics.bank import STATUS
from tvsim.sim.faults import ACTUATOR_KINDS

__all__ = ["ActuatorsNode", "main"]


class ActuatorsNode(BusNode):
    """Reads stroke commands and loads; publishes the actuator state."""

    def __init__(self) -> None:
        super().__init__("actuators")

    def setup(self) -> None:
        self.stepper, ini, _ = stepper_for("actuators", self.scenario_name, self.controller_mode, self.extra_faults)
        self._faulted: set[str] = set()
        self.applied_faults += [f for f in self.faults if f.kind in ACTUATOR_KINDS]  # act inside the hydraulics model
        self.wire(ini.outputs)

    def compute(self, tick: int, t_s: float) -> dict:
        out = self.stepper.step(t_s, self.latest["strokes"], self.latest["loads"])
        for ch, (name, status) in enumerate(zip(self.stepper.bank.names, out.status)):
            if status == STATUS["fault"] and name not in self._faulted:  # the channel's built-in test
                self._faulted.add(name)
                self.fault("actuator_fault", f"{name}: channel reports FAULT (status {status}) at t = {t_s:.3f} s", 2)
            elif status != STATUS["fault"]:
                self._faulted.discard(name)
        return {"actuators": out}


def main(args=None) -> int:
    return run_node(ActuatorsNode, args)
