"""The ICAO standard atmosphere (ISA, ICAO Doc 7488) up to 20 km, with a day-temperature offset."""

from __future__ import annotations

import math

from tvsim.models.record import record

__all__ = ["Ambient", "isa", "G0", "R_AIR_ISA"]

G0 = 9.80665  # m/s^2
R_AIR_ISA = 287.05287  # J/(kg K), the ISA's gas constant of dry air
_T0, _P0, _LAPSE, _H_TROP, _H_MAX = 288.15, 101325.0, 0.0065, 11000.0, 20000.0


@record
class Ambient:
    """Ambient static state at a flight condition."""

    altitude_m: float
    t_k: float
    p_pa: float
    dt_isa_k: float


def isa(altitude_m: float, dt_isa_k: float = 0.0) -> Ambient:
    """Static temperature and pressure at a geopotential altitude (0-20 km).

    The day offset shifts temperature only; pressure stays ISA (the usual convention).

    Parameters
    ----------
    altitude_m : float
        Geopotential altitude [m], -500 to 20000.
    dt_isa_k : float, optional
        Day offset from ISA temperature [K].

    Returns
    -------
    Ambient
        Ambient static temperature [K] and pressure [Pa].
    """
    if not (-500.0 <= altitude_m <= _H_MAX):
        raise ValueError(f"altitude_m must be in [-500, {_H_MAX:g}] m (got {altitude_m!r})")
    if altitude_m <= _H_TROP:
        t = _T0 - _LAPSE * altitude_m
        p = _P0 * (t / _T0) ** (G0 / (_LAPSE * R_AIR_ISA))
    else:
        t = _T0 - _LAPSE * _H_TROP
        p11 = _P0 * (t / _T0) ** (G0 / (_LAPSE * R_AIR_ISA))
        p = p11 * math.exp(-G0 * (altitude_m - _H_TROP) / (R_AIR_ISA * t))
    return Ambient(altitude_m=altitude_m, t_k=t + dt_isa_k, p_pa=p, dt_isa_k=dt_isa_k)
