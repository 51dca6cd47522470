"""Compiled arithmetic of the load model (numba): what :mod:`aero` does per wall point.

The model and its assumptions are in :mod:`tvsim.models.nozzle.aero`; these kernels only
carry out its loops in machine code (one call each per load evaluation instead of about a
hundred small numpy operations). Every kernel has one explicit signature, compiled (or
loaded from the numba cache) at import: a call with other types is converted or refused,
never compiled in the middle of a realtime run. Callers pass float64 arrays and floats.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tvsim.models.gas.flow import k_mach_from_ff, pt_over_ps, tt_over_ts

__all__ = ["area_mach_table", "pm_table", "k_min_section", "k_channel", "k_pressures", "k_resultants", "k_exit_thrust",
           "k_wall_thrust"]

_V = "float64[::1]"  # contiguous float64 vector


def pm_table(g: float) -> tuple[np.ndarray, np.ndarray]:
    """(nu(M), M) for M from 1 to 10, dense near M = 1: the start of the inverse."""
    m = 1.0 + np.geomspace(1e-8, 9.0, 6000)
    a = math.sqrt((g + 1) / (g - 1))
    b = np.sqrt(m * m - 1.0)
    return np.ascontiguousarray(a * np.arctan(b / a) - np.arctan(b)), m


def area_mach_table(g: float, supersonic: bool) -> tuple[np.ndarray, np.ndarray]:
    """(A/A*, M) on one branch, dense in log(A/A* - 1), ascending in A/A*."""
    if supersonic:
        m = 1.0 + np.geomspace(1e-7, 5.0, 6000)
    else:
        m = 1.0 - np.geomspace(1e-7, 1.0 - 1e-4, 6000)
    ar = (1 / m) * ((2 / (g + 1)) * (1 + 0.5 * (g - 1) * m * m)) ** ((g + 1) / (2 * (g - 1)))
    order = np.argsort(ar)
    return np.ascontiguousarray(ar[order]), np.ascontiguousarray(m[order])


@njit("float64(float64, float64)", cache=True)
def _pm(m: float, g: float) -> float:
    """Prandtl-Meyer function nu(M) [rad]."""
    m = max(m, 1.0)
    a = math.sqrt((g + 1) / (g - 1))
    b = math.sqrt(m * m - 1.0)
    return a * math.atan(b / a) - math.atan(b)


@njit(f"float64(float64, float64, {_V}, {_V})", cache=True)
def _m_from_pm(nu: float, g: float, tab_nu, tab_m) -> float:
    """Inverse of nu(M): table start, then Newton; M = 1 for nu <= 0 (no supersonic turning left)."""
    if nu <= 0.0:
        return 1.0
    nu = min(nu, 0.95 * (math.pi / 2) * (math.sqrt((g + 1) / (g - 1)) - 1))
    m = max(np.interp(nu, tab_nu, tab_m), 1.0 + 1e-12)
    for _ in range(10):
        df = math.sqrt(m * m - 1.0) / (m * (1 + 0.5 * (g - 1) * m * m))
        step = (_pm(m, g) - nu) / max(df, 1e-9)
        m = max(m - step, 1.0 + 1e-12)
        if abs(step) < 1e-12:
            break
    return m


@njit(f"float64(float64, float64, boolean, {_V}, {_V})", cache=True)
def _m_from_area(ar: float, g: float, supersonic: bool, tab_ar, tab_m) -> float:
    """A/A* -> Mach on one branch: table interpolation, then one Newton step."""
    if ar <= 1.0 + 1e-12:
        return 1.0
    m = np.interp(ar, tab_ar, tab_m)
    k = (g + 1) / (2 * (g - 1))
    t = 1 + 0.5 * (g - 1) * m * m
    base = ((2 / (g + 1)) * t) ** k
    df = base * ((m * m - 1) / (m * m * t))
    if abs(df) > 1e-9:
        m = m - (base / m - ar) / df
    return max(m, 1.0) if supersonic else min(m, 1.0)


@njit(f"float64(float64, float64, float64, float64, float64, float64, float64, float64, {_V})", cache=True)
def k_min_section(dux: float, duy: float, dlx: float, dly: float, pux: float, puy: float, plx: float, ply: float,
                  fd) -> float:
    """Minimum distance of either divergent wall's points to the other wall (the channel's minimum height)."""
    best = math.inf
    for side in range(2):
        if side == 0:  # upper points against the lower wall
            ax, ay, bx, by, s0x, s0y, s1x, s1y = dux, duy, pux, puy, dlx, dly, plx, ply
        else:
            ax, ay, bx, by, s0x, s0y, s1x, s1y = dlx, dly, plx, ply, dux, duy, pux, puy
        dx, dy = s1x - s0x, s1y - s0y
        dd = dx * dx + dy * dy
        for f in fd:
            qx, qy = ax + f * (bx - ax), ay + f * (by - ay)
            t = min(max(((qx - s0x) * dx + (qy - s0y) * dy) / dd, 0.0), 1.0)
            best = min(best, math.hypot(qx - (s0x + t * dx), qy - (s0y + t * dy)))
    return best


@njit(f"Tuple((float64[::1], float64[::1]))(float64, float64, float64, float64, float64, float64, float64, float64, "
      f"float64, {_V}, {_V})", cache=True)
def k_channel(dux: float, duy: float, dlx: float, dly: float, pux: float, puy: float, plx: float, ply: float,
              e_half: float, fc, fd):
    """Channel heights along the convergent (hinges E to D) and divergent (D to exit) flaps [m]."""
    h_conv = np.empty(fc.size)
    for i in range(fc.size):
        f = fc[i]
        ux, uy = f * dux, e_half + f * (duy - e_half)
        lx, ly = f * dlx, -e_half + f * (dly + e_half)
        h_conv[i] = math.hypot(ux - lx, uy - ly)
    h_div = np.empty(fd.size)
    for i in range(fd.size):
        f = fd[i]
        h_div[i] = math.hypot(dux + f * (pux - dux) - (dlx + f * (plx - dlx)), duy + f * (puy - duy) - (dly + f * (ply - dly)))
    return h_conv, h_div


@njit("int64(float64[::1], float64, float64)", cache=True)
def _separate(p, k_sep: float, p_amb: float) -> int:
    """Summerfield: from the first point below k_sep on, the wall sees p_amb; returns that index or -1."""
    for i in range(p.size):
        if p[i] < k_sep:
            for j in range(i, p.size):
                p[j] = p_amb
            return i
    return -1


@njit(f"Tuple((float64[::1], float64[::1], float64[::1], boolean, boolean))({_V}, {_V}, {_V}, float64, float64, "
      f"float64, float64, float64, boolean, float64, float64, float64, float64, "
      f"{_V}, {_V}, {_V}, {_V}, {_V}, {_V})", cache=True)
def k_pressures(h_conv, h_div, fd, width: float, a_star: float, a_eff: float, pt: float, g: float, choked: bool,
                delta: float, decay: float, k_sep: float, p_amb: float,
                sub_ar, sub_m, sup_ar, sup_m, pm_nu, pm_m):
    """Wall static pressures: convergent (both walls), divergent upper and lower; separation flags.

    Choked: supersonic A/A8_eff, then the turning correction nu_1D -/+ delta exp(-f decay)
    (compression upper, expansion lower; sonic plateau where the compression ends below M 1).
    Unchoked: subsonic diffusion. Then Summerfield separation on each divergent wall.
    """
    p_conv = np.empty(h_conv.size)
    for i in range(h_conv.size):
        p_conv[i] = pt / pt_over_ps(_m_from_area(max(h_conv[i] * width / a_star, 1.0), g, False, sub_ar, sub_m), g)
    p_u = np.empty(h_div.size)
    p_l = np.empty(h_div.size)
    for i in range(h_div.size):
        if choked and delta == 0.0:  # no turning: the quasi-1D Mach itself, on both walls
            p_u[i] = p_l[i] = pt / pt_over_ps(_m_from_area(max(h_div[i] * width / a_eff, 1.0), g, True, sup_ar, sup_m), g)
        elif choked:
            nu = _pm(_m_from_area(max(h_div[i] * width / a_eff, 1.0), g, True, sup_ar, sup_m), g)
            turn = delta * math.exp(-fd[i] * decay)
            p_u[i] = pt / pt_over_ps(_m_from_pm(nu - turn, g, pm_nu, pm_m), g)
            p_l[i] = pt / pt_over_ps(_m_from_pm(nu + turn, g, pm_nu, pm_m), g)
        else:
            p_u[i] = p_l[i] = pt / pt_over_ps(_m_from_area(max(h_div[i] * width / a_star, 1.0), g, False, sub_ar, sub_m), g)
    sep_u = _separate(p_u, k_sep, p_amb) >= 0
    sep_l = _separate(p_l, k_sep, p_amb) >= 0
    return p_conv, p_u, p_l, sep_u, sep_l


@njit(f"Tuple((float64, float64))({_V}, {_V})", cache=True)
def _moments(q, s):
    """Trapezoidal integrals of q and q s over s."""
    f = 0.0
    fs = 0.0
    for i in range(1, s.size):
        ds = s[i] - s[i - 1]
        f += 0.5 * (q[i] + q[i - 1]) * ds
        fs += 0.5 * (q[i] * s[i] + q[i - 1] * s[i - 1]) * ds
    return f, fs


@njit(f"UniTuple(float64, 6)({_V}, {_V}, {_V}, {_V}, {_V}, float64, float64)", cache=True)
def k_resultants(p_conv, p_u, p_l, s_c, s_d, width: float, p_amb: float):
    """P_E and X_E on the convergent flap (eq 23), F and X_C on the upper and lower divergent flaps (eq 21-22)."""
    out = np.zeros(6)
    for j, (p, s) in enumerate(((p_conv, s_c), (p_u, s_d), (p_l, s_d))):
        f, fs = _moments(p - p_amb, s)
        out[2 * j] = width * f
        out[2 * j + 1] = fs / f if f != 0 else 0.0
    return out[0], out[1], out[2], out[3], out[4], out[5]


@njit(f"UniTuple(float64, 3)(float64, float64, float64, float64, float64, float64, {_V}, float64, float64, float64, "
      "float64, float64, float64, float64)", cache=True)
def k_exit_thrust(p_up: float, p_lo: float, ups_u: float, ups_l: float, seg_x: float, seg_y: float, fe, width: float,
                  pt: float, tt: float, g: float, r: float, w_flow: float, p_amb: float):
    """Eq 17 over the exit segment (lower to upper exit point): (F_x, F_z jet side with z up, F_ideal).

    Pressure linear across the exit, flow direction linear from wall to wall, velocity from
    the isentropic expansion to the local pressure, mass flux renormalised to the throat flow.
    """
    cp = g * r / (g - 1)
    seg_len = math.hypot(seg_x, seg_y)
    nx, ny = seg_y / seg_len, -seg_x / seg_len  # exit normal, downstream
    da = seg_len * width / (fe.size - 1)
    n = fe.size - 1
    v = np.empty(n)
    th = np.empty(n)
    dm = np.empty(n)
    gauge = 0.0
    m_sum = 0.0
    for i in range(n):
        mid = 0.5 * (fe[i + 1] + fe[i])
        p = p_lo + mid * (p_up - p_lo)
        th[i] = -ups_l + mid * (ups_u + ups_l)
        ratio = min(max(p / pt, 1e-6), 1.0)
        v[i] = math.sqrt(2 * cp * tt * (1 - ratio ** ((g - 1) / g)))
        rho = p / (r * (tt - v[i] * v[i] / (2 * cp)))
        dm[i] = rho * max(v[i] * (math.cos(th[i]) * nx + math.sin(th[i]) * ny), 0.0) * da
        m_sum += dm[i]
        gauge += (p - p_amb) * da
    scale = w_flow / max(m_sum, 1e-12)
    fx = 0.0
    fz = 0.0
    for i in range(n):
        fx += dm[i] * scale * v[i] * math.cos(th[i])
        fz += dm[i] * scale * v[i] * math.sin(th[i])
    fx += gauge * nx
    fz += gauge * ny
    v_ideal = math.sqrt(2 * cp * tt * (1 - (p_amb / pt) ** ((g - 1) / g))) if pt > p_amb else 0.0
    return fx, fz, max(w_flow * v_ideal, 1e-9)


@njit("UniTuple(float64, 2)(float64, float64, float64, float64, float64, float64, float64, float64, float64, float64, "
      "float64, float64, float64, float64, float64, float64, float64, float64, float64, float64)", cache=True)
def k_wall_thrust(p_e: float, f_u: float, f_l: float, e_half: float, dux: float, duy: float, dlx: float, dly: float,
                  pux: float, puy: float, plx: float, ply: float, h7: float, width: float, pt: float, tt: float, g: float,
                  r: float, w_flow: float, p_amb: float):
    """(F_x, F_z) [N] by the momentum theorem: station-7 stream thrust plus the walls' gauge pressure forces.

    ``p_e``, ``f_u``, ``f_l`` are the flap resultants of :func:`k_resultants` (convergent, both
    sides; divergent upper, lower), each acting along its flap's normal into the channel. The
    control volume is bounded by station 7 (height H7, axial flow), the four flaps and the exit;
    the side walls are parallel and add nothing. Equal to eq 17 for a flow that satisfies the
    momentum equation with these wall pressures, so the two agree to the model's consistency.
    """
    a7 = h7 * width
    m7, _ = k_mach_from_ff(w_flow * math.sqrt(tt) / (pt * a7), g, r, False)
    t7 = tt / tt_over_ts(m7, g)
    p7 = pt / pt_over_ps(m7, g)
    fx = w_flow * m7 * math.sqrt(g * r * t7) + (p7 - p_amb) * a7
    fz = 0.0
    # (start x, start y, end x, end y, resultant, +1 upper wall / -1 lower wall)
    for j in range(4):
        if j == 0:
            x0, y0, x1, y1, f, side = 0.0, e_half, dux, duy, p_e, 1.0
        elif j == 1:
            x0, y0, x1, y1, f, side = 0.0, -e_half, dlx, dly, p_e, -1.0
        elif j == 2:
            x0, y0, x1, y1, f, side = dux, duy, pux, puy, f_u, 1.0
        else:
            x0, y0, x1, y1, f, side = dlx, dly, plx, ply, f_l, -1.0
        length = math.hypot(x1 - x0, y1 - y0)
        fx += f * side * (y1 - y0) / length  # the wall's push on the gas, along its normal into the channel
        fz -= f * side * (x1 - x0) / length
    return fx, fz
