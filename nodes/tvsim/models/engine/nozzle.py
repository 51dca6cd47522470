"""Convergent-divergent exhaust nozzle with variable A8 and A9 (stations 7 -> 8 -> 9).

Throat capacity (eq 31/35): the flow the throat passes at Pt7, Tt7 through the effective
area Cd A8 C_A8e, choked when Pt7/p_amb exceeds the critical ratio; the cycle's residual is
(W7 - W_capacity)/W7, the flow form of the paper's throat static-pressure balance.

Gross thrust (eq 37): F_g = Cfg C_thR (W9 V9 + (p9 - p_amb) A9), with V9 from the real-gas
isentropic expansion to p9. Regimes: unchoked (exit at p_amb); choked with a supersonic exit
(p9 from A9/A8_eff, over- or under-expanded); and a normal shock inside the divergent
section (taken as expansion to p_amb, an upper bound, flagged). Axial and normal
components follow the effective vector angle. The arithmetic is compiled (numba,
:func:`k_nozzle_thrust`); :func:`nozzle_thrust` gives it as a :class:`NozzleResult`.
"""

from __future__ import annotations

import math

from numba import njit

from tvsim.models.engine.flowstation import FlowStation
from tvsim.models.gas.flow import flow_function, mach_from_area_ratio, pt_over_ps
from tvsim.models.gas.thermo import k_gamma, k_h, k_isentropic_t, k_r
from tvsim.models.record import record

__all__ = ["NozzleResult", "REGIMES", "throat_capacity", "k_nozzle_thrust", "nozzle_result", "nozzle_thrust"]

REGIMES = ("unchoked", "supersonic", "shock_in_nozzle")  # the regime codes of k_nozzle_thrust


@record
class NozzleResult:
    """Nozzle outputs."""

    thrust_gross_n: float  # after Cfg and C_thR
    thrust_gross_ideal_n: float
    v9_m_s: float
    p9_pa: float
    ps8_pa: float
    mach9: float
    npr: float
    regime: str  # "unchoked" | "supersonic" | "shock_in_nozzle"
    choked: bool


@njit(cache=True)
def throat_capacity(fs: FlowStation, a8_eff_m2: float, p_amb: float) -> tuple[float, bool]:
    """(mass flow the throat passes [kg/s], choked) at the given effective area (eq 35).

    Parameters
    ----------
    fs : FlowStation
        Nozzle inlet stream (station 7).
    a8_eff_m2 : float
        Effective throat area [m^2].
    p_amb : float
        Ambient static pressure [Pa].

    Returns
    -------
    tuple
        (mass flow [kg/s], choked).
    """
    g, r = k_gamma(fs.tt, fs.far), k_r(fs.far)
    npr = fs.pt / p_amb
    if npr >= pt_over_ps(1.0, g):  # the critical pressure ratio
        return a8_eff_m2 * fs.pt * flow_function(1.0, g, r) / math.sqrt(fs.tt), True
    if npr <= 1.0:
        # reversed or no flow: a linear continuation keeps the residual smooth around NPR 1
        return a8_eff_m2 * fs.pt * math.sqrt(g / r) * (npr - 1.0) / math.sqrt(fs.tt), False
    m = math.sqrt(2.0 / (g - 1.0) * (npr ** ((g - 1.0) / g) - 1.0))
    return a8_eff_m2 * fs.pt * flow_function(m, g, r) / math.sqrt(fs.tt), False


@njit(cache=True)
def _velocity(fs: FlowStation, p: float) -> float:
    """Real-gas isentropic exit velocity from Pt, Tt to static p."""
    t = k_isentropic_t(fs.tt, p / fs.pt, fs.far)
    return math.sqrt(max(2.0 * (fs.h - k_h(t, fs.far)), 0.0))


@njit(cache=True)
def k_nozzle_thrust(fs: FlowStation, a8_eff_m2: float, a9_m2: float, p_amb: float, cfg: float, c_thr: float):
    """Gross thrust and exit state (eq 37): the fields of :class:`NozzleResult`, the regime as its index in REGIMES.

    Parameters
    ----------
    fs : FlowStation
        Nozzle inlet stream (station 7).
    a8_eff_m2 : float
        Effective throat area [m^2].
    a9_m2 : float
        Exit area [m^2].
    p_amb : float
        Ambient static pressure [Pa].
    cfg : float
        Gross thrust coefficient of the undeflected nozzle [-].
    c_thr : float
        Thrust coefficient of deflection C_thR [-].

    Returns
    -------
    tuple
        The fields of :class:`NozzleResult` in order.
    """
    g = k_gamma(fs.tt, fs.far)
    npr = fs.pt / p_amb
    if npr < pt_over_ps(1.0, g):
        v = _velocity(fs, p_amb) if npr > 1.0 else 0.0
        fg = fs.w * v
        return cfg * c_thr * fg, fg, v, p_amb, p_amb, 0.0, npr, 0, False
    ps8 = fs.pt / pt_over_ps(1.0, g)
    ar = max(a9_m2 / a8_eff_m2, 1.0)
    m9 = mach_from_area_ratio(ar, g, True)
    p9 = fs.pt / pt_over_ps(m9, g)
    p_behind_shock = p9 * (1.0 + 2.0 * g / (g + 1.0) * (m9 * m9 - 1.0))
    if p_amb <= p_behind_shock:
        v = _velocity(fs, p9)
        fg = fs.w * v + (p9 - p_amb) * a9_m2
        return cfg * c_thr * fg, fg, v, p9, ps8, m9, npr, 1, True
    v = _velocity(fs, p_amb)
    fg = fs.w * v
    m9_sub = mach_from_area_ratio(ar, g, False)
    return cfg * c_thr * fg, fg, v, p_amb, ps8, m9_sub, npr, 2, True


def nozzle_result(values: tuple) -> NozzleResult:
    """The :class:`NozzleResult` of the tuple :func:`k_nozzle_thrust` returns.

    Parameters
    ----------
    values : tuple
        What :func:`k_nozzle_thrust` returns.

    Returns
    -------
    NozzleResult
    """
    fg, fg_i, v, p9, ps8, m9, npr, regime, choked = values
    return NozzleResult(fg, fg_i, v, p9, ps8, m9, npr, REGIMES[regime], bool(choked))


def nozzle_thrust(
    fs: FlowStation, a8_eff_m2: float, a9_m2: float, p_amb: float, cfg: float, c_thr: float
) -> NozzleResult:
    """Gross thrust and exit state (eq 37).

    Parameters
    ----------
    fs : FlowStation
        Nozzle inlet stream (station 7).
    a8_eff_m2 : float
        Effective throat area [m^2].
    a9_m2 : float
        Exit area [m^2].
    p_amb : float
        Ambient static pressure [Pa].
    cfg : float
        Gross thrust coefficient of the undeflected nozzle [-].
    c_thr : float
        Thrust coefficient of deflection C_thR [-].

    Returns
    -------
    NozzleResult
    """
    return nozzle_result(k_nozzle_thrust(fs, float(a8_eff_m2), float(a9_m2), float(p_amb), float(cfg), float(c_thr)))
