"""Servo valve: torque-motor current -> spool (second order), four-way spool flows.

Spool position s is the fraction of full opening (-1..1), s'' = w^2 (i/i_r - s) - 2 z w s',
held at +-1 (saturation). Each of the four metering edges passes the orifice flow
Q = K_or * opening * q(dp), opening P-A and B-T = max(0, u + s), P-B and A-T = max(0, u - s)
(u = underlap: both edges slightly open at null, the null leakage), with K_or the land
coefficient from the rated flow (rated flow through one land at half the rated drop,
i.e. Cd w x_max sqrt(2/rho) lumped). q(dp) = sign(dp) sqrt(|dp|) above the laminar
transition and linear below it (continuous), so reversed flow has the right sign.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["orifice", "spool_flows", "spool_accel"]


@njit(cache=True, error_model="numpy")
def orifice(dp: float, p_tr: float) -> float:
    """sign(dp) sqrt(|dp|), linear below ``p_tr`` [Pa^0.5].

    Parameters
    ----------
    dp : float
        Pressure drop [Pa].
    p_tr : float
        Laminar-turbulent transition pressure [Pa].

    Returns
    -------
    float
        [Pa^0.5].
    """
    if dp > p_tr:
        return math.sqrt(dp)
    if dp < -p_tr:
        return -math.sqrt(-dp)
    return dp / math.sqrt(p_tr)


@njit(cache=True, error_model="numpy")
def spool_flows(s: float, pa: float, pb: float, ps: float, pr: float, k_or: float, under: float, p_tr: float):
    """(Q into chamber A, Q into chamber B) [m^3/s] at spool s and the four pressures.

    Parameters
    ----------
    s : float
        Spool opening [-], -1 to 1.
    pa : float
        Cap-side chamber pressure [Pa].
    pb : float
        Rod-side chamber pressure [Pa].
    ps : float
        Supply pressure [Pa].
    pr : float
        Return pressure [Pa].
    k_or : float
        Orifice coefficient of the metering lands [m^3/(s Pa^0.5)] at full opening.
    under : float
        Underlap [-].
    p_tr : float
        Laminar-turbulent transition pressure [Pa].

    Returns
    -------
    tuple
        (Q into A, Q into B) [m^3/s].
    """
    open_pa = max(0.0, under + s)
    open_at = max(0.0, under - s)
    open_pb = max(0.0, under - s)
    open_bt = max(0.0, under + s)
    # a closed land passes nothing: skip its square root (two of the four, outside the underlap)
    qa_in = open_pa * orifice(ps - pa, p_tr) if open_pa > 0.0 else 0.0
    qa_out = open_at * orifice(pa - pr, p_tr) if open_at > 0.0 else 0.0
    qb_in = open_pb * orifice(ps - pb, p_tr) if open_pb > 0.0 else 0.0
    qb_out = open_bt * orifice(pb - pr, p_tr) if open_bt > 0.0 else 0.0
    return k_or * (qa_in - qa_out), k_or * (qb_in - qb_out)


@njit(cache=True, error_model="numpy")
def spool_accel(s: float, sdot: float, i: float, i_rated: float, wv: float, zv: float) -> float:
    """Spool acceleration [1/s^2] of the second-order valve.

    Parameters
    ----------
    s : float
        Spool opening [-].
    sdot : float
        Spool velocity [1/s].
    i : float
        Valve current [A].
    i_rated : float
        Rated current [A].
    wv : float
        Natural frequency [rad/s].
    zv : float
        Damping [-].

    Returns
    -------
    float
        [1/s^2].
    """
    return wv * wv * (i / i_rated - s) - 2.0 * zv * wv * sdot
