"""One compiled call per load evaluation: wall pressures, flap resultants and thrust at one pose.

:func:`k_flow` carries out what :meth:`tvsim.models.nozzle.aero.NozzleAero.loads` needs of the
flow (assumptions 1-8 of :mod:`tvsim.models.nozzle.aero`), in the order that method's steps
take, by calling the kernels of :mod:`tvsim.models.nozzle.aero_kernels`: channel heights,
C_A8e (eq 34), the subsonic convergent walls, the start flow and the march of the divergent
walls when choked, the compression pocket, separation, the resultants (eq 21-23) and the
momentum thrust (eq 17). One call instead of a dozen kernel calls and their Python glue.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tvsim.models.gas.flow import pt_over_ps
from tvsim.models.nozzle.aero_kernels import (k_channel, k_min_section, k_moc_walls, k_pressures, k_resultants,
                                              k_start_flow, k_subsonic_pressures, k_wall_thrust)

__all__ = ["GEO_FIELDS", "k_c_a8e", "k_flow"]

_V = "float64[::1]"
# the geometry and settings of :func:`k_flow`'s ``geo`` vector, in order
GEO_FIELDS = ("e_half_m", "width_m", "h7_m", "l_dp_m", "l_ed_m", "turning_discharge_k", "fan_rays_per_rad",
              "sonic_start_mach", "compression_pocket_throat_heights", "separation_pressure_ratio")


@njit(f"float64(float64, float64, float64, float64, float64, float64, float64, float64, float64, float64, float64, "
      f"{_V})", cache=True)
def k_c_a8e(dux: float, duy: float, dlx: float, dly: float, pux: float, puy: float, plx: float, ply: float,
            h8: float, vec_geom: float, k_turn: float, fd) -> float:
    """Effective throat-area coefficient (eq 34): the minimum section over the geometric throat,
    times the throat-turning discharge loss 1 - k sin^2 delta.

    Parameters
    ----------
    dux, duy, dlx, dly : float
        Throat hinges D, upper and lower (x, y) [m].
    pux, puy, plx, ply : float
        Exit points P of the divergent flaps, upper and lower (x, y) [m].
    h8 : float
        Geometric throat height [m].
    vec_geom : float
        Geometric vector angle [rad].
    k_turn : float
        Turning discharge coefficient k [-].
    fd : ndarray
        Fractions along the divergent flaps of the wall points [-].

    Returns
    -------
    float
        C_A8e [-].
    """
    h = k_min_section(dux, duy, dlx, dly, pux, puy, plx, ply, fd)
    return min(h, h8) / h8 * (1.0 - k_turn * math.sin(vec_geom) ** 2)


@njit("UniTuple(float64, 6)(float64, float64, float64, float64, float64[::1], float64, float64[::1], float64, float64, "
      "float64)", cache=True)
def _pocket(th0: float, th_c: float, m0: float, v0: float, pts, h8: float, geo, w7: float, pt: float, g: float):
    """The compression pocket (assumption 3; docs/NOZZLE.md): (hinge pressure upper, lower, span fraction
    on the divergent flaps; the same on the convergent flaps); zeros and spans of 1 without one.

    Turning the momentum flux W V0 from th_c to th0 takes the force W V0 (cos th0 - cos th_c,
    sin th0 - sin th_c) from the walls: the pocket at the hinge of the side it turns towards
    gives it through the normals of that side's convergent and divergent flaps (where it lies
    outside them, the divergent flap takes its projection), each part falling linearly from the
    hinge over the configured span, longer where the hinge pressure would pass Pt, at most the flap.
    """
    if th0 == th_c:
        return 0.0, 0.0, 1.0, 0.0, 0.0, 1.0
    width, h7, l_dp, l_ed, span_h = geo[1], geo[2], geo[3], geo[4], geo[8]
    span = span_h * h8
    wv = w7 * v0
    fx, fz = wv * (math.cos(th0) - math.cos(th_c)), wv * (math.sin(th0) - math.sin(th_c))
    upper = th0 < th_c  # pushed down by the upper walls
    sgn = 1.0 if upper else -1.0
    dx, dy, px, py = (pts[0], pts[1], pts[4], pts[5]) if upper else (pts[2], pts[3], pts[6], pts[7])
    e = sgn * h7 / 2
    # normals into the channel: the upper walls' point down, the lower walls' up
    tc, td = math.atan2(dy - e, dx), math.atan2(py - dy, px - dx)
    nc0, nc1, nd0, nd1 = sgn * math.sin(tc), -sgn * math.cos(tc), sgn * math.sin(td), -sgn * math.cos(td)
    det = nd0 * nc1 - nd1 * nc0
    f_d, f_c = (fx * nc1 - fz * nc0) / det, (nd0 * fz - nd1 * fx) / det
    if f_d < 0 or f_c < 0:  # outside the cone of the two normals: the divergent flap takes its projection
        f_d, f_c = max(fx * nd0 + fz * nd1, 0.0), 0.0
    head = pt * (1 - 1 / pt_over_ps(m0, g))  # Pt less the start pressure
    span_d = min(max(span, 2 * f_d / (width * head)), l_dp)
    span_c = min(max(span, 2 * f_c / (width * head)), l_ed)
    dp_d, dp_c = 2 * f_d / (width * span_d), 2 * f_c / (width * span_c)
    if upper:
        return dp_d, 0.0, span_d / l_dp, dp_c, 0.0, span_c / l_ed
    return 0.0, dp_d, span_d / l_dp, 0.0, dp_c, span_c / l_ed


@njit(f"Tuple((float64, float64, boolean, {_V}, {_V}, {_V}, {_V}, boolean, boolean, UniTuple(float64, 8), float64, "
      f"float64))({_V}, float64, float64, float64, {_V}, int64, int64, {_V}, {_V}, {_V}, {_V}, float64, float64, "
      f"float64, float64, float64, float64, float64, {_V}, {_V}, {_V}, {_V}, {_V}, {_V})", cache=True)
def k_flow(pts, h8: float, a8: float, vec_geom: float, geo, n_char: int, sep_mode: int, fc, fd, s_c, s_d,
           pt: float, tt: float, g: float, r: float, w7: float, p_amb: float, c_a8e: float,
           sub_ar, sub_m, sup_ar, sup_m, tab_mu, tab_p):
    """The flow and loads at one pose (module docstring).

    Parameters
    ----------
    pts : ndarray
        D upper, D lower, P upper, P lower as (x, y) each [m] (8 values).
    h8, a8, vec_geom : float
        Geometric throat height [m], throat area [m^2] and vector angle [rad].
    geo : ndarray
        The geometry and settings named by :data:`GEO_FIELDS`.
    n_char, sep_mode : int
        Start points of the march; separation criterion.
    fc, fd, s_c, s_d : ndarray
        Fractions along the convergent and divergent flaps [-] and their stations [m].
    pt, tt, g, r, w7, p_amb : float
        Nozzle inlet Pt7 [Pa], Tt7 [K], gamma [-], R [J/(kg K)], W7 [kg/s] and ambient pressure [Pa].
    c_a8e : float
        The pose's C_A8e [-], or NaN to compute it.
    sub_ar, sub_m, sup_ar, sup_m, tab_mu, tab_p : ndarray
        The gas's A/A*-Mach tables (subsonic, supersonic) and Prandtl-Meyer tables (mu, p/pt).

    Returns
    -------
    tuple
        (C_A8e, NPR, choked, convergent pressures upper, lower, divergent pressures upper, lower
        [Pa], separated upper, lower, resultants (P_E, X_E upper, P_E, X_E lower, F, X_C upper,
        F, X_C lower), F_x, F_z [N]).
    """
    dux, duy, dlx, dly, pux, puy, plx, ply = pts[0], pts[1], pts[2], pts[3], pts[4], pts[5], pts[6], pts[7]
    e_half, width, h7 = geo[0], geo[1], geo[2]
    h_conv, h_div = k_channel(dux, duy, dlx, dly, pux, puy, plx, ply, e_half, fc, fd)
    ff_star = math.sqrt(g / r) * (2 / (g + 1)) ** ((g + 1) / (2 * (g - 1)))
    if math.isnan(c_a8e):
        c_a8e = k_c_a8e(dux, duy, dlx, dly, pux, puy, plx, ply, h8, vec_geom, geo[5], fd)
    a_eff = a8 * c_a8e
    a_star_flow = w7 * math.sqrt(tt) / (pt * ff_star)
    npr = pt / p_amb
    choked = npr >= pt_over_ps(1.0, g)
    a_star = a_eff if choked else min(a_star_flow, a_eff)
    p_conv = k_subsonic_pressures(h_conv, width, a_star, pt, g, sub_ar, sub_m)
    nu_u = nu_l = fd  # not read unless choked
    pocket = (0.0, 0.0, 1.0, 0.0, 0.0, 1.0)
    if choked:
        th_c, th0, m0, v0 = k_start_flow(dux, duy, dlx, dly, pux, puy, plx, ply, e_half, width, p_conv, s_c, pt, tt,
                                         g, r, w7, p_amb, c_a8e, geo[7], sup_ar, sup_m)
        # symmetric and diverging: march the upper half, from the axis point (a wall at the start flow's angle)
        half = dux == dlx and duy == -dly and pux == plx and puy == -ply and puy >= duy
        if half:
            nu_u, nu_l, _ = k_moc_walls(dux, 0.0, dux, duy, pux, 0.0, pux, puy, g, th0, m0, n_char // 2 + 1, geo[6],
                                        fd, tab_mu)
            nu_l = nu_u
        else:
            nu_u, nu_l, _ = k_moc_walls(dlx, dly, dux, duy, plx, ply, pux, puy, g, th0, m0, n_char, geo[6], fd, tab_mu)
        pocket = _pocket(th0, th_c, m0, v0, pts, h8, geo, w7, pt, g)
    p_u, p_l, sep_u, sep_l = k_pressures(h_div, fd, width, a_star, pt, g, choked, nu_u, nu_l, pocket[0], pocket[1],
                                         pocket[2], sep_mode, geo[9] * p_amb, p_amb, sub_ar, sub_m, tab_p)
    p_cu = p_cl = p_conv
    if pocket[3] != 0.0 or pocket[4] != 0.0:  # the pocket's share on the convergent flap
        ramp = np.maximum(0.0, 1.0 - (1.0 - fc) / pocket[5])
        p_cu, p_cl = p_conv + pocket[3] * ramp, p_conv + pocket[4] * ramp
    res = k_resultants(p_cu, p_cl, p_u, p_l, s_c, s_d, width, p_amb)  # eq 21-23
    fx, fz = k_wall_thrust(res[0], res[2], res[4], res[6], e_half, dux, duy, dlx, dly, pux, puy, plx, ply, h7, width,
                           pt, tt, g, r, w7, p_amb)  # eq 17
    return c_a8e, npr, choked, p_cu, p_cl, p_u, p_l, sep_u, sep_l, res, fx, fz
