"""Scalar piecewise-linear interpolation with numpy's arithmetic, without numpy's call cost.

``np.interp`` on one float costs some microseconds of argument conversion from Python, and
some 140 ns inside a numba kernel (it allocates its result and slope arrays for one value).
The schedules and profiles are interpolated at every step of every node, and the load model's
area-Mach inversion and the forward kinematics at every evaluation. :func:`interp1` (Python,
on tuples) and :func:`k_interp1` (compiled, on float64 arrays) give the same bits as
``float(np.interp(x, xs, ys))`` for increasing ``xs`` (tested): held at the end values
outside, ``ys[j]`` on a breakpoint, else slope * (x - xs[j]) + ys[j] with the slope
(ys[j+1] - ys[j]) / (xs[j+1] - xs[j]), as numpy's C loop computes it.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from typing import Sequence

from numba import njit

__all__ = ["interp1", "k_interp1"]


def _between(x: float, xs, ys, j: int) -> float:
    """numpy's value at ``x`` in [xs[j], xs[j+1]) (``x`` not NaN, j inside): the breakpoint's own value on
    it, else the slope from the left end, retried from the right end when that is not finite."""
    if xs[j] == x:
        return ys[j]
    slope = (ys[j + 1] - ys[j]) / (xs[j + 1] - xs[j])
    r = slope * (x - xs[j]) + ys[j]
    if r != r:
        r = slope * (x - xs[j + 1]) + ys[j + 1]
        if r != r and ys[j] == ys[j + 1]:
            r = ys[j]
    return r


_k_between = njit("float64(float64, float64[::1], float64[::1], int64)", cache=True)(_between)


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
    return float(_between(x, xs, ys, bisect_right(xs, x) - 1))


@njit("float64(float64, float64[::1], float64[::1])", cache=True)
def k_interp1(x: float, xs, ys) -> float:
    """:func:`interp1` in a numba kernel, on float64 arrays (``xs`` increasing, at least one point).

    Parameters
    ----------
    x : float
        Where to interpolate (NaN gives NaN).
    xs : ndarray
        Increasing breakpoints.
    ys : ndarray
        Values at the breakpoints.

    Returns
    -------
    float
        Linear interpolation of ys at x, held beyond the ends.
    """
    if x != x:
        return math.nan
    n = xs.size
    if x >= xs[n - 1]:
        return ys[n - 1]
    if x < xs[0]:
        return ys[0]
    lo, hi = 0, n - 1  # xs[lo] <= x < xs[hi]: the last breakpoint at or below x, as bisect_right - 1
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if xs[mid] <= x:
            lo = mid
        else:
            hi = mid
    return _k_between(x, xs, ys, lo)
