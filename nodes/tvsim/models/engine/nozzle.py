"""Convergent-divergent exhaust nozzle with variable A8 and A9 (stations 7 -> 8 -> 9).

Throat capacity (eq 31/35): the flow the throat passes at Pt7, Tt7 through the effective
area Cd A8 C_A8e, choked when Pt7/p_amb exceeds the critical ratio; the cycle's residual is
(W7 - W_capacity)/W7, the flow form of the paper's throat static-pressure balance.

Gross thrust (eq 37): F_g = Cfg C_thR (W9 V9 + (p9 - p_amb) A9), with V9 from the real-gas
isentropic expansion to p9. Regimes: unchoked (exit at p_amb); choked with a supersonic exit
(p9 from A9/A8_eff, over- or under-expanded); and a normal shock inside the divergent
section (taken as expansion to p_amb, an upper bound, flagged). Axial and normal
components follow the effective vector angle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from tvsim.models.engine.flowstation import FlowStation
from tvsim.models.gas import GAS, flow_function, mach_from_area_ratio, pt_over_ps

__all__ = ["NozzleResult", "throat_capacity", "nozzle_thrust"]


@dataclass(frozen=True)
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


def _critical_npr(g: float) -> float:
    return pt_over_ps(1.0, g)


def throat_capacity(fs: FlowStation, a8_eff_m2: float, p_amb: float) -> tuple[float, bool]:
    """(mass flow the throat passes [kg/s], choked) at the given effective area (eq 35)."""
    g, r = GAS.gamma(fs.tt, fs.far), GAS.r(fs.far)
    npr = fs.pt / p_amb
    if npr >= _critical_npr(g):
        return a8_eff_m2 * fs.pt * flow_function(1.0, g, r) / math.sqrt(fs.tt), True
    if npr <= 1.0:
        # reversed or no flow: a linear continuation keeps the residual smooth around NPR 1
        return a8_eff_m2 * fs.pt * math.sqrt(g / r) * (npr - 1.0) / math.sqrt(fs.tt), False
    m = math.sqrt(2.0 / (g - 1.0) * (npr ** ((g - 1.0) / g) - 1.0))
    return a8_eff_m2 * fs.pt * flow_function(m, g, r) / math.sqrt(fs.tt), False


def _velocity(fs: FlowStation, p: float) -> float:
    """Real-gas isentropic exit velocity from Pt, Tt to static p."""
    t = GAS.isentropic_t(fs.tt, p / fs.pt, fs.far)
    return math.sqrt(max(2.0 * (fs.h - GAS.h(t, fs.far)), 0.0))


def nozzle_thrust(
    fs: FlowStation, a8_eff_m2: float, a9_m2: float, p_amb: float, cfg: float, c_thr: float
) -> NozzleResult:
    """Gross thrust and exit state (eq 37)."""
    g = GAS.gamma(fs.tt, fs.far)
    npr = fs.pt / p_amb
    if npr < _critical_npr(g):
        v = _velocity(fs, p_amb) if npr > 1.0 else 0.0
        fg = fs.w * v
        return NozzleResult(cfg * c_thr * fg, fg, v, p_amb, p_amb, 0.0, npr, "unchoked", False)
    ps8 = fs.pt / pt_over_ps(1.0, g)
    ar = max(a9_m2 / a8_eff_m2, 1.0)
    m9 = mach_from_area_ratio(ar, g, supersonic=True)
    p9 = fs.pt / pt_over_ps(m9, g)
    p_behind_shock = p9 * (1.0 + 2.0 * g / (g + 1.0) * (m9 * m9 - 1.0))
    if p_amb <= p_behind_shock:
        v = _velocity(fs, p9)
        fg = fs.w * v + (p9 - p_amb) * a9_m2
        return NozzleResult(cfg * c_thr * fg, fg, v, p9, ps8, m9, npr, "supersonic", True)
    v = _velocity(fs, p_amb)
    fg = fs.w * v
    m9_sub = mach_from_area_ratio(ar, g, supersonic=False)
    return NozzleResult(cfg * c_thr * fg, fg, v, p_amb, ps8, m9_sub, npr, "shock_in_nozzle", True)
