"""Main burner (station 3 -> 4): energy balance with combustion efficiency, pressure loss.

Enthalpies are absolute, so W4 h4 = W3 h3 + Wf (h_fuel - (1 - eff) LHV): the unburnt part
of the heating value is simply not released. The fuel's LHV is the engine file's (``fuel:``) and
its enthalpy h_fuel = LHV + h_products(298.15 K) (tvsim.models.gas.thermo). Compiled (numba).
"""

from __future__ import annotations

from numba import njit

from tvsim.models.engine.flowstation import FlowStation, air_flow
from tvsim.models.gas.thermo import H_PRODUCTS_J_KG, k_h, k_t_from_h

__all__ = ["burn_fuel", "fuel_for_exit_temperature"]


@njit(cache=True)
def burn_fuel(fs: FlowStation, wf: float, eff: float, dpqp: float, lhv: float) -> FlowStation:
    """Exit station after burning ``wf`` [kg/s] of a fuel of heating value ``lhv`` [J/kg] in stream ``fs``.

    Parameters
    ----------
    fs : FlowStation
        The air entering the burner.
    wf : float
        Fuel flow [kg/s].
    eff : float
        Combustion efficiency [-].
    dpqp : float
        Total-pressure loss as a fraction of the inlet total pressure [-].
    lhv : float
        Lower heating value of the fuel [J/kg].

    Returns
    -------
    FlowStation
        The burner exit stream.
    """
    w = fs.w + wf
    wa = air_flow(fs)
    far = (w - wa) / wa
    h = (fs.w * fs.h + wf * (lhv + H_PRODUCTS_J_KG - (1.0 - eff) * lhv)) / w
    tt = k_t_from_h(h, far, fs.tt + wf * eff * lhv / (w * 1250.0))
    return FlowStation(w, tt, fs.pt * (1.0 - dpqp), far, h)


@njit(cache=True)
def fuel_for_exit_temperature(fs: FlowStation, tt_out: float, eff: float, lhv: float) -> float:
    """Fuel flow [kg/s] of heating value ``lhv`` [J/kg] that brings stream ``fs`` to ``tt_out`` (linear in the fuel).

    Parameters
    ----------
    fs : FlowStation
        The air entering the burner.
    tt_out : float
        Exit total temperature [K].
    eff : float
        Combustion efficiency [-].
    lhv : float
        Lower heating value of the fuel [J/kg].

    Returns
    -------
    float
        Fuel flow [kg/s].
    """
    wa = air_flow(fs)
    far0 = fs.far
    # W_out h(T, far_out) = Wa (Ha(T) + far_out Hd(T)), Ha per kg air and Hd per kg fuel
    # burnt; h(T, 0) = Ha and h(T, 1) = (Ha + Hd)/2 give both.
    h_air = k_h(tt_out, 0.0)
    h_dlt = k_h(tt_out, 1.0) * 2.0 - h_air
    h_fuel = lhv + H_PRODUCTS_J_KG - (1.0 - eff) * lhv
    # wa (h_air + far_out h_dlt) = fs.w fs.h + wf h_fuel, far_out = far0 + wf / wa
    wf = (wa * (h_air + far0 * h_dlt) - fs.w * fs.h) / (h_fuel - h_dlt)
    return max(wf, 0.0)
