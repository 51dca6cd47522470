"""Actuator parameters (``config/actuator/*.yaml``), validated once, packed for the kernel."""

from __future__ import annotations

import math
from typing import Optional

import numpy as np
from pydantic import Field, model_validator

from tvsim.schema import StrictModel

__all__ = ["ActuatorConfig", "pack", "CHANNELS", "NPARAM"]

CHANNELS = ("a8_upper", "a8_lower", "a9_upper", "a9_lower")


class Fluid(StrictModel):
    """The hydraulic fluid: density [kg/m^3], bulk modulus [Pa], vapour pressure [Pa], the
    laminar-turbulent transition of the orifice law [Pa]."""

    density_kg_m3: float = Field(gt=500.0, le=1200.0)
    bulk_modulus_pa: float = Field(gt=1e8, le=3e9)
    vapour_pressure_pa: float = Field(ge=0.0, le=1e5)
    laminar_transition_pa: float = Field(gt=0.0, le=1e6)


class Supply(StrictModel):
    """Supply and return pressures [Pa]."""

    pressure_pa: float = Field(gt=1e6, le=50e6)
    return_pa: float = Field(ge=0.0, le=2e6)


class Relief(StrictModel):
    """Port relief valves, one per chamber, venting to return: closed below the cracking pressure,
    flow rising linearly to the rated flow at the full-flow pressure."""

    cracking_pa: float = Field(gt=1e6, le=60e6)
    full_flow_pa: float = Field(gt=1e6, le=70e6)
    rated_flow_m3_s: float = Field(gt=0.0, le=0.05)

    @property
    def gain_m3_s_pa(self) -> float:
        """Flow per pascal above the cracking pressure [m^3/(s Pa)]."""
        return self.rated_flow_m3_s / (self.full_flow_pa - self.cracking_pa)

    @model_validator(mode="after")
    def _check(self) -> "Relief":
        if self.full_flow_pa <= self.cracking_pa:
            raise ValueError(f"full_flow_pa: must be above cracking_pa = {self.cracking_pa} (got {self.full_flow_pa})")
        return self


class Integration(StrictModel):
    """The fixed substep of the explicit RK3 integration [s]."""

    substep_s: float = Field(gt=1e-7, le=1e-3)


class Sensor(StrictModel):
    """The position sensor (LVDT): first-order bandwidth [Hz], noise [m] and its seed."""

    bandwidth_hz: float = Field(gt=1.0, le=1e5)
    noise_std_m: float = Field(ge=0.0, le=1e-2)
    seed: int = 1


class Valve(StrictModel):
    """The servo valve: rated flow [m^3/s] at the rated drop [Pa] and current [A], second-order
    natural frequency [Hz] and damping, spool underlap (a fraction)."""

    rated_flow_m3_s: float = Field(gt=0.0, le=0.05)
    rated_drop_pa: float = Field(gt=1e5, le=30e6)
    rated_current_a: float = Field(gt=0.0, le=1.0)
    natural_frequency_hz: float = Field(gt=1.0, le=2000.0)
    damping: float = Field(gt=0.05, le=5.0)
    underlap: float = Field(ge=0.0, le=0.2)


class Controller(StrictModel):
    """The position loop: PID gains on the position error [A/m, A/(m s), A s/m], derivative
    filter [Hz], the error band the integrator works in [m]."""

    kp_a_m: float = Field(ge=0.0, le=1e3)
    ki_a_m_s: float = Field(ge=0.0, le=1e5)
    kd_a_s_m: float = Field(ge=0.0, le=1e2)
    derivative_filter_hz: float = Field(gt=0.1, le=1e4)
    integrate_below_m: float = Field(gt=0.0, le=1.0)


class ActuatorType(StrictModel):
    """One actuator type (A8 or A9): bore and rod [m], stops [m], dead volume [m^3], moving mass [kg], friction, leakage."""

    cap_bore_m: float = Field(gt=0.005, le=0.5)
    rod_diameter_m: float = Field(ge=0.0, le=0.5)
    end_stops_m: tuple[float, float]
    # where the piston stops when mounted (the tighter of its own stops and the linkage's stroke limits);
    # None on the bench: its own stops. The chamber volumes always span the cylinder's own stroke.
    mount_stops_m: Optional[tuple[float, float]] = None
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
        if self.mount_stops_m is not None and not lo <= self.mount_stops_m[0] < 0.0 < self.mount_stops_m[1] <= hi:
            raise ValueError(f"mount_stops_m: must lie within end_stops_m = {[lo, hi]} around 0 (got {list(self.mount_stops_m)})")
        return self

    @property
    def stops_m(self) -> tuple[float, float]:
        """Where the piston stops: the mount's stops, or on the bench its own."""
        return self.mount_stops_m if self.mount_stops_m is not None else self.end_stops_m


class Types(StrictModel):
    """The two actuator types: A8 (throat) and A9 (exit)."""

    a8: ActuatorType
    a9: ActuatorType


class ActuatorConfig(StrictModel):
    """The whole actuator file."""

    name: str
    fluid: Fluid
    supply: Supply
    relief: Relief
    integration: Integration
    sensor: Sensor
    types: Types

    @model_validator(mode="after")
    def _check_relief(self) -> "ActuatorConfig":
        if self.relief.cracking_pa <= self.supply.pressure_pa:
            raise ValueError(f"relief.cracking_pa: must be above supply.pressure_pa = {self.supply.pressure_pa} "
                             f"(got {self.relief.cracking_pa})")
        return self

    def of(self, channel: int) -> ActuatorType:
        """Type of channel 0-3 (A8 upper, A8 lower, A9 upper, A9 lower).

        Parameters
        ----------
        channel : int
            Channel 0-3 (A8 upper, A8 lower, A9 upper, A9 lower).

        Returns
        -------
        ActuatorType
        """
        return self.types.a8 if channel < 2 else self.types.a9

    def areas_m2(self, channel: int) -> tuple[float, float]:
        """(cap-side area, rod-side area).

        Parameters
        ----------
        channel : int
            Channel 0-3 (A8 upper, A8 lower, A9 upper, A9 lower).

        Returns
        -------
        tuple of float
            [m^2].
        """
        t = self.of(channel)
        a_cap = math.pi / 4 * t.cap_bore_m ** 2
        return a_cap, a_cap - math.pi / 4 * t.rod_diameter_m ** 2

    def stall_force_n(self, channel: int) -> tuple[float, float]:
        """(extending, retracting) stall force [N] at supply vs return pressure.

        Parameters
        ----------
        channel : int
            Channel 0-3 (A8 upper, A8 lower, A9 upper, A9 lower).

        Returns
        -------
        tuple of float
            [N].
        """
        aa, ab = self.areas_m2(channel)
        ps, pr = self.supply.pressure_pa, self.supply.return_pa
        return ps * aa - pr * ab, ps * ab - pr * aa

    def load_range_n(self, channel: int) -> tuple[float, float]:
        """(most compressive, most tensile) load [N] the actuator can take: the chamber the load
        compresses at the relief valves' full-flow pressure, the other at the vapour pressure. Within
        it the chamber pressures stay below the full-flow pressure; a load beyond the stall force
        drives the piston back (through the servo valve into supply, or through the relief valve).

        Parameters
        ----------
        channel : int
            Channel 0-3 (A8 upper, A8 lower, A9 upper, A9 lower).

        Returns
        -------
        tuple of float
            [N].
        """
        aa, ab = self.areas_m2(channel)
        pf, pv = self.relief.full_flow_pa, self.fluid.vapour_pressure_pa
        return -(pf * aa - pv * ab), pf * ab - pv * aa

    def installed(self, a8_stops_m: tuple[float, float], a9_stops_m: tuple[float, float]) -> "ActuatorConfig":
        """The actuators as mounted on the nozzle: each piston stops at the tighter of its own stops and
        the linkage's mechanical stroke limits (which the nozzle kinematics can always place); the
        cylinder itself, and so its chamber volumes, are unchanged.

        Parameters
        ----------
        a8_stops_m : tuple[float, float]
            The linkage's stroke limits of the A8 actuators [m].
        a9_stops_m : tuple[float, float]
            Those of the A9 actuators [m].

        Returns
        -------
        ActuatorConfig
        """
        def tighter(t: ActuatorType, lim: tuple[float, float]) -> ActuatorType:
            lo, hi = t.end_stops_m
            return t.model_copy(update={"mount_stops_m": (max(lo, lim[0]), min(hi, lim[1]))})

        types = self.types.model_copy(update={"a8": tighter(self.types.a8, a8_stops_m), "a9": tighter(self.types.a9, a9_stops_m)})
        return self.model_copy(update={"types": types})


# Column indices of the packed parameter matrix (one row per channel); module-level ints so
# the compiled kernel sees them as constants.
AA, AB, XMIN, XMAX, V0, MASS, VISC, COUL, LEAK = range(9)
KOR, IR, WV, ZV, UNDER = range(9, 14)
KP, KI, KD, WD, IBAND = range(14, 19)
PS, PR, BETA, PVAP, PTR, WS = range(19, 25)
PRC, KREL, SLO, SHI = range(25, 29)  # relief cracking, relief gain; where the piston stops (mount or own)
NPARAM = 29


def pack(cfg: ActuatorConfig) -> np.ndarray:
    """Parameters as a (4, NPARAM) float array for the compiled kernel.

    Parameters
    ----------
    cfg : ActuatorConfig
        The actuator file.

    Returns
    -------
    ndarray
        Shape (4, NPARAM).
    """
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
        row[PRC], row[KREL] = cfg.relief.cracking_pa, cfg.relief.gain_m3_s_pa
        row[SLO], row[SHI] = t.stops_m
    return out
