"""engine: the transient turbofan fed by the FADEC and the nozzle's real geometry."""

from __future__ import annotations

from tvsim.graph._setup import stepper_for
from tvsim.graph.base import BusNode, run_node

__all__ = ["EngineNode", "main"]


class EngineNode(BusNode):
    """Reads the FADEC command, nozzle state and loads; publishes /engine/state."""

    def __init__(self) -> None:
        super().__init__("engine")

    def setup(self) -> None:
        self.stepper, ini, _ = stepper_for("engine", self.scenario_name, self.controller_mode, self.extra_faults)
        self.wire(ini.outputs)

    def compute(self, tick: int, t_s: float) -> dict:
        return {"engine": self.stepper.step(self.latest["fadec"], self.latest["nozzle_state"], self.latest["loads"])}


def main(args=None) -> int:
    return run_node(EngineNode, args)
