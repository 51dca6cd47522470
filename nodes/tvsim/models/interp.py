"""Scalar piecewise-linear interpolation with numpy's arithmetic, without numpy's call cost.

``np.interp`` on one float costs some microseconds of argument conversion; the schedules and
profiles are interpolated at every step of every node. :func:`interp1` gives the same bits
as ``float(np.interp(x, xs, ys))`` for increasing ``xs`` (tested): held at the end values
outside, ``ys[j]`` on a breakpoint, else slope * (x - xs[j]) + ys[j] with the slope
(ys[j+1] - ys[j]) / (xs[j+1] - xs[j]), as numpy's C loop computes it.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from typing import Sequence

__all__ = ["interp1"]


def interp1(x: float, xs: Sequence[float], ys: Sequence[float]) -> float:
    """ys(x) on the increasing breakpoints ``xs`` (a tuple or list of floats), held beyond the ends.

    Parameters
    ----------
    x : float
        Where to interpolate (NaN gives NaN).
    xs : Sequence[float]
        Increasing breakpoints.
    ys : Sequence[float]
        Values at the breakpoints.

    Returns
    -------
    float
        Linear interpolation of ys at x, held beyond the ends.
    """
    if x != x:  # NaN in, NaN out
        return math.nan
    n = len(xs)
    if x >= xs[n - 1]:
        return float(ys[n - 1])
    if x < xs[0]:
        return float(ys[0])
    j = bisect_right(xs, x) - 1
    if xs[j] == x:
        return float(ys[j])
    slope = (ys[j + 1] - ys[j]) / (xs[j + 1] - xs[j])
    r = slope * (x - xs[j]) + ys[j]
    if r != r:  # numpy's retry from the other end when the slope is not finite
        r = slope * (x - xs[j + 1]) + ys[j + 1]
        if r != r and ys[j] == ys[j + 1]:
            r = ys[j]
    return float(r)
