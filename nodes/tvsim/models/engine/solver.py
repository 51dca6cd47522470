"""What a Newton solve returns, and its compiled linear algebra in a fixed order of operations.

:class:`SolveResult` (success, message, iterations, residual norm) is returned instead of
raising; callers decide whether a failure is an error (python-control ``nlsys`` style). The
elimination is used instead of LAPACK so that the result does not depend on BLAS kernels or
memory alignment: the same inputs give the same bits in every process (the node graph in
lockstep must reproduce the in-process runner). The iteration itself is
:mod:`tvsim.models.engine.cycle_newton`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from tvsim.models.record import record

__all__ = ["SolveResult", "eliminate", "back_substitute", "max_abs", "pairwise_sum"]


@record
class SolveResult:
    """Outcome of a Newton solve (:func:`tvsim.models.engine.cycle_newton.solve`). ``x`` is the last iterate (the best one on failure)."""

    x: np.ndarray
    residual: np.ndarray
    success: bool
    message: str
    iterations: int
    evaluations: int
    residual_norm: float
    jacobian: np.ndarray | None


@njit(cache=True)
def eliminate(m: np.ndarray) -> bool:
    """Forward elimination with partial pivoting of an augmented matrix, in place.

    Parameters
    ----------
    m : ndarray
        The n x (n + 1) matrix [A | b]; left upper triangular.

    Returns
    -------
    bool
        False if A is singular (a zero or non-finite pivot).
    """
    n = m.shape[0]
    for k in range(n):
        p, big = k, abs(m[k, k])
        for i in range(k + 1, n):  # the first largest pivot, as argmax picks it
            if abs(m[i, k]) > big:
                p, big = i, abs(m[i, k])
        if m[p, k] == 0.0 or not np.isfinite(m[p, k]):
            return False
        if p != k:
            for j in range(n + 1):
                m[k, j], m[p, j] = m[p, j], m[k, j]
        for i in range(k + 1, n):
            f = m[i, k] / m[k, k]
            for j in range(n + 1):
                m[i, j] -= f * m[k, j]
    return True


@njit(cache=True)
def back_substitute(m: np.ndarray) -> np.ndarray:
    """The solution of an eliminated augmented matrix.

    Parameters
    ----------
    m : ndarray
        The n x (n + 1) matrix :func:`eliminate` left.

    Returns
    -------
    ndarray
        x of A x = b.
    """
    n = m.shape[0]
    x = np.zeros(n)
    for k in range(n - 1, -1, -1):
        acc = 0.0
        for j in range(k + 1, n):
            acc += m[k, j] * x[j]
        x[k] = (m[k, n] - acc) / m[k, k]
    return x


@njit(cache=True)
def max_abs(v: np.ndarray) -> float:
    """max |v_i| in one compiled pass (numpy's reductions cost more than the arithmetic on a handful of
    residuals).

    Parameters
    ----------
    v : ndarray
        A vector.

    Returns
    -------
    float
        The largest magnitude; NaN when any element is not finite.
    """
    big = 0.0
    for x in v:
        if not np.isfinite(x):
            return np.nan
        big = max(big, abs(x))
    return big


@njit(cache=True)
def pairwise_sum(a: np.ndarray) -> float:
    """Sum in numpy's order for fewer than 128 terms (``np.sum``'s bits): in turn below 8 terms, else
    eight interleaved partial sums added pairwise, then the tail.

    Parameters
    ----------
    a : ndarray
        A vector.

    Returns
    -------
    float
        The sum.
    """
    n = a.size
    if n < 8:
        res = 0.0
        for v in a:
            res += v
        return res
    r = a[:8].copy()
    m = n - n % 8
    for i in range(8, m, 8):
        for j in range(8):
            r[j] += a[i + j]
    res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
    for i in range(m, n):
        res += a[i]
    return res
