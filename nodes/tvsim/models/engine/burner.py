"""Main burner (station 3 -> 4): energy balance with combustion efficiency, pressure loss.

Enthalpies are absolute, so W4 h4 = W3 h3 + Wf (h_fuel - (1 - eff) LHV): the unburnt part
of the heating value is simply not released.
"""

from __future__ import annotations

from tvsim.models.engine.flowstation import FlowStation
from tvsim.models.gas import GAS

__all__ = ["burn_fuel", "fuel_for_exit_temperature"]


def burn_fuel(fs: FlowStation, wf: float, eff: float, dpqp: float) -> FlowStation:
    """Exit station after burning ``wf`` [kg/s] in stream ``fs``."""
    w = fs.w + wf
    wa = fs.w_air
    far = (w - wa) / wa
    h = (fs.w * fs.h + wf * (GAS.h_fuel_j_kg - (1.0 - eff) * GAS.lhv_j_kg)) / w
    tt = GAS.t_from_h(h, far, fs.tt + wf * eff * GAS.lhv_j_kg / (w * 1250.0))
    return FlowStation(w, tt, fs.pt * (1.0 - dpqp), far, h)


def fuel_for_exit_temperature(fs: FlowStation, tt_out: float, eff: float) -> float:
    """Fuel flow [kg/s] that brings stream ``fs`` to ``tt_out`` (linear in the fuel)."""
    wa = fs.w_air
    far0 = fs.far
    # W_out h(T, far_out) = Wa (Ha(T) + far_out Hd(T)), Ha per kg air and Hd per kg fuel
    # burnt; h(T, 0) = Ha and h(T, 1) = (Ha + Hd)/2 give both.
    h_air = GAS.h(tt_out, 0.0)
    h_dlt = GAS.h(tt_out, 1.0) * 2.0 - h_air
    h_fuel = GAS.h_fuel_j_kg - (1.0 - eff) * GAS.lhv_j_kg
    # wa (h_air + far_out h_dlt) = fs.w fs.h + wf h_fuel, far_out = far0 + wf / wa
    wf = (wa * (h_air + far0 * h_dlt) - fs.w * fs.h) / (h_fuel - h_dlt)
    return max(wf, 0.0)
