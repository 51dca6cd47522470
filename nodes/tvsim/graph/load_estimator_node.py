"""load_estimator: flap loads, actuator forces, C_thR and the effective vector angle."""

from __future__ import annotations

from tvsim.graph._setup import stepper_for
from tvsim.graph.base import BusNode, run_node

__all__ = ["LoadEstimatorNode", "main"]


class LoadEstimatorNode(BusNode):
    """Reads the engine state, nozzle state and flight condition; publishes /nozzle/loads."""

    def __init__(self) -> None:
        super().__init__("load_estimator")

    def setup(self) -> None:
        self.stepper, ini, _ = stepper_for("load_estimator", self.scenario_name, self.controller_mode, self.extra_faults)
        self.wire(ini.outputs)

    def compute(self, tick: int, t_s: float) -> dict:
        return {"loads": self.stepper.step(self.latest["engine"], self.latest["nozzle_state"], self.latest["flight"])}


def main(args=None) -> int:
    return run_node(LoadEstimatorNode, args)
