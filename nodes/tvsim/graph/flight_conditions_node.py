"""flight_conditions: the scenario source (flight condition, PLA, vector demand)."""

from __future__ import annotations

from tvsim.graph._setup import stepper_for
from tvsim.graph.base import BusNode, run_node

__all__ = ["FlightConditionsNode", "main"]


class FlightConditionsNode(BusNode):
    """Publishes /fcc/flight_condition from the scenario's profiles."""

    inputs: dict[str, str] = {}

    def __init__(self) -> None:
        super().__init__("flight_conditions")

    def setup(self) -> None:
        self.stepper, ini, _ = stepper_for("flight_conditions", self.scenario_name, self.controller_mode, self.extra_faults)
        self.wire(ini.outputs)

    def compute(self, tick: int, t_s: float) -> dict:
        return {"flight": self.stepper.step(t_s)}


def main(args=None) -> int:
    return run_node(FlightConditionsNode, args)
