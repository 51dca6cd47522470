"""Turbine (HPT, LPT): expansion by a map pressure ratio at a map efficiency (compiled)."""

from __future__ import annotations

from numba import njit

from tvsim.models.engine.flowstation import FlowStation
from tvsim.models.gas.thermo import k_expand

__all__ = ["expand"]


@njit(cache=True)
def expand(fs: FlowStation, pr: float, eff: float) -> tuple[FlowStation, float]:
    """Exit station and delivered power [W] for expansion ratio ``pr`` = Pt_in/Pt_out.

    Parameters
    ----------
    fs : FlowStation
        The inlet stream.
    pr : float
        Expansion ratio Pt_in/Pt_out [-].
    eff : float
        Isentropic efficiency [-].

    Returns
    -------
    tuple
        (exit stream, delivered power [W]).
    """
    tt, dh = k_expand(fs.tt, pr, eff, fs.far)
    return FlowStation(fs.w, tt, fs.pt / pr, fs.far, fs.h - dh), fs.w * dh
