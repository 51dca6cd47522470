"""Afterburner (64 -> 7): unlit (loss only) or lit to an exit temperature or a fuel flow."""

from __future__ import annotations

from tvsim.models.engine.burner import burn_fuel, fuel_for_exit_temperature
from tvsim.models.engine.flowstation import FlowStation
from tvsim.models.gas import GAS

__all__ = ["afterburner"]


def afterburner(
    fs: FlowStation,
    eff: float,
    dpqp_unlit: float,
    dpqp_lit: float,
    t7_k: float | None = None,
    wf_ab: float | None = None,
) -> tuple[FlowStation, float]:
    """(exit station 7, afterburner fuel flow [kg/s]).

    Lit when ``t7_k`` is above the inlet temperature or ``wf_ab`` > 0; the fuel cannot
    exceed what the remaining oxygen burns (overall far capped at stoichiometric).
    """
    wf = 0.0
    if wf_ab is not None and wf_ab > 0.0:
        wf = wf_ab
    elif t7_k is not None and t7_k > fs.tt + 1.0:
        wf = fuel_for_exit_temperature(fs, t7_k, eff)
    wf = min(wf, max(GAS.far_stoich * fs.w_air - (fs.w - fs.w_air), 0.0))
    if wf <= 0.0:
        return fs.with_pt(fs.pt * (1.0 - dpqp_unlit)), 0.0
    return burn_fuel(fs, wf, eff, dpqp_lit), wf
