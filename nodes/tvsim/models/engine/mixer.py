"""Mixer: core (6) and bypass (16) streams to one (64), at constant area.

Off-design the static pressures at the two inlets must match (eq 30). Each inlet's static
pressure comes from its flow function at the design area; a stream that would exceed
choking is held at Mach 1 with its static pressure scaled by ff_max/ff, so the residual
stays continuous and monotone. The mixed-out state conserves mass, energy and impulse
(p A + W V) over the constant total area (momentum mixing). Compiled (numba).
"""

from __future__ import annotations

import math

from numba import njit

from tvsim.models.engine.flowstation import FlowStation, air_flow
from tvsim.models.gas.flow import flow_function, impulse_mach, k_mach_from_ff, pt_over_ps
from tvsim.models.gas.thermo import k_gamma, k_r, k_t_from_h

__all__ = ["static_state", "area_for_mach", "mix_out"]


@njit(cache=True)
def static_state(fs: FlowStation, area_m2: float) -> tuple[float, float, bool]:
    """(static pressure [Pa], Mach, choked) of a stream through ``area_m2`` (subsonic).

    Parameters
    ----------
    fs : FlowStation
        The stream.
    area_m2 : float
        Flow area [m^2].

    Returns
    -------
    tuple
        (static pressure [Pa], Mach [-], choked).
    """
    g, r = k_gamma(fs.tt, fs.far), k_r(fs.far)
    ff = fs.w * math.sqrt(fs.tt) / (fs.pt * area_m2)
    m, choked = k_mach_from_ff(ff, g, r, False)
    ps = fs.pt / pt_over_ps(m, g)
    if choked:
        ps *= flow_function(1.0, g, r) / ff
    return ps, m, choked


@njit(cache=True)
def area_for_mach(fs: FlowStation, mach: float) -> float:
    """Flow area [m^2] that passes ``fs`` at Mach ``mach``.

    Parameters
    ----------
    fs : FlowStation
        The stream.
    mach : float
        Mach number [-].

    Returns
    -------
    float
        Flow area [m^2].
    """
    g, r = k_gamma(fs.tt, fs.far), k_r(fs.far)
    return fs.w * math.sqrt(fs.tt) / (fs.pt * flow_function(mach, g, r))


@njit(cache=True)
def _impulse(fs: FlowStation, area: float, ps: float, mach: float) -> float:
    g = k_gamma(fs.tt, fs.far)
    return ps * area * (1.0 + g * mach * mach)


@njit(cache=True)
def mix_out(core: FlowStation, bypass: FlowStation, a_core: float, a_bypass: float,
            st_core: tuple[float, float, bool], st_bypass: tuple[float, float, bool]) -> FlowStation:
    """Fully mixed stream at the exit of a constant-area mixer; ``st_*`` = :func:`static_state` of each inlet.

    Parameters
    ----------
    core : FlowStation
        Core stream (station 6).
    bypass : FlowStation
        Bypass stream (station 16).
    a_core : float
        Core inlet area of the mixer [m^2].
    a_bypass : float
        Bypass inlet area of the mixer [m^2].
    st_core : tuple[float, float, bool]
        Static state of the core inlet (:func:`static_state`).
    st_bypass : tuple[float, float, bool]
        Static state of the bypass inlet.

    Returns
    -------
    FlowStation
        The mixed stream.
    """
    ps6, m6, _ = st_core
    ps16, m16, _ = st_bypass
    imp = _impulse(core, a_core, ps6, m6) + _impulse(bypass, a_bypass, ps16, m16)
    w = core.w + bypass.w
    wa = air_flow(core) + air_flow(bypass)
    far = (w - wa) / wa
    h = (core.w * core.h + bypass.w * bypass.h) / w
    tt = k_t_from_h(h, far, (core.w * core.tt + bypass.w * bypass.tt) / w)
    g, r = k_gamma(tt, far), k_r(far)
    area = a_core + a_bypass
    m = impulse_mach(imp / w, tt, g, r)
    ps = imp / (area * (1.0 + g * m * m))
    return FlowStation(w, tt, ps * pt_over_ps(m, g), far, h)
