"""Cylinder: chamber pressure dynamics and the piston (single-rod, cap side A, rod side B).

dPa/dt = beta / Va(x) (Qa - Aa v - Q_li),  dPb/dt = beta / Vb(x) (Qb + Ab v + Q_li),
Va = V0 + Aa (x - x_min), Vb = V0 + Ab (x_max - x), Q_li = C_li (Pa - Pb) (internal leakage);
m dv/dt = Pa Aa - Pb Ab + F_load - b v - F_c sg(v / v_s), sg a regularised sign (:func:`smooth_sign`,
tanh to 2.4 %). The load is positive in tension
(it pulls the rod out). Pressures never fall below the vapour pressure (cavitation floor).
End stops: the piston is put back on the stop with its velocity into the stop removed
(a perfectly plastic impact: kinetic energy is lost, never gained); while it rests on a stop, a
net force into the stop is the stop's reaction, not an acceleration.
Port relief valves: each chamber vents to return above the cracking pressure,
Q_r = K_r max(0, p - p_crack), so a load beyond the stall force cannot press a chamber far above it.
"""

from __future__ import annotations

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
    """The Coulomb friction's regularised sign: x (27 + x^2) / (27 + 9 x^2) inside |x| < 3, +-1 outside.

    Odd and rising (its slope is 9 (x^2 - 9)^2 / (27 + 9 x^2)^2 >= 0), slope 1 at 0 as tanh, and at
    |x| = 3 it meets +-1 with slope 0, so the force is continuous in value and slope; within 2.4 %
    of tanh everywhere (tanh(3) is 0.995). Two products and a division: the actuator kernel with
    it took 14 against 21 us per 5 ms step with tanh by an exponential (2026-12-24, issue 27,
    docs/ACTUATORS.md). Either curve is a regularisation of sign(v), not a measured law.

    Parameters
    ----------
    x : float
        The argument.

    Returns
    -------
    float
        The regularised sign [-].
    """
    if x >= 3.0:
        return 1.0
    if x <= -3.0:
        return -1.0
    x2 = x * x
    return x * (27.0 + x2) / (27.0 + 9.0 * x2)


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
    return (pa * aa - pb * ab + f_load - visc * v - coul * smooth_sign(v * (1.0 / V_STICTION))) * (1.0 / mass)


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
