"""Spool dynamics, eq 32-33: speed change from the shaft power imbalance."""

from __future__ import annotations

import math

__all__ = ["spool_acceleration_rpm_s"]

_RPM_TO_RAD_S = math.pi / 30.0


def spool_acceleration_rpm_s(p_turbine_w: float, mech_eff: float, p_load_w: float, n_rpm: float, j_kg_m2: float) -> float:
    """dN/dt [rpm/s] = (P_t eta_m - P_load) / (N J (pi/30)^2)  (eq 32).

    Parameters
    ----------
    p_turbine_w : float
        Turbine power [W].
    mech_eff : float
        Mechanical efficiency of the spool [-].
    p_load_w : float
        Power absorbed by the compressors and the offtake [W].
    n_rpm : float
        Spool speed [rpm].
    j_kg_m2 : float
        Polar moment of inertia of the spool [kg m^2].

    Returns
    -------
    float
        dN/dt [rpm/s].
    """
    return (p_turbine_w * mech_eff - p_load_w) / (max(n_rpm, 1.0) * j_kg_m2 * _RPM_TO_RAD_S ** 2)
