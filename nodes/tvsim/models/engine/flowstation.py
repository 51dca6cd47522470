"""A flow station: mass flow, total temperature and pressure, fuel-air ratio, enthalpy."""

from __future__ import annotations

import math
from typing import NamedTuple

from tvsim.models.gas import GAS

__all__ = ["FlowStation", "station", "mix", "corrected_flow", "P_STD", "T_STD"]

P_STD = 101325.0  # Pa, corrected-flow reference
T_STD = 288.15  # K


class FlowStation(NamedTuple):
    """Total state of a stream. ``far`` is the fuel-air ratio of its products [-]."""

    w: float  # mass flow [kg/s]
    tt: float  # total temperature [K]
    pt: float  # total pressure [Pa]
    far: float  # fuel-air ratio [-]
    h: float  # total specific enthalpy [J/kg]

    def with_w(self, w: float) -> "FlowStation":
        """The same stream state at mass flow ``w`` (a split or a bleed) [kg/s]."""
        return FlowStation(w, self.tt, self.pt, self.far, self.h)

    def with_pt(self, pt: float) -> "FlowStation":
        """The same stream at total pressure ``pt`` (after a loss) [Pa]."""
        return FlowStation(self.w, self.tt, pt, self.far, self.h)

    @property
    def w_air(self) -> float:
        """Air part of the mass flow [kg/s]."""
        return self.w / (1.0 + self.far)


def station(w: float, tt: float, pt: float, far: float = 0.0) -> FlowStation:
    """A station from W, Tt, Pt and far (enthalpy from the gas model)."""
    return FlowStation(w, tt, pt, far, GAS.h(tt, far))


def mix(a: FlowStation, b: FlowStation, pt: float | None = None) -> FlowStation:
    """Adiabatic mixing of two streams (energy and species balance); Pt = ``pt`` or a's."""
    w = a.w + b.w
    wa = a.w_air + b.w_air
    far = (w - wa) / wa
    h = (a.w * a.h + b.w * b.h) / w
    tt = GAS.t_from_h(h, far, (a.w * a.tt + b.w * b.tt) / w)
    return FlowStation(w, tt, a.pt if pt is None else pt, far, h)


def corrected_flow(fs: FlowStation) -> float:
    """W sqrt(Tt/288.15 K) / (Pt/101325 Pa) [kg/s]."""
    return fs.w * math.sqrt(fs.tt / T_STD) / (fs.pt / P_STD)
