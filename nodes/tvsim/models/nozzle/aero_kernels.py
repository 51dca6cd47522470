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
from tvsim.models.interp import k_interp1

__all__ = ["area_mach_table", "pm_table", "k_min_section", "k_channel", "k_moc_walls", "k_subsonic_pressures",
           "k_pressures", "k_resultants", "SEPARATION_SUMMERFIELD", "SEPARATION_SCHMUCKER",
           "schmucker_ratio", "zukoski_plateau", "k_exit_thrust", "k_wall_thrust", "k_start_flow"]

_V = "float64[::1]"  # contiguous float64 vector
_M2 = "float64[:, ::1]"  # C-contiguous float64 matrix


MU_TABLE_POINTS = 4096


def pm_table(g: float) -> tuple[np.ndarray, np.ndarray]:
    """The Mach angle mu and the pressure ratio p/pt at Prandtl-Meyer angles nu = (k h)^3,
    k = 0 .. MU_TABLE_POINTS - 1, M from 1 to 10 (h in a trailing slot): lookups without a search
    for :func:`k_moc_walls` and the wall pressures (uniform in nu^(1/3), where both are smooth).

    Parameters
    ----------
    g : float
        Ratio of specific heats [-].

    Returns
    -------
    tuple of ndarray
        (mu [rad], p/pt [-]), each with the step h last.
    """
    m = 1.0 + np.geomspace(1e-8, 9.0, 6000)
    a = math.sqrt((g + 1) / (g - 1))
    b = np.sqrt(m * m - 1.0)
    nu = a * np.arctan(b / a) - np.arctan(b)
    h = nu[-1] ** (1 / 3) / (MU_TABLE_POINTS - 1)
    mach = np.interp((np.arange(MU_TABLE_POINTS) * h) ** 3, nu, m)
    mu, pr = np.empty(MU_TABLE_POINTS + 1), np.empty(MU_TABLE_POINTS + 1)
    mu[:-1] = np.arcsin(1.0 / mach)
    pr[:-1] = (1 + 0.5 * (g - 1) * mach * mach) ** (-g / (g - 1))
    mu[-1] = pr[-1] = h
    return mu, pr


@njit(f"float64(float64, {_V})", cache=True)
def _by_nu(nu: float, tab) -> float:
    """A value of the uniform nu^(1/3) tables of :func:`pm_table` (mu, p/pt) at Prandtl-Meyer angle nu."""
    n = tab.size - 1
    x = np.cbrt(max(nu, 0.0)) / tab[n]
    k = min(int(x), n - 2)
    f = x - k
    return tab[k] + f * (tab[k + 1] - tab[k])


def area_mach_table(g: float, supersonic: bool) -> tuple[np.ndarray, np.ndarray]:
    """(A/A*, M) on one branch, dense in log(A/A* - 1), ascending in A/A*.

    Parameters
    ----------
    g : float
        Ratio of specific heats [-].
    supersonic : bool
        The supersonic branch (else subsonic).

    Returns
    -------
    tuple of ndarray
        (A/A* [-], M [-]).
    """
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


@njit(f"float64(float64, float64, boolean, {_V}, {_V})", cache=True)
def _m_from_area(ar: float, g: float, supersonic: bool, tab_ar, tab_m) -> float:
    """A/A* -> Mach on one branch: table interpolation, then one Newton step."""
    if ar <= 1.0 + 1e-12:
        return 1.0
    m = k_interp1(ar, tab_ar, tab_m)  # np.interp's bits without its arrays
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
    """Minimum distance of either divergent wall's points to the other wall (the channel's minimum height).

    Parameters
    ----------
    dux, duy : float
        Throat hinge D of the upper side (x, y) [m].
    dlx, dly : float
        Throat hinge D of the lower side (x, y) [m].
    pux, puy : float
        Exit point P of the upper divergent flap (x, y) [m].
    plx, ply : float
        Exit point P of the lower divergent flap (x, y) [m].
    fd : ndarray
        Fractions along the divergent flaps (0 at D, 1 at P) of the wall points [-].

    Returns
    -------
    float
        The minimum height [m].
    """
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
    """Channel heights along the convergent (hinges E to D) and divergent (D to exit) flaps [m].

    Parameters
    ----------
    dux, duy : float
        Throat hinge D of the upper side (x, y) [m].
    dlx, dly : float
        Throat hinge D of the lower side (x, y) [m].
    pux, puy : float
        Exit point P of the upper divergent flap (x, y) [m].
    plx, ply : float
        Exit point P of the lower divergent flap (x, y) [m].
    e_half : float
        Half height of the channel at the convergent hinges E [m].
    fc : ndarray
        Fractions along the convergent flaps (0 at E, 1 at D) of the wall points [-].
    fd : ndarray
        Fractions along the divergent flaps (0 at D, 1 at P) of the wall points [-].

    Returns
    -------
    tuple of ndarray
        (convergent heights, divergent heights) [m].
    """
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


SEPARATION_SUMMERFIELD = 0
SEPARATION_SCHMUCKER = 1
SCHMUCKER_MIN_MACH = 1.33  # below it the criterion's ratio is held (Nussdorfer's onset of turbulent separation)


@njit("float64(float64, float64, float64)", cache=True)
def _wall_mach(p: float, pt: float, g: float) -> float:
    """The isentropic Mach number of the wall static pressure ``p`` under ``pt``."""
    return math.sqrt(max(2.0 / (g - 1.0) * ((pt / max(p, 1e-9)) ** ((g - 1.0) / g) - 1.0), 0.0))


@njit("float64(float64)", cache=True)
def schmucker_ratio(m: float) -> float:
    """Schmucker's (1973) separation pressure ratio p_sep / p_amb at the wall Mach number ``m`` (held at its
    M = 1.33 value below that).

    Parameters
    ----------
    m : float
        Wall Mach number at separation [-].

    Returns
    -------
    float
        p_sep / p_amb [-].
    """
    return (1.88 * max(m, SCHMUCKER_MIN_MACH) - 1.0) ** -0.64


@njit("float64(float64)", cache=True)
def zukoski_plateau(m: float) -> float:
    """Zukoski's (1967) plateau pressure of a turbulent separation over the pressure at separation, at
    the Mach number ``m`` there: 1 + m / 2.

    Parameters
    ----------
    m : float
        Mach number at separation [-].

    Returns
    -------
    float
        p_plateau / p_sep [-].
    """
    return 1.0 + 0.5 * m


@njit("int64(float64[::1], int64, float64, float64, float64, float64, float64[::1])", cache=True)
def _separate(p, mode: int, k_sep: float, p_amb: float, pt: float, g: float, fd) -> int:
    """Wall separation of the pressures ``p`` at the flap fractions ``fd``; returns the index or -1.

    Summerfield (``mode`` 0): from the first point below ``k_sep`` on, the wall sees p_amb.
    Schmucker (1): the wall separates at the first supersonic point where p_amb / p > (1.88 M - 1)^0.64,
    M its isentropic Mach number (Schmucker 1973), the ratio held at its M = 1.33 value below that
    (a turbulent layer separates from about M 1.33 on, Nussdorfer 1956; a subsonic wall, as in a
    compression pocket, does not separate by it); behind it the separated wall takes the plateau
    p_sep (1 + M/2) (Zukoski 1967), at most p_amb, and recovers linearly to p_amb at the flap's
    end (the additional rise between separation and outlet of Herbert & Herd 1964).
    """
    for i in range(p.size):
        if mode == 0:
            sep = p[i] < k_sep
        else:
            m = _wall_mach(p[i], pt, g)
            sep = m >= 1.0 and p[i] < schmucker_ratio(m) * p_amb
        if sep:
            p_plat = p_amb if mode == 0 else min(p[i] * zukoski_plateau(_wall_mach(p[i], pt, g)), p_amb)
            span = max(fd[p.size - 1] - fd[i], 1e-12)
            for j in range(i, p.size):
                p[j] = p_plat + (p_amb - p_plat) * (fd[j] - fd[i]) / span
            return i
    return -1


_MAX_ROWS = 6000


@njit("UniTuple(float64, 2)(float64, float64, float64, float64, float64, float64)", cache=True)
def _cross(xa: float, ya: float, sa: float, xb: float, yb: float, sb: float):
    """Intersection of the lines through a with slope sa and through b with slope sb (a if parallel)."""
    if abs(sa - sb) < 1e-12:
        return xa, ya
    x = (yb - ya + sa * xa - sb * xb) / (sa - sb)
    return x, ya + sa * (x - xa)


@njit(f"Tuple((float64, float64, float64, float64, float64, int64))(float64, float64, float64, float64, float64, "
      f"float64, float64, float64, float64, float64, {_V})", cache=True)
def _wall_point(x: float, y: float, th: float, nu: float, mu: float, sgn: float, tw: float, x0: float, y0: float,
                length: float, tab_mu):
    """Where the characteristic from a point meets a straight wall through (x0, y0) at angle ``tw``:
    sgn +1 the upper wall (C+, theta - nu kept), -1 the lower (C-, theta + nu kept).
    Returns (x, y, nu, mu, fraction along the wall, 1 if clamped at Mach 1 else 0)."""
    v = nu + sgn * (tw - th)
    clamped = 0
    if v < 0.0:
        v, clamped = 0.0, 1
    mw = _by_nu(v, tab_mu)
    xw, yw = _cross(x, y, math.tan(0.5 * (th + sgn * mu + tw + sgn * mw)), x0, y0, math.tan(tw))
    return xw, yw, v, mw, ((xw - x0) * math.cos(tw) + (yw - y0) * math.sin(tw)) / length, clamped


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


@njit(f"UniTuple(float64, 4)(float64, float64, float64, float64, float64, float64, float64, float64, float64, "
      f"float64, {_V}, {_V}, float64, float64, float64, float64, float64, float64, float64, float64, {_V}, {_V})",
      cache=True)
def k_start_flow(dux: float, duy: float, dlx: float, dly: float, pux: float, puy: float, plx: float, ply: float,
                 e_half: float, width: float, p_conv, s_c, pt: float, tt: float, g: float, r: float, w_flow: float,
                 p_amb: float, c_a8e: float, m_min: float, sup_ar, sup_m):
    """The start flow of :func:`k_moc_walls` on the throat line: (th_c, th0, M0, V0).

    th_c: the direction the convergent section gives the flow, its lateral momentum
    W V0 sin th_c being the lateral force of the convergent walls' gauge pressures ``p_conv``
    (both walls, integrated over the stations ``s_c`` as :func:`k_resultants` does) less that of the line's own gauge
    pressure (on a line that tilts once the throat has moved). th0: th_c, or the direction of a
    divergent flap turned into it. M0: the Mach number that passes W7 through the line at th0
    (the supersonic one of its flow area over A8 C_A8e, at least ``m_min``). Two fixed-point
    passes (direction and Mach depend on each other weakly).

    Parameters
    ----------
    dux, duy : float
        Throat hinge D of the upper side (x, y) [m].
    dlx, dly : float
        Throat hinge D of the lower side (x, y) [m].
    pux, puy : float
        Exit point P of the upper divergent flap (x, y) [m].
    plx, ply : float
        Exit point P of the lower divergent flap (x, y) [m].
    e_half : float
        Half height of the channel at the convergent hinges E [m].
    width : float
        Channel width [m].
    p_conv : ndarray
        Convergent wall pressures [Pa], upper then lower.
    s_c : ndarray
        Positions of those points along the flap [m].
    pt : float
        Inlet total pressure [Pa].
    tt : float
        Inlet total temperature [K].
    g : float
        Ratio of specific heats [-].
    r : float
        Gas constant [J/(kg K)].
    w_flow : float
        Mass flow [kg/s].
    p_amb : float
        Ambient static pressure [Pa].
    c_a8e : float
        The pose's C_A8e [-].
    m_min : float
        Smallest start Mach number [-].
    sup_ar, sup_m : ndarray
        The supersonic (A/A*, M) table of :func:`area_mach_table`.

    Returns
    -------
    tuple of float
        (th_c [rad], th0 [rad], M0 [-], V0 [m/s]).
    """
    twu = math.atan2(puy - duy, pux - dux)
    twl = math.atan2(ply - dly, plx - dlx)
    pe = width * _moments(p_conv - p_amb, s_c)[0]
    fz_conv = pe * (dlx / math.hypot(dlx, dly + e_half) - dux / math.hypot(dux, duy - e_half))  # as k_wall_thrust's
    th_n = math.atan2(-(dux - dlx), duy - dly)  # the throat line's normal, downstream
    a_line = math.hypot(dux - dlx, duy - dly) * width
    th = min(max(0.0, twl), twu)
    th_c = m0 = v0 = 0.0
    for _ in range(2):
        m0 = max(m_min, _m_from_area(max(math.cos(th - th_n) / c_a8e, 1.0), g, True, sup_ar, sup_m))
        v0 = m0 * math.sqrt(g * r * tt / (1 + 0.5 * (g - 1) * m0 * m0))
        lateral = fz_conv - (pt / pt_over_ps(m0, g) - p_amb) * a_line * math.sin(th_n)
        th_c = math.asin(min(max(lateral / (w_flow * v0), -1.0), 1.0))
        th = min(max(th_c, twl), twu)
    return th_c, th, m0, v0


@njit(f"Tuple(({_M2}, {_M2}, {_M2}, {_M2}, {_M2}, int64))(float64, float64, float64, float64, float64, float64, "
      f"float64, float64, int64, float64, {_V})", cache=True)
def _moc_start_line(dlx: float, dly: float, dux: float, duy: float, th0: float, nu0: float, twl: float, twu: float,
                    n: int, rays_per_rad: float, tab_mu):
    """The two rows of point arrays (x, y, theta, nu, mu) of :func:`k_moc_walls`, row 0 holding its start
    line, lower wall first: the lower wall's fan at D_l (if it turns away), ``n`` uniform points on
    D_l-D_u, the upper fan at D_u. Returns the arrays and the number of points."""
    cap = n + 2 * int(rays_per_rad * math.pi + 2) + 8
    xs = np.empty((2, cap))
    ys = np.empty((2, cap))
    th = np.empty((2, cap))
    nu = np.empty((2, cap))
    mu = np.empty((2, cap))
    k = 0
    turn_l = th0 - twl  # lower fan at D_l (C+ rays; theta + nu constant across), most turned ray first
    if turn_l > 1e-12:
        nr = max(2, int(turn_l * rays_per_rad) + 1)
        for j in range(nr, 0, -1):
            xs[0, k], ys[0, k], th[0, k], nu[0, k] = dlx, dly, th0 - turn_l * j / nr, nu0 + turn_l * j / nr
            k += 1
    for i in range(n):
        e = i / (n - 1)
        xs[0, k], ys[0, k], th[0, k], nu[0, k] = dlx + e * (dux - dlx), dly + e * (duy - dly), th0, nu0
        k += 1
    turn_u = twu - th0
    if turn_u > 1e-12:
        nr = max(2, int(turn_u * rays_per_rad) + 1)
        for j in range(1, nr + 1):
            xs[0, k], ys[0, k], th[0, k], nu[0, k] = dux, duy, th0 + turn_u * j / nr, nu0 + turn_u * j / nr
            k += 1
    for i in range(k):
        mu[0, i] = _by_nu(nu[0, i], tab_mu)
    return xs, ys, th, nu, mu, k


@njit(f"UniTuple(int64, 2)({_M2}, {_M2}, {_M2}, {_M2}, {_M2}, int64, int64, int64, int64, float64, float64, float64, "
      f"float64, float64, {_V}, {_V}, {_V}, int64)", cache=True)
def _moc_wall(xs, ys, th, nu, mu, c: int, j: int, o: int, m: int, sgn: float, tw: float, x0: float, y0: float,
              length: float, tab_mu, rec_f, rec_nu, n_rec: int):
    """Point ``m`` of row ``o`` on a wall (:func:`_wall_point` from point ``j`` of row ``c``), recorded in
    (``rec_f``, ``rec_nu``) if it lies further along the wall than the last record. Returns (records, clamped)."""
    x, y, v, mw, f, cl = _wall_point(xs[c, j], ys[c, j], th[c, j], nu[c, j], mu[c, j], sgn, tw, x0, y0, length, tab_mu)
    xs[o, m], ys[o, m], th[o, m], nu[o, m], mu[o, m] = x, y, tw, v, mw
    if f > rec_f[n_rec - 1]:
        rec_f[n_rec], rec_nu[n_rec] = f, v
        n_rec += 1
    return n_rec, cl


@njit(f"UniTuple(int64, 2)({_M2}, {_M2}, {_M2}, {_M2}, {_M2}, int64, int64, int64, int64, {_V})", cache=True)
def _moc_interior(xs, ys, th, nu, mu, c: int, o: int, m: int, size: int, tab_mu):
    """The interior points of the next row ``o`` from the ``size`` points of row ``c``, from index ``m``
    on: each where the C+ characteristic of a point (a) meets the C- one of the point above it (b).
    Returns (the next free index, points clamped to the sonic state)."""
    clamps = 0
    for i in range(size - 1):
        kp = th[c, i] - nu[c, i]
        km = th[c, i + 1] + nu[c, i + 1]
        t = 0.5 * (km + kp)
        v = 0.5 * (km - kp)
        if v < 0.0:
            v, clamps = 0.0, clamps + 1
        mn = _by_nu(v, tab_mu)
        sp = math.tan(0.5 * (th[c, i] + mu[c, i] + t + mn))
        sm = math.tan(0.5 * (th[c, i + 1] - mu[c, i + 1] + t - mn))
        x, y = _cross(xs[c, i], ys[c, i], sp, xs[c, i + 1], ys[c, i + 1], sm)
        xs[o, m], ys[o, m], th[o, m], nu[o, m], mu[o, m] = x, y, t, v, mn
        m += 1
    return m, clamps


@njit(f"Tuple((float64[::1], float64[::1], int64))(float64, float64, float64, float64, float64, float64, float64, "
      f"float64, float64, float64, float64, int64, float64, {_V}, {_V})", cache=True)
def k_moc_walls(dlx: float, dly: float, dux: float, duy: float, plx: float, ply: float, pux: float, puy: float,
                g: float, th0: float, m0: float, n: int, rays_per_rad: float, fd, tab_mu):
    """Prandtl-Meyer angle on the upper and lower divergent walls at the fractions ``fd``: a planar
    method of characteristics from the throat line D_l-D_u to past the exit.

    Start: uniform flow on the throat line at the angle ``th0`` and Mach number ``m0`` (the
    start state of :meth:`NozzleAero.start_flow`, which turns it parallel to a divergent flap
    that is turned into it). A flap turned away from the start flow begins with a centred
    Prandtl-Meyer fan of about ``rays_per_rad`` rays per radian. Homentropic, so theta and nu
    follow from the Riemann invariants (C-: theta + nu, C+: theta - nu), the positions from
    averaged characteristic slopes; a wall point takes its wall's angle. Should an interior or
    wall point come out below Mach 1 it keeps the sonic state (counted, none in the envelope).

    Parameters
    ----------
    dlx, dly : float
        Throat hinge D of the lower side (x, y) [m].
    dux, duy : float
        Throat hinge D of the upper side (x, y) [m].
    plx, ply : float
        Exit point P of the lower divergent flap (x, y) [m].
    pux, puy : float
        Exit point P of the upper divergent flap (x, y) [m].
    g : float
        Ratio of specific heats [-].
    th0 : float
        Start flow angle [rad].
    m0 : float
        Start Mach number [-].
    n : int
        Points on the throat line.
    rays_per_rad : float
        Rays per radian of a centred fan.
    fd : ndarray
        Fractions along the divergent flaps (0 at D, 1 at P) of the wall points [-].
    tab_mu : ndarray
        The mu table of :func:`pm_table`.

    Returns
    -------
    tuple
        (nu on the upper wall [rad], nu on the lower wall [rad], points clamped to sonic).
    """
    twu = math.atan2(puy - duy, pux - dux)
    twl = math.atan2(ply - dly, plx - dlx)
    lu = math.hypot(pux - dux, puy - duy)
    ll = math.hypot(plx - dlx, ply - dly)
    nu0 = _pm(m0, g)
    x_end = max(pux, plx)
    c = 0
    xs, ys, th, nu, mu, size = _moc_start_line(dlx, dly, dux, duy, th0, nu0, twl, twu, n, rays_per_rad, tab_mu)
    # wall records (fraction along the flap, nu), monotonic in the fraction
    rec = np.empty((4, _MAX_ROWS + 2))
    rec_fu, rec_nu_u, rec_fl, rec_nu_l = rec[0], rec[1], rec[2], rec[3]
    rec_fu[0], rec_nu_u[0] = 0.0, nu[c, size - 1]
    rec_fl[0], rec_nu_l[0] = 0.0, nu[c, 0]
    nu_n, nl_n = 1, 1
    clamps = 0
    walls_next = False  # the row just built has wall points at both ends; the next one is interior only
    for _row in range(_MAX_ROWS):
        if size < 2 or (rec_fu[nu_n - 1] > 1.0 and rec_fl[nl_n - 1] > 1.0):
            break
        o = 1 - c
        m = 0
        if walls_next:  # lower wall point from the lowest point's C- characteristic
            nl_n, cl = _moc_wall(xs, ys, th, nu, mu, c, 0, o, m, -1.0, twl, dlx, dly, ll, tab_mu, rec_fl, rec_nu_l, nl_n)
            m, clamps = m + 1, clamps + cl
        m, cl = _moc_interior(xs, ys, th, nu, mu, c, o, m, size, tab_mu)
        clamps += cl
        if walls_next:  # upper wall point from the highest point's C+ characteristic
            nu_n, cl = _moc_wall(xs, ys, th, nu, mu, c, size - 1, o, m, 1.0, twu, dux, duy, lu, tab_mu, rec_fu, rec_nu_u, nu_n)
            m, clamps = m + 1, clamps + cl
        c, size = o, m
        walls_next = not walls_next
        if np.min(xs[c, :size]) > x_end:  # every characteristic is past the exit
            break
    return np.interp(fd, rec_fu[:nu_n], rec_nu_u[:nu_n]), np.interp(fd, rec_fl[:nl_n], rec_nu_l[:nl_n]), clamps


@njit(f"float64[::1]({_V}, float64, float64, float64, float64, {_V}, {_V})", cache=True)
def k_subsonic_pressures(h, width: float, a_star: float, pt: float, g: float, sub_ar, sub_m):
    """Wall static pressures of quasi-1D subsonic flow in channel heights ``h`` (A/A*, subsonic branch).

    Parameters
    ----------
    h : ndarray
        Channel heights [m].
    width : float
        Channel width [m].
    a_star : float
        Sonic area [m^2].
    pt : float
        Inlet total pressure [Pa].
    g : float
        Ratio of specific heats [-].
    sub_ar, sub_m : ndarray
        The subsonic (A/A*, M) table of :func:`area_mach_table`.

    Returns
    -------
    ndarray
        Wall static pressures [Pa].
    """
    p = np.empty(h.size)
    for i in range(h.size):
        p[i] = pt / pt_over_ps(_m_from_area(max(h[i] * width / a_star, 1.0), g, False, sub_ar, sub_m), g)
    return p


@njit(f"Tuple((float64[::1], float64[::1], boolean, boolean))({_V}, {_V}, float64, float64, float64, float64, boolean, "
      f"{_V}, {_V}, float64, float64, float64, int64, float64, float64, {_V}, {_V}, {_V})", cache=True)
def k_pressures(h_div, fd, width: float, a_star: float, pt: float, g: float, choked: bool, nu_u, nu_l,
                dp_u: float, dp_l: float, pocket_f: float, sep_mode: int, k_sep: float, p_amb: float, sub_ar, sub_m, pm_pr):
    """Divergent wall static pressures, upper and lower, and their separation flags.

    Choked: the Prandtl-Meyer angles of :func:`k_moc_walls`, plus the pressure of the compression
    pocket (``dp_u``/``dp_l`` at the hinge, falling linearly to 0 at the fraction ``pocket_f``).
    Unchoked: subsonic diffusion. Then separation by the criterion ``sep_mode`` (:func:`_separate`).

    Parameters
    ----------
    h_div : ndarray
        Divergent channel heights [m].
    fd : ndarray
        Fractions along the divergent flaps (0 at D, 1 at P) of the wall points [-].
    width : float
        Channel width [m].
    a_star : float
        Sonic area [m^2].
    pt : float
        Inlet total pressure [Pa].
    g : float
        Ratio of specific heats [-].
    choked : bool
        The throat is choked.
    nu_u, nu_l : ndarray
        Prandtl-Meyer angles on the upper and lower walls [rad] (:func:`k_moc_walls`).
    dp_u, dp_l : float
        Compression-pocket pressure at the upper and lower hinge [Pa].
    pocket_f : float
        Fraction of the flap the pocket spans [-].
    sep_mode : int
        Separation criterion (SEPARATION_SUMMERFIELD or SEPARATION_SCHMUCKER).
    k_sep : float
        Summerfield's p_sep / p_amb [-].
    p_amb : float
        Ambient static pressure [Pa].
    sub_ar, sub_m : ndarray
        The subsonic (A/A*, M) table of :func:`area_mach_table`.
    pm_pr : ndarray
        The p/pt table of :func:`pm_table`.

    Returns
    -------
    tuple
        (upper pressures [Pa], lower pressures [Pa], upper separated, lower separated).
    """
    if choked:
        p_u = np.empty(h_div.size)
        p_l = np.empty(h_div.size)
        for i in range(h_div.size):
            w = max(0.0, 1.0 - fd[i] / pocket_f)
            p_u[i] = pt * _by_nu(nu_u[i], pm_pr) + dp_u * w
            p_l[i] = pt * _by_nu(nu_l[i], pm_pr) + dp_l * w
    else:
        p_u = k_subsonic_pressures(h_div, width, a_star, pt, g, sub_ar, sub_m)
        p_l = p_u.copy()
    sep_u = _separate(p_u, sep_mode, k_sep, p_amb, pt, g, fd) >= 0
    sep_l = _separate(p_l, sep_mode, k_sep, p_amb, pt, g, fd) >= 0
    return p_u, p_l, sep_u, sep_l


@njit(f"UniTuple(float64, 8)({_V}, {_V}, {_V}, {_V}, {_V}, {_V}, float64, float64)", cache=True)
def k_resultants(p_cu, p_cl, p_u, p_l, s_c, s_d, width: float, p_amb: float):
    """P_E and X_E on the upper and lower convergent flaps (eq 23), F and X_C on the upper and lower
    divergent flaps (eq 21-22): (P_E,u, X_E,u, P_E,l, X_E,l, F_u, X_C,u, F_l, X_C,l).

    Parameters
    ----------
    p_cu, p_cl : ndarray
        Convergent wall pressures, upper and lower [Pa].
    p_u, p_l : ndarray
        Divergent wall pressures, upper and lower [Pa].
    s_c : ndarray
        Positions along a convergent flap [m].
    s_d : ndarray
        Positions along a divergent flap [m].
    width : float
        Channel width [m].
    p_amb : float
        Ambient static pressure [Pa].

    Returns
    -------
    tuple of float
        The eight resultants [N] and centres [m].
    """
    out = np.zeros(8)
    for j, (p, s) in enumerate(((p_cu, s_c), (p_cl, s_c), (p_u, s_d), (p_l, s_d))):
        f, fs = _moments(p - p_amb, s)
        out[2 * j] = width * f
        out[2 * j + 1] = fs / f if f != 0 else 0.0
    return out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7]


@njit(f"UniTuple(float64, 2)(float64, float64, float64, float64, float64, float64, {_V}, float64, float64, float64, "
      "float64, float64, float64, float64)", cache=True)
def k_exit_thrust(p_up: float, p_lo: float, ups_u: float, ups_l: float, seg_x: float, seg_y: float, fe, width: float,
                  pt: float, tt: float, g: float, r: float, w_flow: float, p_amb: float):
    """Eq 17 over the exit segment (lower to upper exit point): (F_x, F_z jet side with z up), a check.

    Pressure linear across the exit, flow direction linear from wall to wall, velocity from
    the isentropic expansion to the local pressure, mass flux renormalised to the throat flow.

    Parameters
    ----------
    p_up, p_lo : float
        Static pressure at the upper and lower exit point [Pa].
    ups_u, ups_l : float
        Flow angle at the upper and lower wall [rad].
    seg_x, seg_y : float
        The exit segment, lower to upper exit point [m].
    fe : ndarray
        Fractions across the segment [-].
    width : float
        Channel width [m].
    pt : float
        Inlet total pressure [Pa].
    tt : float
        Inlet total temperature [K].
    g : float
        Ratio of specific heats [-].
    r : float
        Gas constant [J/(kg K)].
    w_flow : float
        Mass flow [kg/s].
    p_amb : float
        Ambient static pressure [Pa].

    Returns
    -------
    tuple of float
        (F_x, F_z) [N].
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
    return fx, fz


@njit("UniTuple(float64, 2)(float64, float64, float64, float64, float64, float64, float64, float64, float64, float64, "
      "float64, float64, float64, float64, float64, float64, float64, float64, float64, float64, float64)", cache=True)
def k_wall_thrust(pe_u: float, pe_l: float, f_u: float, f_l: float, e_half: float, dux: float, duy: float, dlx: float,
                  dly: float,
                  pux: float, puy: float, plx: float, ply: float, h7: float, width: float, pt: float, tt: float, g: float,
                  r: float, w_flow: float, p_amb: float):
    """(F_x, F_z) [N] by the momentum theorem: station-7 stream thrust plus the walls' gauge pressure forces.

    ``pe_u``, ``pe_l``, ``f_u``, ``f_l`` are the flap resultants of :func:`k_resultants`, each
    acting along its flap's normal into the channel. The control volume is bounded by station 7
    (height H7, axial flow), the four flaps and the exit; the side walls are parallel and add
    nothing. Eq 17's exit-plane integral equals it for any flow that satisfies the momentum
    equation with these wall pressures: the thrust of the load model.

    Parameters
    ----------
    pe_u, pe_l : float
        Convergent flap resultants, upper and lower [N].
    f_u, f_l : float
        Divergent flap resultants, upper and lower [N].
    e_half : float
        Half height of the channel at the convergent hinges E [m].
    dux, duy : float
        Throat hinge D of the upper side (x, y) [m].
    dlx, dly : float
        Throat hinge D of the lower side (x, y) [m].
    pux, puy : float
        Exit point P of the upper divergent flap (x, y) [m].
    plx, ply : float
        Exit point P of the lower divergent flap (x, y) [m].
    h7 : float
        Channel height at station 7 [m].
    width : float
        Channel width [m].
    pt : float
        Inlet total pressure [Pa].
    tt : float
        Inlet total temperature [K].
    g : float
        Ratio of specific heats [-].
    r : float
        Gas constant [J/(kg K)].
    w_flow : float
        Mass flow [kg/s].
    p_amb : float
        Ambient static pressure [Pa].

    Returns
    -------
    tuple of float
        (F_x, F_z) [N].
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
            x0, y0, x1, y1, f, side = 0.0, e_half, dux, duy, pe_u, 1.0
        elif j == 1:
            x0, y0, x1, y1, f, side = 0.0, -e_half, dlx, dly, pe_l, -1.0
        elif j == 2:
            x0, y0, x1, y1, f, side = dux, duy, pux, puy, f_u, 1.0
        else:
            x0, y0, x1, y1, f, side = dlx, dly, plx, ply, f_l, -1.0
        length = math.hypot(x1 - x0, y1 - y0)
        fx += f * side * (y1 - y0) / length  # the wall's push on the gas, along its normal into the channel
        fz -= f * side * (x1 - x0) / length
    return fx, fz
