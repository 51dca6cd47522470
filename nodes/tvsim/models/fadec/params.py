"""Controller parameters (``config/controller/*.yaml``)."""

from __future__ import annotations

from pydantic import Field, model_validator

from tvsim.schema import StrictModel

__all__ = ["ControllerConfig"]


class Schedules(StrictModel):
    """Corrected speed demands against PLA: NH and NL [rpm] at each PLA breakpoint [deg], increasing."""

    pla_deg: tuple[float, ...]
    nh_corr_rpm: tuple[float, ...]
    nl_corr_rpm: tuple[float, ...]

    @model_validator(mode="after")
    def _shape(self) -> "Schedules":
        n = len(self.pla_deg)
        if n < 2 or len(self.nh_corr_rpm) != n or len(self.nl_corr_rpm) != n:
            raise ValueError("schedules: pla_deg, nh_corr_rpm, nl_corr_rpm must have the same length >= 2")
        if any(b <= a for a, b in zip(self.pla_deg, self.pla_deg[1:])):
            raise ValueError(f"schedules.pla_deg: must increase (got {list(self.pla_deg)})")
        return self


class Afterburner(StrictModel):
    """Afterburner: the PLA it lights at [deg], its fuel schedule Wf_ab/P3 against PLA, and the fuel's rate limit [kg/s^2]."""

    pla_light_deg: float = Field(ge=30.0, le=120.0)
    pla_deg: tuple[float, ...]
    wf_over_p3: tuple[float, ...]
    rate_kg_s2: float = Field(gt=0.0, le=50.0)

    @model_validator(mode="after")
    def _shape(self) -> "Afterburner":
        if len(self.pla_deg) != len(self.wf_over_p3) or len(self.pla_deg) < 2:
            raise ValueError("afterburner: pla_deg and wf_over_p3 must have the same length >= 2")
        return self


class A8Schedule(StrictModel):
    """Open-loop A8 [m^2] against Wf_ab/P3, and the largest trim of it the NL loop may add (a fraction)."""

    wf_ab_over_p3: tuple[float, ...]
    a8_m2: tuple[float, ...]
    trim_max: float = Field(gt=0.0, le=0.5)

    @model_validator(mode="after")
    def _shape(self) -> "A8Schedule":
        if len(self.wf_ab_over_p3) != len(self.a8_m2) or len(self.a8_m2) < 2:
            raise ValueError("a8_schedule: wf_ab_over_p3 and a8_m2 must have the same length >= 2")
        return self


class Limits(StrictModel):
    """Limit protection: the largest T41, NH and NL, the smallest HPC surge margin, the fuel flow's
    range and rates, the A8 range and rate, the vector rate."""

    t41_max_k: float = Field(gt=800.0, le=2300.0)
    nh_max_rpm: float = Field(gt=0.0)
    nl_max_rpm: float = Field(gt=0.0)
    sm_hpc_min_pct: float = Field(ge=0.0, le=50.0)
    wf_min_kg_s: float = Field(ge=0.0)
    wf_max_kg_s: float = Field(gt=0.0)
    wf_rate_up_kg_s2: float = Field(gt=0.0)
    wf_rate_down_kg_s2: float = Field(gt=0.0)
    wf_over_p3_min: float = Field(ge=0.0)
    a8_range_m2: tuple[float, float]
    a8_rate_m2_s: float = Field(gt=0.0)
    vector_rate_deg_s: float = Field(gt=0.0, le=1000.0)
    vector_range_deg: float = Field(gt=0.0, le=30.0)


class Gain(StrictModel):
    """One PI loop's proportional and integral gains (in the loop's units)."""

    kp: float = Field(ge=0.0)
    ki: float = Field(ge=0.0)


class Gains(StrictModel):
    """The loops' gains: NH by fuel, the NH, NL, T41 and surge-margin limiters, NL by A8."""

    nh: Gain
    nh_max: Gain
    nl_max: Gain
    t41_max: Gain
    sm_min: Gain
    nl_a8: Gain


class Compensation(StrictModel):
    """Compensated mode only: how the C_A8e feed-forward reaches the A8 command."""

    c_a8e_lag_s: float = Field(default=0.05, ge=0.0, le=1.0)  # first-order lag of the fed-forward C_A8e [s]


class ControllerConfig(StrictModel):
    """The whole controller file."""

    name: str
    schedules: Schedules
    afterburner: Afterburner
    a8_schedule: A8Schedule
    limits: Limits
    gains: Gains
    compensation: Compensation = Compensation()
