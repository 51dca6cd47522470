"""Thermodynamic properties of air and kerosene combustion products, and gas dynamics."""

from tvsim.models.gas.flow import (
    area_ratio,
    flow_function,
    impulse_mach,
    mach_from_area_ratio,
    mach_from_flow_function,
    mach_from_lambda,
    lambda_from_mach,
    pt_over_ps,
    q_lambda,
    tt_over_ts,
)
from tvsim.models.gas.thermo import GAS, Gas

__all__ = [
    "GAS",
    "Gas",
    "area_ratio",
    "flow_function",
    "impulse_mach",
    "lambda_from_mach",
    "mach_from_area_ratio",
    "mach_from_flow_function",
    "mach_from_lambda",
    "pt_over_ps",
    "q_lambda",
    "tt_over_ts",
]
