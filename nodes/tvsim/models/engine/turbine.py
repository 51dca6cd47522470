"""Turbine (HPT, LPT): expansion by a map pressure ratio at a map efficiency."""

from __future__ import annotations

from tvsim.models.engine.flowstation import FlowStation
from tvsim.models.gas import GAS

__all__ = ["expand"]


def expand(fs: FlowStation, pr: float, eff: float) -> tuple[FlowStation, float]:
    """Exit station and delivered power [W] for expansion ratio ``pr`` = Pt_in/Pt_out."""
    tt, dh = GAS.expand(fs.tt, pr, eff, fs.far)
    return FlowStation(fs.w, tt, fs.pt / pr, fs.far, fs.h - dh), fs.w * dh
