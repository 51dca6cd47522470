"""Mixer: core (6) and bypass (16) streams to one (64), at constant area.

Off-design the static pressures at the two inlets must match (eq 30). Each inlet's static
pressure comes from its flow function at the design area; a stream that would exceed
choking is held at Mach 1 with its static pressure scaled by ff_max/ff, so the residual
stays continuous and monotone. The mixed-out state conserves mass, energy and impulse
(p A + W V) over the constant total area (momentum mixing).
"""

from __future__ import annotations

import math

from tvsim.models.engine.flowstation import FlowStation
from tvsim.models.gas import GAS, flow_function, mach_from_flow_function, pt_over_ps
from tvsim.models.gas.flow import impulse_mach

__all__ = ["static_state", "area_for_mach", "mix_out"]


def static_state(fs: FlowStation, area_m2: float) -> tuple[float, float, bool]:
    """(static pressure [Pa], Mach, choked) of a stream through ``area_m2`` (subsonic)."""
    g, r = GAS.gamma(fs.tt, fs.far), GAS.r(fs.far)
    ff = fs.w * math.sqrt(fs.tt) / (fs.pt * area_m2)
    m, choked = mach_from_flow_function(ff, g, r)
    ps = fs.pt / pt_over_ps(m, g)
    if choked:
        ps *= flow_function(1.0, g, r) / ff
    return ps, m, choked


def area_for_mach(fs: FlowStation, mach: float) -> float:
    """Flow area [m^2] that passes ``fs`` at Mach ``mach``."""
    g, r = GAS.gamma(fs.tt, fs.far), GAS.r(fs.far)
    return fs.w * math.sqrt(fs.tt) / (fs.pt * flow_function(mach, g, r))


def _impulse(fs: FlowStation, area: float, ps: float, mach: float) -> float:
    g = GAS.gamma(fs.tt, fs.far)
    return ps * area * (1.0 + g * mach * mach)


def mix_out(core: FlowStation, bypass: FlowStation, a_core: float, a_bypass: float,
            statics: tuple[tuple[float, float, bool], tuple[float, float, bool]] | None = None) -> FlowStation:
    """Fully mixed stream at the exit of a constant-area mixer.

    ``statics`` = (static_state(core), static_state(bypass)) when the caller has them.
    """
    (ps6, m6, _), (ps16, m16, _) = statics or (static_state(core, a_core), static_state(bypass, a_bypass))
    imp = _impulse(core, a_core, ps6, m6) + _impulse(bypass, a_bypass, ps16, m16)
    w = core.w + bypass.w
    wa = core.w_air + bypass.w_air
    far = (w - wa) / wa
    h = (core.w * core.h + bypass.w * bypass.h) / w
    tt = GAS.t_from_h(h, far, (core.w * core.tt + bypass.w * bypass.tt) / w)
    g, r = GAS.gamma(tt, far), GAS.r(far)
    area = a_core + a_bypass
    m = impulse_mach(imp / w, tt, g, r)
    ps = imp / (area * (1.0 + g * m * m))
    return FlowStation(w, tt, ps * pt_over_ps(m, g), far, h)
