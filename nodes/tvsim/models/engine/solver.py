"""Newton-Raphson with a finite-difference Jacobian and Broyden updates.

Returns a :class:`SolveResult` (success, message, iterations, residual norm) instead of
raising; callers decide whether a failure is an error (python-control ``nlsys`` style).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numba import njit

__all__ = ["SolveResult", "newton", "fd_jacobian"]


@dataclass(frozen=True)
class SolveResult:
    """Outcome of :func:`newton`. ``x`` is the last iterate (the best one on failure)."""

    x: np.ndarray
    residual: np.ndarray
    success: bool
    message: str
    iterations: int
    evaluations: int
    residual_norm: float
    jacobian: np.ndarray | None


@njit(cache=True)
def _eliminate(m: np.ndarray) -> bool:
    """Forward elimination with partial pivoting of the augmented matrix ``m`` in place; False if singular."""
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
def _back(m: np.ndarray) -> np.ndarray:
    n = m.shape[0]
    x = np.zeros(n)
    for k in range(n - 1, -1, -1):
        acc = 0.0
        for j in range(k + 1, n):
            acc += m[k, j] * x[j]
        x[k] = (m[k, n] - acc) / m[k, k]
    return x


@njit(cache=True)
def _max_abs(v: np.ndarray) -> float:
    """max |v_i|, NaN when any element is not finite (one compiled pass: numpy's reductions cost more
    than the arithmetic on a handful of residuals)."""
    big = 0.0
    for x in v:
        if not np.isfinite(x):
            return np.nan
        big = max(big, abs(x))
    return big


def _solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Gaussian elimination with partial pivoting, compiled (numba), in a fixed order of operations.

    Used instead of LAPACK so that the result does not depend on BLAS kernels or memory
    alignment: the same inputs give the same bits in every process (the node graph in
    lockstep must reproduce the in-process runner). Raises LinAlgError when singular.
    """
    n = b.size
    m = np.hstack([a.astype(float), b.reshape(n, 1).astype(float)])
    if not _eliminate(m):
        raise np.linalg.LinAlgError("singular Jacobian")
    return _back(m)


def fd_jacobian(fun: Callable[[np.ndarray], np.ndarray], x: np.ndarray, r0: np.ndarray, step: float = 1e-6) -> np.ndarray:
    """Forward-difference Jacobian d fun / d x at ``x`` (``r0`` = fun(x)).

    Parameters
    ----------
    fun : Callable[[ndarray], ndarray]
        Residual function.
    x : ndarray
        Where to differentiate.
    r0 : ndarray
        fun(x).
    step : float, optional
        Relative step (at least this much absolute).

    Returns
    -------
    ndarray
        The n x n Jacobian.
    """
    n = x.size
    jac = np.empty((r0.size, n))
    for k in range(n):
        xk = x.copy()
        h = step * max(1.0, abs(x[k]))
        xk[k] += h
        jac[:, k] = (fun(xk) - r0) / h
    return jac


def _line_search(fun: Callable[[np.ndarray], np.ndarray], x: np.ndarray, dx: np.ndarray,
                 norm: float) -> tuple[np.ndarray | None, np.ndarray | None, int]:
    """Backtrack along ``dx`` from ``x`` (steps 1, 1/2, .. 1/32) to the first point whose max
    |residual| falls below ``norm`` (Armijo). Returns (that point or None, its residual, evaluations)."""
    lam = 1.0
    for tries in range(1, 7):
        x_new = x + lam * dx
        r_new = fun(x_new)
        if _max_abs(r_new) < norm * (1.0 - 1e-4 * lam) + 1e-300:  # NaN when not finite: never accepted
            return x_new, r_new, tries
        lam *= 0.5
    return None, None, 6


def _broyden_update(jac: np.ndarray, step: np.ndarray, dr: np.ndarray) -> np.ndarray:
    """Broyden's rank-one update of ``jac`` by the step ``step`` and its residual change ``dr``."""
    jstep = np.sum(jac * step, axis=1)  # element-wise, not BLAS: reproducible bits
    return jac + np.multiply.outer(dr - jstep, step) / float(np.sum(step * step))


def newton(
    fun: Callable[[np.ndarray], np.ndarray],
    x0: np.ndarray,
    tol: float = 1e-8,
    max_iter: int = 50,
    jacobian: np.ndarray | None = None,
    max_step: float = 0.1,
    broyden: bool = True,
) -> SolveResult:
    """Solve fun(x) = 0 (square system) from ``x0``.

    Parameters
    ----------
    fun : callable
        Residual function, R^n -> R^n; it must return finite values.
    x0 : ndarray
        Start point.
    tol : float
        Convergence when max |residual| < tol.
    max_iter : int
        Newton iterations allowed.
    jacobian : ndarray, optional
        A Jacobian to start from (e.g. the previous time step's); computed by forward
        differences when missing or when Broyden updates stop reducing the residual.
    max_step : float
        Largest change of any unknown in one iteration (damping).
    broyden : bool
        Update the Jacobian by Broyden's rank-one formula between full recomputations.

    Returns
    -------
    SolveResult
    """
    x = np.array(x0, dtype=float)
    r = fun(x)
    evals = 1
    norm = float(np.max(np.abs(r)))  # numpy's, not _max_abs: an infinite start stays inf, so any finite step improves on it
    jac = None if jacobian is None else np.array(jacobian, dtype=float)
    fresh = False
    best = (norm, x.copy(), r.copy())
    for it in range(1, max_iter + 1):
        if norm < tol:
            return SolveResult(x, r, True, "converged", it - 1, evals, norm, jac)
        if jac is None:
            jac = fd_jacobian(fun, x, r)
            evals += x.size
            fresh = True
        try:
            dx = _solve(jac, -r)
        except np.linalg.LinAlgError:
            if fresh:
                break
            jac = None
            continue
        biggest = _max_abs(dx)
        if biggest > max_step:
            dx *= max_step / biggest
        x_new, r_new, tries = _line_search(fun, x, dx, norm)
        evals += tries
        if x_new is None:
            if fresh:
                break  # a fresh Jacobian and no descent: give up
            jac = None
            continue
        if broyden:
            jac = _broyden_update(jac, x_new - x, r_new - r)
        new_norm = _max_abs(r_new)
        if new_norm > 0.5 * norm and not fresh:
            jac = None  # Broyden is not converging fast: recompute next time
        fresh = False
        x, r, norm = x_new, r_new, new_norm
        if norm < best[0]:
            best = (norm, x.copy(), r.copy())
    if norm < tol:
        return SolveResult(x, r, True, "converged", max_iter, evals, norm, jac)
    return SolveResult(best[1], best[2], False, f"no convergence (max |residual| {best[0]:.2e})", max_iter, evals, best[0], jac)


_solve(np.eye(2), np.ones(2))  # compile (or load from the numba cache) at import, not in a realtime step
_max_abs(np.ones(2))
