"""Duct: a total-pressure loss dP/P, adiabatic (compiled)."""

from __future__ import annotations

from numba import njit

from tvsim.models.engine.flowstation import FlowStation, at_pt

__all__ = ["duct"]


@njit(cache=True)
def duct(fs: FlowStation, dpqp: float) -> FlowStation:
    """The stream after a loss of ``dpqp`` of its total pressure.

    Parameters
    ----------
    fs : FlowStation
        The inlet stream.
    dpqp : float
        Total-pressure loss as a fraction of the inlet total pressure [-].

    Returns
    -------
    FlowStation
        The stream after the loss.
    """
    return at_pt(fs, fs.pt * (1.0 - dpqp))
