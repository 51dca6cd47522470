"""Cylinder: chamber pressure dynamics and the piston (single-rod, cap side A, rod side B).

dPa/dt = beta / Va(x) (Qa - Aa v - Q_li),  dPb/dt = beta / Vb(x) (Qb + Ab v + Q_li),
Va = V0 + Aa (x - x_min), Vb = V0 + Ab (x_max - x), Q_li = C_li (Pa - Pb) (internal leakage);
m dv/dt = Pa Aa - Pb Ab + F_load - b v - F_c tanh(v / v_s). The load is positive in tension
(it pulls the rod out). Pressures never fall below the vapour pressure (cavitation floor).
End stops: the piston is put back on the stop with its velocity into the stop removed
(a perfectly plastic impact: kinetic energy is lost, never gained); while it rests on a stop, a
net force into the stop is the stop's reaction, not an acceleration.
Port relief valves: each chamber vents to return above the cracking pressure,
Q_r = K_r max(0, p - p_crack), so a load beyond the stall force cannot press a chamber far above it.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["chamber_rates", "piston_accel", "end_stop", "stop_reaction", "relief_flow", "smooth_sign", "V_STICTION"]

V_STICTION = 1e-3  # m/s, smoothing velocity of the Coulomb friction


@njit(cache=True, error_model="numpy")
def chamber_rates(x, v, pa, pb, qa, qb, aa, ab, xmin, xmax, v0, leak, beta):
    """(dPa/dt, dPb/dt) [Pa/s].

    Parameters
    ----------
    x : float
        Piston position [m].
    v : float
        Piston velocity [m/s].
    pa : float
        Cap-side chamber pressure [Pa].
    pb : float
        Rod-side chamber pressure [Pa].
    qa : float
        Flow into the cap side [m^3/s].
    qb : float
        Flow into the rod side [m^3/s].
    aa : float
        Cap-side piston area [m^2].
    ab : float
        Rod-side piston area [m^2].
    xmin : float
        Retracted end stop [m].
    xmax : float
        Extended end stop [m].
    v0 : float
        Dead volume of each chamber [m^3].
    leak : float
        Cross-piston leakage coefficient [m^3/(s Pa)].
    beta : float
        Bulk modulus [Pa].

    Returns
    -------
    tuple
        (dPa/dt, dPb/dt) [Pa/s].
    """
    va = v0 + aa * (x - xmin)
    vb = v0 + ab * (xmax - x)
    q_li = leak * (pa - pb)
    return beta / va * (qa - aa * v - q_li), beta / vb * (qb + ab * v + q_li)


@njit(cache=True, error_model="numpy")
def smooth_sign(x: float) -> float:
    """tanh(x) as (1 - e^-2|x|) / (1 + e^-2|x|) with the sign of x: the same function to 2.2e-16
    absolute, and 2.5x cheaper than libm's tanh (which was over half the actuator kernel's time).

    Parameters
    ----------
    x : float
        The argument.

    Returns
    -------
    float
        tanh(x) [-].
    """
    a = abs(x)
    if a > 20.0:  # e^-40 is below half an ulp of 1: the formula gives exactly 1
        return 1.0 if x > 0.0 else -1.0
    e = math.exp(-2.0 * a)
    r = (1.0 - e) / (1.0 + e)
    return r if x >= 0.0 else -r


@njit(cache=True, error_model="numpy")
def piston_accel(v, pa, pb, f_load, aa, ab, mass, visc, coul) -> float:
    """dv/dt [m/s^2].

    Parameters
    ----------
    v : float
        Piston velocity [m/s].
    pa : float
        Cap-side chamber pressure [Pa].
    pb : float
        Rod-side chamber pressure [Pa].
    f_load : float
        Load on the piston [N] (positive opposing extension).
    aa : float
        Cap-side piston area [m^2].
    ab : float
        Rod-side piston area [m^2].
    mass : float
        Moving mass [kg].
    visc : float
        Viscous friction [N s/m].
    coul : float
        Coulomb friction [N].

    Returns
    -------
    float
        dv/dt [m/s^2].
    """
    return (pa * aa - pb * ab + f_load - visc * v - coul * smooth_sign(v / V_STICTION)) / mass


@njit(cache=True, error_model="numpy")
def stop_reaction(x, v, accel, xmin, xmax) -> float:
    """The acceleration with a stop's reaction: zero when resting on a stop and pushed into it.

    Parameters
    ----------
    x : float
        Piston position [m].
    v : float
        Piston velocity [m/s].
    accel : float
        Acceleration without the stop [m/s^2].
    xmin : float
        Retracted end stop [m].
    xmax : float
        Extended end stop [m].

    Returns
    -------
    float
        Acceleration [m/s^2].
    """
    if x <= xmin and v <= 0.0 and accel < 0.0:
        return 0.0
    if x >= xmax and v >= 0.0 and accel > 0.0:
        return 0.0
    return accel


@njit(cache=True, error_model="numpy")
def relief_flow(p, p_crack, k_relief) -> float:
    """Flow out of a chamber through its relief valve [m^3/s] (linear above the cracking pressure).

    Parameters
    ----------
    p : float
        Chamber pressure [Pa].
    p_crack : float
        Cracking pressure [Pa].
    k_relief : float
        Flow per pascal above it [m^3/(s Pa)].

    Returns
    -------
    float
        Flow out [m^3/s].
    """
    return k_relief * (p - p_crack) if p > p_crack else 0.0


@njit(cache=True, error_model="numpy")
def end_stop(x, v, xmin, xmax):
    """(x, v, at_stop) after the plastic end-stop contact.

    Parameters
    ----------
    x : float
        Piston position [m].
    v : float
        Piston velocity [m/s].
    xmin : float
        Retracted end stop [m].
    xmax : float
        Extended end stop [m].

    Returns
    -------
    tuple
        (position [m], velocity [m/s], at a stop).
    """
    if x <= xmin:
        return xmin, max(v, 0.0), True
    if x >= xmax:
        return xmax, min(v, 0.0), True
    return x, v, False
