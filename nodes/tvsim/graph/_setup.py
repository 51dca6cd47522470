"""Common start of a simulation node: the same trimmed initial state as the runner."""

from __future__ import annotations

from typing import Any

__all__ = ["stepper_for"]


def stepper_for(node_name: str, scenario: str, controller: str | None, faults: tuple = ()) -> tuple[Any, Any, Any]:
    """(stepper of this node, Initial, Runner), built exactly as the in-process runner does."""
    from tvsim.sim_cli import build_runner

    runner = build_runner(scenario, controller, faults)
    ini = runner.initial()
    return runner.steppers(ini)[node_name], ini, runner
