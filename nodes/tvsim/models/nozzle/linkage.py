"""The 2DCD linkage's closures, compiled (numba): the arithmetic behind :mod:`kinematics`.

Each function takes the linkage constants as a :class:`Linkage` (side-local frame, SI units)
and plain floats, and returns floats; the per-pose entry points (:func:`pose_values`,
:func:`forward_angles`, :func:`inverse_angles`, :func:`side_point_values`) take them as a
plain tuple, ``tuple(linkage)``, which numba types fastest, and name them again inside. A
closure that cannot be made returns NaN (or a status code) and the caller in :mod:`kinematics` raises
the :class:`KinematicsError` that names it. Equation numbers are the paper's (section II): the A8 chain M-K-N-H-G-E (eq 9-16) and the
A9 chain A-B-D (eq 1-4).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from tvsim.models.interp import k_interp1

__all__ = ["Linkage", "circle_intersections", "side_of", "g_point", "d_point", "h_point", "k_point_from_h",
           "actuator_length", "eps_from_a8_stroke", "b_point", "x_a", "ups_from_a9_stroke", "side_point_values", "pose_values",
           "forward_angles", "throat_angles", "inverse_angles", "OK", "OUT_OF_REACH", "NO_CLOSURE", "NO_SOLUTION"]

OK, OUT_OF_REACH, NO_CLOSURE, NO_SOLUTION = 0, 1, 2, 3  # status codes of the solves


class Linkage(NamedTuple):
    """The constants of one side's linkage (side-local: x downstream, y outward) [m, rad]."""

    e_x: float  # convergent flap hinge E
    e_y: float
    n_x: float  # rocker pivot N
    n_y: float
    m_x: float  # A8 actuator anchor M
    m_y: float
    bend: float  # rocker bend between its arms N-H and N-K
    r_b: float  # |D-B|: the divergent flap's bracket from the throat hinge
    b_off: float  # angle of D-B to the flap
    l_eg: float
    l_ed: float
    l_nh: float
    l_gh: float
    l_kn: float
    l_dp: float
    r_a: float  # height of the square ring's pin A
    l_ab: float
    width: float
    l_mk0: float  # A8 actuator length at the reference pose (stroke zero)
    x_a0: float  # pin A's x at the reference pose (A9 stroke zero)
    sign_h: float  # branch of the G-H closure
    sign_b: float  # branch of the A-B closure


@njit(cache=True)
def circle_intersections(c0x: float, c0y: float, r0: float, c1x: float, c1y: float, r1: float):
    """(found, x0, y0, x1, y1): the two intersections of two circles.

    Parameters
    ----------
    c0x, c0y : float
        Centre of the first circle [m].
    r0 : float
        Its radius [m].
    c1x, c1y : float
        Centre of the second circle [m].
    r1 : float
        Its radius [m].

    Returns
    -------
    tuple
        (found, x0, y0, x1, y1) [m].
    """
    dx, dy = c1x - c0x, c1y - c0y
    d = math.hypot(dx, dy)
    if d > r0 + r1 or d < abs(r0 - r1) or d == 0.0:
        return False, 0.0, 0.0, 0.0, 0.0
    a = (r0 * r0 - r1 * r1 + d * d) / (2 * d)
    h = math.sqrt(max(r0 * r0 - a * a, 0.0))
    mx, my = c0x + a * dx / d, c0y + a * dy / d
    return True, mx + h * dy / d, my - h * dx / d, mx - h * dy / d, my + h * dx / d


@njit(cache=True)
def side_of(ax: float, ay: float, bx: float, by: float, px: float, py: float) -> float:
    """Sign of the cross product (b - a) x (p - a).

    Parameters
    ----------
    ax, ay : float
        Point a [m].
    bx, by : float
        Point b [m].
    px, py : float
        Point p [m].

    Returns
    -------
    float
        -1, 0 or 1.
    """
    return math.copysign(1.0, (bx - ax) * (py - ay) - (by - ay) * (px - ax))


@njit(cache=True)
def _pick(c0x, c0y, r0, c1x, c1y, r1, ax, ay, bx, by, sign):
    """(found, x, y): the intersection of two circles on the ``sign`` side of a -> b."""
    ok, x0, y0, x1, y1 = circle_intersections(c0x, c0y, r0, c1x, c1y, r1)
    if not ok:
        return False, 0.0, 0.0
    if side_of(ax, ay, bx, by, x0, y0) == sign:
        return True, x0, y0
    return True, x1, y1


# -- A8 chain (eq 9-16) -------------------------------------------------------------------
@njit(cache=True)
def g_point(k: Linkage, eps: float):
    """Rod pin G on the convergent flap at angle ``eps``.

    Parameters
    ----------
    k : Linkage
        The side's linkage constants.
    eps : float
        Convergent flap angle [rad].

    Returns
    -------
    tuple of float
        (x, y) [m].
    """
    return k.e_x + k.l_eg * math.cos(eps), k.e_y - k.l_eg * math.sin(eps)


@njit(cache=True)
def d_point(k: Linkage, eps: float):
    """Throat hinge D at the convergent flap's end.

    Parameters
    ----------
    k : Linkage
        The side's linkage constants.
    eps : float
        Convergent flap angle [rad].

    Returns
    -------
    tuple of float
        (x, y) [m].
    """
    return k.e_x + k.l_ed * math.cos(eps), k.e_y - k.l_ed * math.sin(eps)


@njit(cache=True)
def h_point(k: Linkage, eps: float):
    """(found, x, y) of the rocker's rod pin H (closure of N-H and G-H, eq 11-12).

    Parameters
    ----------
    k : Linkage
        The side's linkage constants.
    eps : float
        Convergent flap angle [rad].

    Returns
    -------
    tuple
        (found, x, y) [m].
    """
    gx, gy = g_point(k, eps)
    return _pick(k.n_x, k.n_y, k.l_nh, gx, gy, k.l_gh, k.n_x, k.n_y, gx, gy, k.sign_h)


@njit(cache=True)
def k_point_from_h(k: Linkage, hx: float, hy: float):
    """The rocker's actuator pin K from H (the rocker is rigid, eq 10).

    Parameters
    ----------
    k : Linkage
        The side's linkage constants.
    hx, hy : float
        Pin H [m].

    Returns
    -------
    tuple of float
        (x, y) [m].
    """
    ang = math.atan2(hy - k.n_y, hx - k.n_x) + k.bend
    return k.n_x + k.l_kn * math.cos(ang), k.n_y + k.l_kn * math.sin(ang)


@njit(cache=True)
def actuator_length(k: Linkage, eps: float) -> float:
    """A8 stroke [m] at convergent angle ``eps`` (NaN: rod G-H cannot reach the rocker).

    Parameters
    ----------
    k : Linkage
        The side's linkage constants.
    eps : float
        Convergent flap angle [rad].

    Returns
    -------
    float
        A8 stroke [m].
    """
    ok, hx, hy = h_point(k, eps)
    if not ok:
        return math.nan
    kx, ky = k_point_from_h(k, hx, hy)
    return math.hypot(kx - k.m_x, ky - k.m_y) - k.l_mk0


@njit(cache=True)
def eps_from_a8_stroke(k: Linkage, s_tab: np.ndarray, e_tab: np.ndarray, lo: float, hi: float, stroke: float):
    """(convergent angle, status): the forward A8 chain.

    A start from the dense table of the closed-form inverse (``s_tab`` increasing, empty when
    the stroke is not monotone over the bracket), then Newton; outside the table a safeguarded
    Newton on the bracket [lo, hi].

    Parameters
    ----------
    k : Linkage
        The side's linkage constants.
    s_tab : ndarray
        Strokes of the inverse table [m], increasing.
    e_tab : ndarray
        Their convergent angles [rad].
    lo, hi : float
        The bracket of convergent angles [rad].
    stroke : float
        A8 stroke [m].

    Returns
    -------
    tuple
        (convergent angle [rad], status).
    """
    if s_tab.size > 0 and s_tab[0] <= stroke <= s_tab[-1]:
        eps = k_interp1(stroke, s_tab, e_tab)
        for _ in range(8):
            f = actuator_length(k, eps) - stroke
            if not math.isfinite(f):
                return eps, NO_CLOSURE
            if abs(f) < 1e-14:
                return eps, OK
            de = 1e-7
            df = (actuator_length(k, eps + de) - f - stroke) / de
            eps -= f / df
        return eps, OK
    f_lo, f_hi = actuator_length(k, lo) - stroke, actuator_length(k, hi) - stroke
    if not (math.isfinite(f_lo) and math.isfinite(f_hi)):
        return 0.5 * (lo + hi), NO_CLOSURE
    if f_lo * f_hi > 0:
        return 0.5 * (lo + hi), OUT_OF_REACH
    eps = 0.5 * (lo + hi)
    for _ in range(100):  # safeguarded Newton (bisection fallback)
        f = actuator_length(k, eps) - stroke
        if not math.isfinite(f):
            return eps, NO_CLOSURE
        if abs(f) < 1e-14:
            break
        if (f < 0) == (f_lo < 0):
            lo, f_lo = eps, f
        else:
            hi = eps
        de = 1e-7
        df = (actuator_length(k, eps + de) - actuator_length(k, eps - de)) / (2 * de)
        nxt = eps - f / df if df != 0 else 0.5 * (lo + hi)
        eps = nxt if lo < nxt < hi else 0.5 * (lo + hi)
    return eps, OK


# -- A9 chain (eq 1-4) --------------------------------------------------------------------
@njit(cache=True)
def b_point(k: Linkage, dx: float, dy: float, ups: float):
    """The divergent flap's bracket B at angle ``ups`` about the hinge D.

    Parameters
    ----------
    k : Linkage
        The side's linkage constants.
    dx, dy : float
        Throat hinge D [m].
    ups : float
        Divergent flap angle [rad].

    Returns
    -------
    tuple of float
        (x, y) [m].
    """
    return dx + k.r_b * math.cos(ups + k.b_off), dy + k.r_b * math.sin(ups + k.b_off)


@njit(cache=True)
def x_a(k: Linkage, dx: float, dy: float, ups: float) -> float:
    """A9 stroke [m] at divergent angle ``ups`` (eq 3: rod angle from dy / L_AB; NaN: out of reach).

    Parameters
    ----------
    k : Linkage
        The side's linkage constants.
    dx, dy : float
        Throat hinge D [m].
    ups : float
        Divergent flap angle [rad].

    Returns
    -------
    float
        A9 stroke [m].
    """
    bx, by = b_point(k, dx, dy, ups)
    h = k.r_a - by
    if abs(h) >= k.l_ab:
        return math.nan
    return bx - math.sqrt(k.l_ab ** 2 - h * h) - k.x_a0


@njit(cache=True)
def ups_from_a9_stroke(k: Linkage, dx: float, dy: float, stroke: float) -> float:
    """Divergent angle [rad] at A9 stroke ``stroke`` with the hinge at D (NaN: out of reach).

    Parameters
    ----------
    k : Linkage
        The side's linkage constants.
    dx, dy : float
        Throat hinge D [m].
    stroke : float
        A9 stroke [m].

    Returns
    -------
    float
        Divergent flap angle [rad].
    """
    ax = k.x_a0 + stroke
    ok, bx, by = _pick(dx, dy, k.r_b, ax, k.r_a, k.l_ab, ax, k.r_a, dx, dy, k.sign_b)
    if not ok:
        return math.nan
    return math.atan2(by - dy, bx - dx) - k.b_off


@njit(cache=True)
def side_point_values(kt: tuple, eps: float, ups: float):
    """(found, E, G, D, P, B, H, K, N, M, A) of one side (side-local points); found False when
    rod G-H or rod A-B cannot close (the caller names which).

    Parameters
    ----------
    kt : tuple
        The side's linkage constants as a tuple.
    eps : float
        Convergent flap angle [rad].
    ups : float
        Divergent flap angle [rad].

    Returns
    -------
    tuple
        (found, then ten (x, y) points [m]).
    """
    k = Linkage(*kt)
    gx, gy = g_point(k, eps)
    dx, dy = d_point(k, eps)
    ok, hx, hy = h_point(k, eps)
    kx, ky = k_point_from_h(k, hx, hy)
    xa = x_a(k, dx, dy, ups)
    return (ok and not math.isnan(xa), (k.e_x, k.e_y), (gx, gy), (dx, dy),
            (dx + k.l_dp * math.cos(ups), dy + k.l_dp * math.sin(ups)), b_point(k, dx, dy, ups), (hx, hy), (kx, ky),
            (k.n_x, k.n_y), (k.m_x, k.m_y), (xa + k.x_a0, k.r_a))


# -- the whole nozzle -----------------------------------------------------------------------
@njit(cache=True)
def pose_values(kt: tuple, eu: float, uu: float, el: float, ul: float):
    """(strokes x4, A8, A9, h8, h9, throat tilt, vector angle, D upper, D lower, P upper, P lower)
    from the four flap angles; global points (the lower side mirrored).

    Parameters
    ----------
    kt : tuple
        The linkage constants of both sides (upper, lower) as tuples.
    eu, uu : float
        Convergent and divergent angles of the upper side [rad].
    el, ul : float
        Those of the lower side [rad].

    Returns
    -------
    tuple
        The pose's values in the order above (SI).
    """
    k = Linkage(*kt)
    dux, duy = d_point(k, eu)
    dlx, dly = d_point(k, el)
    pux, puy = dux + k.l_dp * math.cos(uu), duy + k.l_dp * math.sin(uu)
    plx, ply = dlx + k.l_dp * math.cos(ul), dly + k.l_dp * math.sin(ul)
    h8 = math.hypot(dux - dlx, duy + dly)
    h9 = math.hypot(pux - plx, puy + ply)
    tilt = math.atan2(dux - dlx, duy + dly)
    strokes = (actuator_length(k, eu), actuator_length(k, el), x_a(k, dux, duy, uu), x_a(k, dlx, dly, ul))
    return (strokes, h8 * k.width, h9 * k.width, h8, h9, tilt, -0.5 * (uu - ul),
            (dux, duy), (dlx, -dly), (pux, puy), (plx, -ply))


@njit(cache=True)
def forward_angles(kt: tuple, s_tab: np.ndarray, e_tab: np.ndarray, lo: float, hi: float,
                   s8u: float, s8l: float, s9u: float, s9l: float):
    """(eps upper, ups upper, eps lower, ups lower, status, failing chain 0-3) from the four strokes.

    Parameters
    ----------
    kt : tuple
        The linkage constants of both sides (upper, lower) as tuples.
    s_tab : ndarray
        Strokes of the inverse table [m], increasing.
    e_tab : ndarray
        Their convergent angles [rad].
    lo, hi : float
        The bracket of convergent angles [rad].
    s8u, s8l : float
        A8 strokes, upper and lower [m].
    s9u, s9l : float
        A9 strokes, upper and lower [m].

    Returns
    -------
    tuple
        (four angles [rad], status, failing chain).
    """
    k = Linkage(*kt)
    eu, st = eps_from_a8_stroke(k, s_tab, e_tab, lo, hi, s8u)
    if st != OK:
        return eu, 0.0, 0.0, 0.0, st, 0
    el, st = eps_from_a8_stroke(k, s_tab, e_tab, lo, hi, s8l)
    if st != OK:
        return eu, 0.0, el, 0.0, st, 1
    dux, duy = d_point(k, eu)
    uu = ups_from_a9_stroke(k, dux, duy, s9u)
    if math.isnan(uu):
        return eu, uu, el, 0.0, NO_CLOSURE, 2
    dlx, dly = d_point(k, el)
    ul = ups_from_a9_stroke(k, dlx, dly, s9l)
    if math.isnan(ul):
        return eu, uu, el, ul, NO_CLOSURE, 3
    return eu, uu, el, ul, OK, -1


@njit(cache=True)
def _throat_residual(k: Linkage, eu: float, el: float, h8: float, tilt: float):
    dux, duy = d_point(k, eu)
    dlx, dly = d_point(k, el)
    return math.hypot(dux - dlx, duy + dly) - h8, math.atan2(dux - dlx, duy + dly) - tilt


@njit(cache=True)
def throat_angles(k: Linkage, eps0: float, h8: float, tilt: float):
    """(eps upper, eps lower, found): convergent angles giving throat length ``h8`` at ``tilt`` (2x2 Newton).

    Parameters
    ----------
    k : Linkage
        The side's linkage constants.
    eps0 : float
        Start of the Newton iteration [rad].
    h8 : float
        Throat height [m].
    tilt : float
        Throat tilt [rad].

    Returns
    -------
    tuple
        (eps upper [rad], eps lower [rad], found).
    """
    eu = el = eps0
    for _ in range(60):
        r0, r1 = _throat_residual(k, eu, el, h8, tilt)
        if abs(r0) < 1e-15 and abs(r1) < 1e-15:
            break
        h = 1e-8
        a0, c0 = _throat_residual(k, eu + h, el, h8, tilt)
        b0, d0 = _throat_residual(k, eu, el + h, h8, tilt)
        a, c = (a0 - r0) / h, (c0 - r1) / h
        b, d = (b0 - r0) / h, (d0 - r1) / h
        det = a * d - b * c
        if det == 0.0 or not math.isfinite(det):
            return eu, el, False
        eu -= (d * r0 - b * r1) / det
        el -= (-c * r0 + a * r1) / det
    return eu, el, True


@njit(cache=True)
def _exit_height(k: Linkage, dux, duy, dlx, dly, beta: float, delta: float) -> float:
    uu, ul = beta - delta, beta + delta
    pux, puy = dux + k.l_dp * math.cos(uu), duy + k.l_dp * math.sin(uu)
    plx, ply = dlx + k.l_dp * math.cos(ul), -(dly + k.l_dp * math.sin(ul))
    return math.hypot(pux - plx, puy - ply)


@njit(cache=True)
def inverse_angles(kt: tuple, eps0: float, a8_m2: float, a9_m2: float, delta: float, tilt: float):
    """(eps upper, ups upper, eps lower, ups lower, status): flap angles for A8, A9, vector angle
    ``delta`` [rad] and throat ``tilt`` [rad]; status NO_SOLUTION: no throat, OUT_OF_REACH: no exit.

    Parameters
    ----------
    kt : tuple
        The linkage constants of both sides (upper, lower) as tuples.
    eps0 : float
        Start of the Newton iteration [rad].
    a8_m2 : float
        Throat area [m^2].
    a9_m2 : float
        Exit area [m^2].
    delta : float
        Vector angle [rad].
    tilt : float
        Throat tilt [rad].

    Returns
    -------
    tuple
        (four angles [rad], status).
    """
    k = Linkage(*kt)
    eu, el, ok = throat_angles(k, eps0, a8_m2 / k.width, tilt)
    if not ok:
        return eu, 0.0, el, 0.0, NO_SOLUTION
    dux, duy = d_point(k, eu)
    dlx, dly = d_point(k, el)
    h9 = a9_m2 / k.width
    beta = math.asin(max(min((h9 - a8_m2 / k.width) / (2 * k.l_dp), 0.99), -0.99))
    for _ in range(60):
        f = _exit_height(k, dux, duy, dlx, dly, beta, delta) - h9
        if abs(f) < 1e-15:
            break
        df = (_exit_height(k, dux, duy, dlx, dly, beta + 1e-8, delta)
              - _exit_height(k, dux, duy, dlx, dly, beta - 1e-8, delta)) / 2e-8
        if df == 0.0 or not math.isfinite(df):
            return eu, beta - delta, el, beta + delta, OUT_OF_REACH
        beta -= f / df
    return eu, beta - delta, el, beta + delta, OK
