"""Duct: a total-pressure loss dP/P, adiabatic."""

from __future__ import annotations

from tvsim.models.engine.flowstation import FlowStation

__all__ = ["duct"]


def duct(fs: FlowStation, dpqp: float) -> FlowStation:
    """The stream after a loss of ``dpqp`` of its total pressure."""
    return fs.with_pt(fs.pt * (1.0 - dpqp))
