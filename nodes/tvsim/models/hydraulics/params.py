"""Actuator parameters (``config/actuator/*.yaml``), validated once, packed for the kernel."""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field, model_validator

from tvsim.configio import StrictModel

__all__ = ["ActuatorConfig", "pack", "CHANNELS", "NPARAM"]

CHANNELS = ("a8_upper", "a8_lower", "a9_upper", "a9_lower")


class Fluid(StrictModel):
    density_kg_m3: float = Field(gt=500.0, le=1200.0)
    bulk_modulus_pa: float = Field(gt=1e8, le=3e9)
    vapour_pressure_pa: float = Field(ge=0.0, le=1e5)
    laminar_transition_pa: float = Field(gt=0.0, le=1e6)


class Supply(StrictModel):
    pressure_pa: float = Field(gt=1e6, le=50e6)
    return_pa: float = Field(ge=0.0, le=2e6)


class Integration(StrictModel):
    substep_s: float = Field(gt=1e-7, le=1e-3)


class Sensor(StrictModel):
    bandwidth_hz: float = Field(gt=1.0, le=1e5)
    noise_std_m: float = Field(ge=0.0, le=1e-2)
    seed: int = 1


class Valve(StrictModel):
    rated_flow_m3_s: float = Field(gt=0.0, le=0.05)
    rated_drop_pa: float = Field(gt=1e5, le=30e6)
    rated_current_a: float = Field(gt=0.0, le=1.0)
    natural_frequency_hz: float = Field(gt=1.0, le=2000.0)
    damping: float = Field(gt=0.05, le=5.0)
    underlap: float = Field(ge=0.0, le=0.2)


class Controller(StrictModel):
    kp_a_m: float = Field(ge=0.0, le=1e3)
    ki_a_m_s: float = Field(ge=0.0, le=1e5)
    kd_a_s_m: float = Field(ge=0.0, le=1e2)
    derivative_filter_hz: float = Field(gt=0.1, le=1e4)
    integrate_below_m: float = Field(gt=0.0, le=1.0)


class ActuatorType(StrictModel):
    cap_bore_m: float = Field(gt=0.005, le=0.5)
    rod_diameter_m: float = Field(ge=0.0, le=0.5)
    end_stops_m: tuple[float, float]
    dead_volume_m3: float = Field(gt=0.0, le=0.01)
    moving_mass_kg: float = Field(gt=0.0, le=1000.0)
    viscous_n_s_m: float = Field(ge=0.0, le=1e7)
    coulomb_n: float = Field(ge=0.0, le=1e6)
    internal_leakage_m3_s_pa: float = Field(ge=0.0, le=1e-9)
    valve: Valve
    controller: Controller

    @model_validator(mode="after")
    def _check(self) -> "ActuatorType":
        if self.rod_diameter_m >= self.cap_bore_m:
            raise ValueError(f"rod_diameter_m: must be below cap_bore_m = {self.cap_bore_m} (got {self.rod_diameter_m})")
        lo, hi = self.end_stops_m
        if not lo < 0.0 < hi:
            raise ValueError(f"end_stops_m: must be [low < 0 < high] (got {[lo, hi]})")
        return self


class Types(StrictModel):
    a8: ActuatorType
    a9: ActuatorType


class ActuatorConfig(StrictModel):
    """The whole actuator file."""

    name: str
    fluid: Fluid
    supply: Supply
    integration: Integration
    sensor: Sensor
    types: Types

    def of(self, channel: int) -> ActuatorType:
        """Type of channel 0-3 (A8 upper, A8 lower, A9 upper, A9 lower)."""
        return self.types.a8 if channel < 2 else self.types.a9

    def areas_m2(self, channel: int) -> tuple[float, float]:
        """(cap-side area, rod-side area)."""
        t = self.of(channel)
        a_cap = math.pi / 4 * t.cap_bore_m ** 2
        return a_cap, a_cap - math.pi / 4 * t.rod_diameter_m ** 2

    def stall_force_n(self, channel: int) -> tuple[float, float]:
        """(extending, retracting) stall force [N] at supply vs return pressure."""
        aa, ab = self.areas_m2(channel)
        ps, pr = self.supply.pressure_pa, self.supply.return_pa
        return ps * aa - pr * ab, ps * ab - pr * aa


# Column indices of the packed parameter matrix (one row per channel); module-level ints so
# the compiled kernel sees them as constants.
AA, AB, XMIN, XMAX, V0, MASS, VISC, COUL, LEAK = range(9)
KOR, IR, WV, ZV, UNDER = range(9, 14)
KP, KI, KD, WD, IBAND = range(14, 19)
PS, PR, BETA, PVAP, PTR, WS = range(19, 25)
NPARAM = 25


def pack(cfg: ActuatorConfig) -> np.ndarray:
    """Parameters as a (4, NPARAM) float array for the compiled kernel."""
    out = np.zeros((4, NPARAM))
    for ch in range(4):
        t = cfg.of(ch)
        aa, ab = cfg.areas_m2(ch)
        v = t.valve
        c = t.controller
        row = out[ch]
        row[AA], row[AB] = aa, ab
        row[XMIN], row[XMAX] = t.end_stops_m
        row[V0], row[MASS], row[VISC], row[COUL], row[LEAK] = (
            t.dead_volume_m3, t.moving_mass_kg, t.viscous_n_s_m, t.coulomb_n, t.internal_leakage_m3_s_pa)
        # one metering land passes the rated flow at half the rated valve drop, fully open
        row[KOR] = v.rated_flow_m3_s / math.sqrt(0.5 * v.rated_drop_pa)
        row[IR], row[WV], row[ZV], row[UNDER] = (
            v.rated_current_a, 2 * math.pi * v.natural_frequency_hz, v.damping, v.underlap)
        row[KP], row[KI], row[KD] = c.kp_a_m, c.ki_a_m_s, c.kd_a_s_m
        row[WD], row[IBAND] = 2 * math.pi * c.derivative_filter_hz, c.integrate_below_m
        row[PS], row[PR] = cfg.supply.pressure_pa, cfg.supply.return_pa
        row[BETA], row[PVAP], row[PTR] = cfg.fluid.bulk_modulus_pa, cfg.fluid.vapour_pressure_pa, cfg.fluid.laminar_transition_pa
        row[WS] = 2 * math.pi * cfg.sensor.bandwidth_hz
    return out
