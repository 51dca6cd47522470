"""actuators: the four electro-hydraulic servo channels (or one, for a single-actuator rig)."""

from __future__ import annotations

from tvsim.graph._setup import stepper_for
from tvsim.graph.base import BusNode, run_node
from tvsim.models.hydraulics.bank import STATUS
from tvsim.sim.faults import ACTUATOR_KINDS

__all__ = ["ActuatorsNode", "main"]


class ActuatorsNode(BusNode):
    """Reads stroke commands and loads; publishes the actuator state."""

    inputs = {"strokes": "/nozzle/actuator_command", "loads": "/nozzle/loads"}
    outputs = {"actuators": "/nozzle/actuator_state"}

    def __init__(self) -> None:
        super().__init__("actuators")
        self.stepper, ini, _ = stepper_for("actuators", self.scenario_name, self.controller_mode, self.extra_faults)
        self._faulted: set[str] = set()
        self._announced: set[int] = set()
        self.wire({"strokes": ini.strokes, "loads": ini.loads})

    def compute(self, tick: int, t_s: float) -> dict:
        for i, f in enumerate(self.stepper.sc.faults):  # hydraulic faults act inside the model: announce them
            if f.kind in ACTUATOR_KINDS and f.active(t_s) and i not in self._announced:
                self._announced.add(i)
                self.fault(f"inject_{f.kind}", f"{f.label} (actuators)", 1, source="injector")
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
