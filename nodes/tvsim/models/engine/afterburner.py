"""Afterburner (64 -> 7): unlit (loss only) or lit to an exit temperature or a fuel flow (compiled)."""

from __future__ import annotations

import math

from numba import njit

from tvsim.models.engine.burner import burn_fuel, fuel_for_exit_temperature
from tvsim.models.engine.flowstation import FlowStation, air_flow, at_pt
from tvsim.models.gas.thermo import FAR_STOICH

__all__ = ["afterburner"]


@njit(cache=True)
def afterburner(fs: FlowStation, eff: float, dpqp_unlit: float, dpqp_lit: float, t7_k: float,
                wf_ab: float, lhv: float) -> tuple[FlowStation, float]:
    """(exit station 7, afterburner fuel flow [kg/s]).

    Lit when ``t7_k`` is above the inlet temperature or ``wf_ab`` > 0 (NaN: not given; the fuel
    flow wins when both are; ``lhv`` the fuel's heating value [J/kg]); the fuel cannot exceed what the remaining oxygen burns (overall
    far capped at stoichiometric).

    Parameters
    ----------
    fs : FlowStation
        The mixed stream entering the afterburner (station 64).
    eff : float
        Combustion efficiency [-].
    dpqp_unlit : float
        Total-pressure loss, unlit [-].
    dpqp_lit : float
        Total-pressure loss, lit [-].
    t7_k : float
        Exit total temperature asked for [K] (NaN: not given).
    wf_ab : float
        Afterburner fuel flow asked for [kg/s] (NaN: not given).
    lhv : float
        Lower heating value of the fuel [J/kg].

    Returns
    -------
    tuple
        (exit station 7, afterburner fuel flow [kg/s]).
    """
    wf = 0.0
    if not math.isnan(wf_ab) and wf_ab > 0.0:
        wf = wf_ab
    elif not math.isnan(t7_k) and t7_k > fs.tt + 1.0:
        wf = fuel_for_exit_temperature(fs, t7_k, eff, lhv)
    wa = air_flow(fs)
    wf = min(wf, max(FAR_STOICH * wa - (fs.w - wa), 0.0))
    if wf <= 0.0:
        return at_pt(fs, fs.pt * (1.0 - dpqp_unlit)), 0.0
    return burn_fuel(fs, wf, eff, dpqp_lit, lhv), wf
