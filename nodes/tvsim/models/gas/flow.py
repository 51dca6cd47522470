"""One-dimensional gas dynamics at a local ratio of specific heats.

Total/static ratios, the mass-flow function, the gas-dynamic function q(lambda) the
paper's eq 35 uses, area-Mach relations and the impulse function. The ratio of specific
heats ``g`` is passed in (evaluated by the caller from :mod:`thermo` at the local state),
which is the usual gas-dynamic-function practice of component-level engine models.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = [
    "tt_over_ts",
    "pt_over_ps",
    "flow_function",
    "flow_function_max",
    "mach_from_flow_function",
    "area_ratio",
    "mach_from_area_ratio",
    "lambda_from_mach",
    "mach_from_lambda",
    "q_lambda",
    "impulse_mach",
    "k_mach_from_ff",
]


# The scalar functions the engine's Newton loops call thousands of times per step are compiled
# (numba) with one explicit signature each, compiled or loaded from the cache at import: calls
# with ints, numpy scalars or bools are converted, never compiled anew mid-run.


@njit("float64(float64, float64)", cache=True)
def tt_over_ts(mach: float, g: float) -> float:
    """Tt/T [-].

    Parameters
    ----------
    mach : float
        Mach number [-].
    g : float
        Ratio of specific heats [-].

    Returns
    -------
    float
        Tt/T [-].
    """
    return 1.0 + 0.5 * (g - 1.0) * mach * mach


@njit("float64(float64, float64)", cache=True)
def pt_over_ps(mach: float, g: float) -> float:
    """Pt/p [-].

    Parameters
    ----------
    mach : float
        Mach number [-].
    g : float
        Ratio of specific heats [-].

    Returns
    -------
    float
        Pt/p [-].
    """
    return tt_over_ts(mach, g) ** (g / (g - 1.0))


@njit("float64(float64, float64, float64)", cache=True)
def flow_function(mach: float, g: float, r: float) -> float:
    """W sqrt(Tt) / (Pt A) [kg K^0.5/(N s)] at Mach ``mach``.

    Parameters
    ----------
    mach : float
        Mach number [-].
    g : float
        Ratio of specific heats [-].
    r : float
        Gas constant [J/(kg K)].

    Returns
    -------
    float
        W sqrt(Tt) / (Pt A) [kg K^0.5/(N s)].
    """
    return math.sqrt(g / r) * mach * tt_over_ts(mach, g) ** (-(g + 1.0) / (2.0 * (g - 1.0)))


@njit("float64(float64, float64)", cache=True)
def flow_function_max(g: float, r: float) -> float:
    """The choked (Mach 1) flow function.

    Parameters
    ----------
    g : float
        Ratio of specific heats [-].
    r : float
        Gas constant [J/(kg K)].

    Returns
    -------
    float
        The flow function at Mach 1 [kg K^0.5/(N s)].
    """
    return flow_function(1.0, g, r)


def mach_from_flow_function(ff: float, g: float, r: float, supersonic: bool = False) -> tuple[float, bool]:
    """Mach with flow function ``ff``; returns (mach, choked).

    Above the choked value the result is Mach 1 with ``choked`` True (never NaN).

    Parameters
    ----------
    ff : float
        Flow function W sqrt(Tt) / (Pt A) [kg K^0.5/(N s)].
    g : float
        Ratio of specific heats [-].
    r : float
        Gas constant [J/(kg K)].
    supersonic : bool, optional
        The supersonic branch (else subsonic).

    Returns
    -------
    tuple
        (Mach [-], whether ``ff`` is at or above the choked value).
    """
    return k_mach_from_ff(ff, g, r, supersonic)


@njit("Tuple((float64, boolean))(float64, float64, float64, boolean)", cache=True)
def k_mach_from_ff(ff: float, g: float, r: float, supersonic: bool) -> tuple[float, bool]:
    """Newton on the flow function, on the chosen branch.

    Parameters
    ----------
    ff : float
        Flow function [kg K^0.5/(N s)].
    g : float
        Ratio of specific heats [-].
    r : float
        Gas constant [J/(kg K)].
    supersonic : bool
        The supersonic branch (else subsonic).

    Returns
    -------
    tuple
        (Mach [-], choked).
    """
    fmax = flow_function_max(g, r)
    if ff >= fmax:
        return 1.0, True
    if ff <= 0.0:
        return 0.0, False
    m = 2.0 if supersonic else min(0.999, ff / fmax)
    for _ in range(50):
        f = flow_function(m, g, r)
        # d(ff)/dM = ff * (1 - M^2) / (M (1 + (g-1)/2 M^2))
        df = f * (1.0 - m * m) / (m * tt_over_ts(m, g))
        step = (f - ff) / df
        m_new = m - step
        if supersonic:
            m_new = max(m_new, 1.0 + 1e-9)
        else:
            m_new = min(max(m_new, 1e-9), 1.0 - 1e-12)
        if abs(m_new - m) < 1e-12:
            return m_new, False
        m = m_new
    return m, False


@njit("float64(float64, float64)", cache=True)
def area_ratio(mach: float, g: float) -> float:
    """A/A* [-] at Mach ``mach``.

    Parameters
    ----------
    mach : float
        Mach number [-].
    g : float
        Ratio of specific heats [-].

    Returns
    -------
    float
        A/A* [-].
    """
    return flow_function(1.0, g, 1.0) / flow_function(mach, g, 1.0)


@njit("float64(float64, float64, boolean)", cache=True)
def mach_from_area_ratio(ar: float, g: float, supersonic: bool) -> float:
    """Mach with A/A* = ``ar`` (>= 1) on the chosen branch.

    Parameters
    ----------
    ar : float
        A/A* [-], at least 1.
    g : float
        Ratio of specific heats [-].
    supersonic : bool
        The supersonic branch (else subsonic).

    Returns
    -------
    float
        Mach [-].
    """
    if ar <= 1.0:
        return 1.0
    m, _ = k_mach_from_ff(flow_function(1.0, g, 1.0) / ar, g, 1.0, supersonic)
    return m


def lambda_from_mach(mach: float, g: float) -> float:
    """Velocity coefficient lambda = V / a_cr [-].

    Parameters
    ----------
    mach : float
        Mach number [-].
    g : float
        Ratio of specific heats [-].

    Returns
    -------
    float
        lambda [-].
    """
    return math.sqrt((g + 1.0) / 2.0 * mach * mach / tt_over_ts(mach, g))


def mach_from_lambda(lam: float, g: float) -> float:
    """Mach from the velocity coefficient.

    Parameters
    ----------
    lam : float
        Velocity coefficient V / a_cr [-].
    g : float
        Ratio of specific heats [-].

    Returns
    -------
    float
        Mach [-].
    """
    lam2 = lam * lam
    return math.sqrt(2.0 / (g + 1.0) * lam2 / (1.0 - (g - 1.0) / (g + 1.0) * lam2))


def q_lambda(lam: float, g: float) -> float:
    """Gas-dynamic flow function q(lambda) = (rho V)/(rho V)_cr [-] (eq 35).

    Parameters
    ----------
    lam : float
        Velocity coefficient V / a_cr [-].
    g : float
        Ratio of specific heats [-].

    Returns
    -------
    float
        q(lambda) [-].
    """
    return lam * ((g + 1.0) / 2.0) ** (1.0 / (g - 1.0)) * (1.0 - (g - 1.0) / (g + 1.0) * lam * lam) ** (1.0 / (g - 1.0))


@njit("float64(float64, float64, float64, float64)", cache=True)
def impulse_mach(imp_per_w: float, tt: float, g: float, r: float) -> float:
    """Subsonic Mach with impulse per unit mass flow (p A + W V)/W = ``imp_per_w`` [m/s].

    (pA + WV)/W = sqrt(r Tt/g) (1 + g M^2) / (M sqrt(1 + (g-1)/2 M^2)); squaring gives a
    quadratic in u = M^2: (g^2 - K (g-1)/2) u^2 + (2 g - K) u + 1 = 0 with
    K = (imp_per_w)^2 g / (r Tt). The smaller positive root is the subsonic one; values
    below the Mach-1 minimum of the impulse return Mach 1.

    Parameters
    ----------
    imp_per_w : float
        Impulse per unit mass flow (p A + W V) / W [m/s].
    tt : float
        Total temperature [K].
    g : float
        Ratio of specific heats [-].
    r : float
        Gas constant [J/(kg K)].

    Returns
    -------
    float
        Subsonic Mach [-].
    """
    k = imp_per_w * imp_per_w * g / (r * tt)
    a = g * g - 0.5 * k * (g - 1.0)
    b = 2.0 * g - k
    disc = b * b - 4.0 * a
    if disc <= 0.0:
        return 1.0
    root = math.sqrt(disc)
    # roots u = (-b -/+ root)/(2a); the subsonic one is 2/(-b + root) (stable form)
    u = 2.0 / (-b + root) if (-b + root) > 0.0 else 1.0
    return min(math.sqrt(u), 1.0)
