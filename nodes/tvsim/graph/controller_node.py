"""controller: the FADEC (fuel and nozzle demands with limit protection)."""

from __future__ import annotations

from tvsim.graph._setup import stepper_for
from tvsim.graph.base import BusNode, run_node

__all__ = ["ControllerNode", "main"]


class ControllerNode(BusNode):
    """Reads the engine state and the flight condition; publishes the FADEC and nozzle commands."""

    def __init__(self) -> None:
        super().__init__("controller")

    def setup(self) -> None:
        self.stepper, ini, _ = stepper_for("controller", self.scenario_name, self.controller_mode, self.extra_faults)
        self.prev_cmd = ini.outputs.nozzle_cmd
        self.wire(ini.outputs)

    def compute(self, tick: int, t_s: float) -> dict:
        fadec, cmd = self.stepper.step(t_s, self.latest["engine"], self.latest["flight"], self.prev_cmd, frozenset(self.safe))
        self.prev_cmd = cmd
        # published in this order: the nozzle command first, the kinematics steps 2 ms into the frame
        # (config/bus.yaml phase_ms), the engine that reads the fuel command 6 ms
        return {"nozzle_cmd": cmd, "fadec": fadec}

    def name_of_safe_action(self, key: str) -> str:
        if key == "flight":
            return "safe mode: vector demand to neutral at the rate limit, PLA held"
        return "safe mode: fuel and A8 held at the last command, vector to neutral at the rate limit"


def main(args=None) -> int:
    return run_node(ControllerNode, args)
