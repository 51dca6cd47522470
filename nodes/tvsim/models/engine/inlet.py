"""Inlet: free stream to fan face (station 0 -> 2).

Ram recovery: the installed recovery ``ram_recovery`` times, above Mach 1, the
MIL-E-5008B schedule 1 - 0.075 (M - 1)^1.35; then the inlet duct loss.
"""

from __future__ import annotations

import math

from tvsim.models.atmosphere import Ambient
from tvsim.models.engine.flowstation import FlowStation, station
from tvsim.models.gas import GAS

__all__ = ["freestream", "mil_e_5008b", "inlet"]


def mil_e_5008b(mach: float) -> float:
    """MIL-E-5008B total-pressure recovery of a supersonic inlet [-] (1 below Mach 1).

    Parameters
    ----------
    mach : float
        Flight Mach number [-].

    Returns
    -------
    float
        Total-pressure recovery [-].
    """
    return 1.0 if mach <= 1.0 else 1.0 - 0.075 * (mach - 1.0) ** 1.35


def freestream(amb: Ambient, mach: float) -> tuple[float, float, float]:
    """(Tt0 [K], Pt0 [Pa], V0 [m/s]) of the free stream, real gas.

    Parameters
    ----------
    amb : Ambient
        Ambient static temperature and pressure.
    mach : float
        Flight Mach number [-].

    Returns
    -------
    tuple of float
        (Tt0 [K], Pt0 [Pa], V0 [m/s]).
    """
    v0 = mach * math.sqrt(GAS.gamma(amb.t_k) * GAS.r() * amb.t_k)
    tt0 = GAS.t_from_h(GAS.h(amb.t_k) + 0.5 * v0 * v0, 0.0, amb.t_k * (1.0 + 0.2 * mach * mach))
    pt0 = amb.p_pa * math.exp((GAS.phi(tt0) - GAS.phi(amb.t_k)) / GAS.r())
    return tt0, pt0, v0


def inlet(w: float, amb: Ambient, mach: float, ram_recovery: float, duct_dpqp: float) -> tuple[FlowStation, float]:
    """Fan-face station 2 for airflow ``w`` and the flight speed V0 [m/s].

    Parameters
    ----------
    w : float
        Engine airflow [kg/s].
    amb : Ambient
        Ambient static temperature and pressure.
    mach : float
        Flight Mach number [-].
    ram_recovery : float
        Total-pressure recovery of the intake [-].
    duct_dpqp : float
        Intake duct total-pressure loss [-].

    Returns
    -------
    tuple
        (fan-face station 2, flight speed V0 [m/s]).
    """
    tt0, pt0, v0 = freestream(amb, mach)
    pt2 = pt0 * ram_recovery * mil_e_5008b(mach) * (1.0 - duct_dpqp)
    return station(w, tt0, pt2), v0
