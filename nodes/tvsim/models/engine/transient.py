"""Engine transients (eq 32-33): spool speeds integrate the shaft power imbalance.

At each step the map coefficients (Z_f, [Z_b], Z_cH, Z_tL, Z_tH) are solved for the held
speeds and inputs (flow and pressure balances, eq 28-31) by Newton with the Jacobian of
the previous step updated by Broyden; the LP and HP power imbalances then give dN/dt
(eq 32), integrated by explicit Euler (eq 33, as in the paper) or Heun (second order).

Outputs lag the state by one step in the usual explicit way: ``step`` returns the state at
t + dt together with the operating point evaluated at t with the inputs held over the step.
A step that does not converge keeps the last good state (speeds and point), counts it and
reports iterations and residual; nothing returns NaN.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from tvsim.errors import DomainError
from tvsim.models.engine.cycle import CycleModel, CyclePoint, OperatingInputs
from tvsim.models.engine.shaft import spool_acceleration_rpm_s
from tvsim.models.engine.cycle_newton import solve, transient_problem
from tvsim.models.engine.steady import PowerSetting, solve_steady
from tvsim.models.record import record

__all__ = ["EngineInputs", "EngineState", "Engine"]


@record
class EngineInputs:
    """Inputs held over one step: main and afterburner fuel, nozzle, flight condition."""

    wf_kg_s: float
    op: OperatingInputs


@record
class EngineState:
    """Transient state: time, spool speeds and the last solution (warm start)."""

    t_s: float
    nl_rpm: float
    nh_rpm: float
    z: tuple[float, ...]
    point: CyclePoint
    converged: bool
    iterations: int
    residual_norm: float
    failed_steps: int
    jacobian: np.ndarray | None = None
    z_prev: tuple[float, ...] | None = None  # the solution one step earlier (the predictor's second point)


class Engine:
    """Transient turbofan around a :class:`CycleModel`.

    Parameters
    ----------
    model : CycleModel
        The sized engine.
    dt_s : float, optional
        Step [s] (default: the engine file's ``dt_s``).
    integrator : {"euler", "heun"}, optional
        Default: the engine file's ``integrator``.
    tol : float, optional
        Residual tolerance of the per-step solve (relative flow and pressure mismatches);
        default: the engine file's ``step_tol``.
    """

    def __init__(self, model: CycleModel, dt_s: float | None = None, integrator: str | None = None, tol: float | None = None) -> None:
        self.model = model
        self.dt_s = dt_s or model.spec.dt_s
        self.integrator = integrator or model.spec.integrator
        if self.integrator not in ("euler", "heun"):
            raise ValueError(f"integrator must be 'euler' or 'heun' (got {self.integrator!r})")
        self.tol = tol or model.spec.step_tol

    def initial_state(self, inputs: EngineInputs, t_s: float = 0.0) -> EngineState:
        """The steady state at the given fuel flow and nozzle, as a transient start.

        Parameters
        ----------
        inputs : EngineInputs
            Fuel flows and nozzle.
        t_s : float, optional
            Time of the state [s].

        Returns
        -------
        EngineState
        """
        res = solve_steady(self.model, PowerSetting("wf", inputs.wf_kg_s), inputs.op)
        if not res.success:
            raise DomainError(f"no steady state to start from: {res.message}")
        u = res.unknowns
        nz = self.model.n_z
        return EngineState(t_s, res.point.nl_rpm, res.point.nh_rpm, tuple(u[2:2 + nz]), res.point, True,
                           res.iterations, res.residual_norm, 0, None)

    def _solve_at(self, nl_rpm: float, nh_rpm: float, z0, jac, inputs: EngineInputs):
        m, sz = self.model, self.model.sizing
        prob = transient_problem(m, nl_rpm / sz.nl_des_rpm, nh_rpm / sz.nh_des_rpm, inputs.wf_kg_s)
        res, raw = solve(m, prob, z0, inputs.op, self.tol, 30, jacobian=jac, max_step=0.05)
        if not res.success:  # a cold retry: fresh Jacobian, more iterations
            res, raw = solve(m, prob, z0, inputs.op, self.tol, 80, jacobian=None, max_step=0.1)
        if not res.success:
            return res, None
        return res, m.point_of(raw)

    def _derivatives(self, p: CyclePoint, inputs: EngineInputs) -> tuple[float, float]:
        s = self.model.spec
        dnl = spool_acceleration_rpm_s(p.p_lpt_w, s.lpt.mech_eff, p.p_fan_w + p.p_booster_w, p.nl_rpm, s.j_l_kg_m2)
        dnh = spool_acceleration_rpm_s(p.p_hpt_w, s.hpt.mech_eff, p.p_hpc_w + inputs.op.w_ext_w, p.nh_rpm, s.j_h_kg_m2)
        return dnl, dnh  # eq 32

    def step(self, state: EngineState, inputs: EngineInputs, dt_s: float | None = None) -> EngineState:
        """Advance one step with inputs held; never raises on a failed solve.

        Parameters
        ----------
        state : EngineState
            The state at the start of the step.
        inputs : EngineInputs
            Fuel flows and nozzle, held over the step.
        dt_s : float | None, optional
            Step [s] (default: the engine file's).

        Returns
        -------
        EngineState
            The state at the end of the step.
        """
        dt = dt_s or self.dt_s
        z0 = state.z if state.z_prev is None else tuple(2.0 * a - b for a, b in zip(state.z, state.z_prev))  # linear predictor
        res, p = self._solve_at(state.nl_rpm, state.nh_rpm, z0, state.jacobian, inputs)
        if p is None:
            return replace(state, t_s=state.t_s + dt, converged=False, iterations=res.iterations,
                           residual_norm=res.residual_norm, failed_steps=state.failed_steps + 1, jacobian=None)
        dnl, dnh = self._derivatives(p, inputs)
        iters = res.iterations
        if self.integrator == "euler":
            nl, nh = state.nl_rpm + dnl * dt, state.nh_rpm + dnh * dt  # eq 33
        else:
            res2, p2 = self._solve_at(state.nl_rpm + dnl * dt, state.nh_rpm + dnh * dt, res.x, res.jacobian, inputs)
            if p2 is None:
                nl, nh = state.nl_rpm + dnl * dt, state.nh_rpm + dnh * dt
            else:
                dnl2, dnh2 = self._derivatives(p2, inputs)
                nl, nh = state.nl_rpm + 0.5 * dt * (dnl + dnl2), state.nh_rpm + 0.5 * dt * (dnh + dnh2)
                iters += res2.iterations
        return EngineState(state.t_s + dt, nl, nh, tuple(res.x.tolist()), p, True, iters,
                           res.residual_norm, state.failed_steps, res.jacobian, state.z)
