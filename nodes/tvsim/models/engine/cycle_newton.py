"""Newton-Raphson on the cycle's unknowns, compiled: the iteration and every evaluation in one call.

Two problems share it. The transient step (eq 28-31) solves the map coefficients
(Z_f, [Z_b], Z_cH, Z_tL, Z_tH) at held spool speeds and fuel flow; the steady state (eq 24-31)
solves speeds, coefficients and fuel flow with one power-setting equation (fuel flow, NH, NL
or T41 at its target), and with A8 as a further unknown that holds NL when asked.

The iteration: forward-difference Jacobian (or one handed in, e.g. the last step's), Broyden's
rank-one updates between full recomputations, damping to a largest step, and a backtracking
line search (steps 1, 1/2, .. 1/32) that accepts the first point whose largest residual falls.
The linear solves are the fixed-order elimination of :mod:`tvsim.models.engine.solver`, so a
solve gives the same bits in every process (the node graph in lockstep reproduces the
in-process runner). One compiled call replaces some thirty Python-level evaluations per
engine step; what it returns is a :class:`~tvsim.models.engine.solver.SolveResult` and the
kernel outputs of the evaluation at the solution.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from tvsim.models.engine.cycle import CycleModel, OperatingInputs, RawEvaluation, k_offdesign
from tvsim.models.engine.solver import SolveResult, back_substitute, eliminate, max_abs, pairwise_sum

__all__ = ["Problem", "TRANSIENT", "STEADY_KINDS", "solve", "transient_problem", "steady_problem"]

TRANSIENT = 0
STEADY_KINDS = {"wf": 1, "nh": 2, "nl": 3, "t41": 4}  # what the power-setting equation fixes
_T41_ROW, _TT_COL = 6, 1  # station 41 in OFFDESIGN_STATIONS, Tt among the FlowStation fields
_FD_STEP = 1e-6  # relative forward-difference step (at least this much absolute)


class Problem(NamedTuple):
    """What is solved: the residual kind and its held values (kernel argument, all floats or ints)."""

    kind: int  # TRANSIENT or a STEADY_KINDS value
    nl_rel: float  # held speeds and fuel flow [-, -, kg/s] (transient)
    nh_rel: float
    wf_kg_s: float
    target: float  # the power setting's target: fuel flow / design, NH / design, NL / design [-] or T41 [K]
    hold_nl: int  # 1: A8 is an unknown that holds NL at hold_nl_rel
    hold_nl_rel: float
    wf_des_kg_s: float
    a8_des_m2: float


def transient_problem(model: CycleModel, nl_rel: float, nh_rel: float, wf_kg_s: float) -> Problem:
    """The map coefficients at held speeds (over their design values) and main fuel flow [kg/s].

    Parameters
    ----------
    model : CycleModel
        The cycle.
    nl_rel, nh_rel : float
        Spool speeds over their design speeds [-].
    wf_kg_s : float
        Main-burner fuel flow [kg/s].

    Returns
    -------
    Problem
    """
    sz = model.sizing
    return Problem(TRANSIENT, float(nl_rel), float(nh_rel), float(wf_kg_s), 0.0, 0, 0.0, sz.wf_des_kg_s, sz.a8_m2)


def steady_problem(model: CycleModel, kind: str, value: float, hold_nl_rpm: float | None = None) -> Problem:
    """Speeds, coefficients and fuel flow (and A8 with ``hold_nl_rpm``) for a power setting.

    Parameters
    ----------
    model : CycleModel
        The cycle.
    kind : {"wf", "nh", "nl", "t41"}
        What the setting fixes: main fuel flow [kg/s], NH or NL [rpm], or T41 [K].
    value : float
        Its value.
    hold_nl_rpm : float | None, optional
        Hold NL at this speed by A8 [rpm].

    Returns
    -------
    Problem
    """
    sz = model.sizing
    target = value if kind == "t41" else value / {"wf": sz.wf_des_kg_s, "nh": sz.nh_des_rpm, "nl": sz.nl_des_rpm}[kind]
    hold = hold_nl_rpm is not None
    return Problem(STEADY_KINDS[kind], 0.0, 0.0, 0.0, float(target), int(hold),
                   hold_nl_rpm / sz.nl_des_rpm if hold else 0.0, sz.wf_des_kg_s, sz.a8_m2)


@njit(cache=True)
def _evaluate(u: np.ndarray, nz: int, prob: tuple, model: tuple, cond: tuple, full: bool):
    """The residuals of ``prob`` at the unknowns ``u``, the cycle's residuals (e1..e6[, e_b]) and the
    other kernel outputs of that evaluation."""
    k_t, d_t, fan, booster, hpc, hpt, lpt, has_booster = model
    fs2_tt, p_amb, v0, a8_m2, a9_m2, c_a8e, c_thr, vec_rad, t7_k, wf_ab, w_ext = cond
    kind, nl_rel, nh_rel, wf, target, hold, hold_rel, wf_des, a8_des = prob
    m = 2 + nz  # eq 26-31 (and the booster's flow match)
    if kind == TRANSIENT:  # eq 28-31 at held speeds
        res, st, sc, noz, off, sm_off = k_offdesign(k_t, d_t, fan, booster, hpc, hpt, lpt, has_booster, nl_rel,
                                                     nh_rel, u, wf, fs2_tt, p_amb, v0, a8_m2, a9_m2, c_a8e, c_thr,
                                                     vec_rad, t7_k, wf_ab, w_ext, full)
        return res[2:m].copy(), res[:m].copy(), st, sc, noz, off, sm_off
    a8 = u[3 + nz] * a8_des if hold == 1 else a8_m2
    res, st, sc, noz, off, sm_off = k_offdesign(k_t, d_t, fan, booster, hpc, hpt, lpt, has_booster, u[0], u[1],
                                                 u[2:2 + nz].copy(), u[2 + nz] * wf_des, fs2_tt, p_amb, v0, a8, a9_m2,
                                                 c_a8e, c_thr, vec_rad, t7_k, wf_ab, w_ext, full)
    r = np.empty(m + 1 + hold)
    r[:m] = res[:m]
    if kind == 1:
        r[m] = u[2 + nz] - target
    elif kind == 2:
        r[m] = u[1] - target
    elif kind == 3:
        r[m] = u[0] - target
    else:
        r[m] = (st[_T41_ROW, _TT_COL] - target) / target
    if hold == 1:
        r[m + 1] = u[0] - hold_rel
    return r, res[:m].copy(), st, sc, noz, off, sm_off


@njit(cache=True)
def _lin_solve(a: np.ndarray, b: np.ndarray):
    """(solved, x) of a x = b by the fixed-order elimination."""
    n = b.size
    m = np.empty((n, n + 1))
    m[:, :n] = a
    m[:, n] = b
    if not eliminate(m):
        return False, b
    return True, back_substitute(m)


@njit(cache=True)
def _norm(r: np.ndarray) -> float:
    """max |r_i|: NaN if any is NaN, inf if any is infinite (so any finite step improves on it)."""
    big = 0.0
    for v in r:
        if math.isnan(v):
            return math.nan
        big = max(big, abs(v))
    return big


@njit(cache=True)
def _k_newton(u0: np.ndarray, jac0: np.ndarray, has_jac: bool, tol: float, max_iter: int, max_step: float,
              nz: int, prob: tuple, model: tuple, cond: tuple, full: bool):
    """The iteration (module docstring). Returns (x, residual, converged, iterations, evaluations, norm,
    Jacobian, Jacobian valid, cycle residuals, stations, scalars, nozzle tuple and any-off-map of the
    evaluation at x,
    clamped lookups per map summed over every evaluation, clamped surge-margin lookups)."""
    n = u0.size
    counts = np.zeros(5, dtype=np.int64)
    sm_counts = np.zeros(2, dtype=np.int64)
    x = u0.copy()
    r, e, st, sc, noz, off, sm = _evaluate(x, nz, prob, model, cond, full)
    counts += off
    sm_counts += sm
    evals = 1
    norm = _norm(r)
    jac = jac0.copy()
    have_jac = has_jac
    fresh = False
    best_norm, best_x, best_r = norm, x.copy(), r.copy()
    for it in range(1, max_iter + 1):
        if norm < tol:
            return x, r, True, it - 1, evals, norm, jac, have_jac, e, st, sc, noz, off.any(), counts, sm_counts
        if not have_jac:  # forward differences
            for k in range(n):
                xk = x.copy()
                h = _FD_STEP * max(1.0, abs(x[k]))
                xk[k] += h
                rk, _, _, _, _, ok_off, ok_sm = _evaluate(xk, nz, prob, model, cond, full)
                counts += ok_off
                sm_counts += ok_sm
                jac[:, k] = (rk - r) / h
            evals += n
            have_jac, fresh = True, True
        solved, dx = _lin_solve(jac, -r)
        if not solved:
            if fresh:
                break
            have_jac = False
            continue
        biggest = max_abs(dx)
        if biggest > max_step:
            dx *= max_step / biggest
        lam, accepted = 1.0, False
        x_new, r_new, e_n, st_n, sc_n, noz_n, off_n = x, r, e, st, sc, noz, off
        for tries in range(1, 7):  # backtracking (Armijo)
            x_new = x + lam * dx
            r_new, e_n, st_n, sc_n, noz_n, off_n, sm_n = _evaluate(x_new, nz, prob, model, cond, full)
            counts += off_n
            sm_counts += sm_n
            if max_abs(r_new) < norm * (1.0 - 1e-4 * lam) + 1e-300:  # NaN when not finite: never accepted
                accepted = True
                evals += tries
                break
            lam *= 0.5
        if not accepted:
            evals += 6
            if fresh:
                break  # a fresh Jacobian and no descent: give up
            have_jac = False
            continue
        step, dr = x_new - x, r_new - r  # Broyden's rank-one update
        ss = pairwise_sum(step * step)
        for i in range(jac.shape[0]):
            js = pairwise_sum(jac[i] * step)
            for j in range(n):
                jac[i, j] += (dr[i] - js) * step[j] / ss
        new_norm = max_abs(r_new)
        if new_norm > 0.5 * norm and not fresh:
            have_jac = False  # Broyden is not converging fast: recompute next time
        fresh = False
        x, r, norm = x_new, r_new, new_norm
        e, st, sc, noz, off = e_n, st_n, sc_n, noz_n, off_n
        if norm < best_norm:
            best_norm, best_x, best_r = norm, x.copy(), r.copy()
    if norm < tol:
        return x, r, True, max_iter, evals, norm, jac, have_jac, e, st, sc, noz, off.any(), counts, sm_counts
    return best_x, best_r, False, max_iter, evals, best_norm, jac, have_jac, e, st, sc, noz, off.any(), counts, sm_counts


def solve(model: CycleModel, prob: Problem, u0, op: OperatingInputs, tol: float, max_iter: int,
          jacobian: np.ndarray | None = None, max_step: float = 0.1, full: bool = True) -> tuple[SolveResult, RawEvaluation]:
    """Solve ``prob`` from ``u0`` at ``op`` (one compiled call); counts clamped map lookups on the model.

    Parameters
    ----------
    model : CycleModel
        The cycle.
    prob : Problem
        What is solved (:func:`transient_problem`, :func:`steady_problem`).
    u0 : sequence of float
        Start point of the unknowns.
    op : OperatingInputs
        Flight condition and nozzle (A8 the start value when it is an unknown).
    tol : float
        Convergence when the largest residual is below it.
    max_iter : int
        Newton iterations allowed.
    jacobian : ndarray | None, optional
        A Jacobian to start from (None: forward differences).
    max_step : float, optional
        Largest change of any unknown in one iteration.
    full : bool, optional
        Evaluate thrust and surge margins too.

    Returns
    -------
    tuple
        (SolveResult, the evaluation at ``x`` as :meth:`CycleModel.evaluate_raw` gives it; on failure
        that of the last iterate, not of the best one).
    """
    x0 = np.array(u0, dtype=float)
    n = x0.size
    jac0 = np.zeros((n, n)) if jacobian is None else np.ascontiguousarray(jacobian, dtype=float)  # the kernel copies it
    cond = model.kernel_condition(op)
    (x, r, ok, iters, evals, norm, jac, has_jac, e, st, sc, noz, any_off, counts,
     sm_counts) = _k_newton(x0, jac0, jacobian is not None, float(tol), int(max_iter), float(max_step), model.n_z,
                            tuple(prob), model.kernel_model, cond, full)
    if any(counts.tolist()) or any(sm_counts.tolist()):
        model.count_clamped(counts, sm_counts)
    msg = "converged" if ok else f"no convergence (max |residual| {norm:.2e})"
    res = SolveResult(x, r, bool(ok), msg, int(iters), int(evals), float(norm), jac if has_jac else None)
    if prob.kind == TRANSIENT:
        nl, nh, wf = prob.nl_rel, prob.nh_rel, prob.wf_kg_s
    else:
        nz = model.n_z
        nl, nh, wf = float(x[0]), float(x[1]), float(x[2 + nz]) * prob.wf_des_kg_s
    return res, RawEvaluation(e, st, sc, noz, bool(any_off), nl, nh, wf, cond[1], full)
