"""actuators: the four electro-hydraulic servo channels (or one, for a single-actuator rig)."""

from __future__ import annotations

from tvsim.graph._setup import stepper_for
from tvsim.graph.base import BusNode, run_node

__all__ = ["ActuatorsNode", "main"]


class ActuatorsNode(BusNode):
    """Reads stroke commands and loads; publishes the actuator state."""

    inputs = {"strokes": "/nozzle/actuator_command", "loads": "/nozzle/loads"}
    outputs = {"actuators": "/nozzle/actuator_state"}

    def __init__(self) -> None:
        super().__init__("actuators")
        self.stepper, ini, _ = stepper_for("actuators", self.scenario_name, self.controller_mode)
        self.wire({"strokes": ini.strokes, "loads": ini.loads})

    def compute(self, tick: int, t_s: float) -> dict:
        return {"actuators": self.stepper.step(t_s, self.latest["strokes"], self.latest["loads"])}


def main(args=None) -> int:
    return run_node(ActuatorsNode, args)
