"""Compressor (fan, booster, HPC): a map operating point applied to a stream.

The HPC variant takes the cooling bleeds: ``bleed_frac`` of inlet flow leaves at
``frac_p`` of the pressure rise and ``frac_w`` of the specific work (pyCycle convention),
so the compressor's power is (W_in - W_b) dh + W_b frac_w dh. Compiled (numba), like every
element of the cycle.
"""

from __future__ import annotations

from numba import njit

from tvsim.models.engine.flowstation import FlowStation
from tvsim.models.gas.thermo import k_compress, k_t_from_h

__all__ = ["compress", "compress_with_bleed"]


@njit(cache=True)
def compress(fs: FlowStation, pr: float, eff: float) -> tuple[FlowStation, float]:
    """Exit station and absorbed power [W] for pressure ratio ``pr`` at ``eff``.

    Parameters
    ----------
    fs : FlowStation
        The inlet stream.
    pr : float
        Total-pressure ratio out/in [-].
    eff : float
        Isentropic efficiency [-].

    Returns
    -------
    tuple
        (exit stream, absorbed power [W]).
    """
    tt, dh = k_compress(fs.tt, pr, eff, fs.far)
    return FlowStation(fs.w, tt, fs.pt * pr, fs.far, fs.h + dh), fs.w * dh


@njit(cache=True)
def compress_with_bleed(
    fs: FlowStation, pr: float, eff: float, bleed_frac: float, frac_p: float, frac_w: float
) -> tuple[FlowStation, FlowStation, float]:
    """(exit station without the bleed, the bleed station, absorbed power [W]).

    Parameters
    ----------
    fs : FlowStation
        The inlet stream.
    pr : float
        Total-pressure ratio out/in [-].
    eff : float
        Isentropic efficiency [-].
    bleed_frac : float
        Bleed mass flow as a fraction of the inlet flow [-].
    frac_p : float
        Where the bleed is taken, as a fraction of the pressure rise [-].
    frac_w : float
        The bleed's share of the work, as a fraction of the full work [-].

    Returns
    -------
    tuple
        (exit stream without the bleed, the bleed stream, absorbed power [W]).
    """
    tt, dh = k_compress(fs.tt, pr, eff, fs.far)
    wb = bleed_frac * fs.w
    hb = fs.h + frac_w * dh
    bleed = FlowStation(wb, k_t_from_h(hb, fs.far, fs.tt + frac_w * (tt - fs.tt)),
                        fs.pt * (1.0 + frac_p * (pr - 1.0)), fs.far, hb)
    out = FlowStation(fs.w - wb, tt, fs.pt * pr, fs.far, fs.h + dh)
    return out, bleed, (fs.w - wb) * dh + wb * frac_w * dh
