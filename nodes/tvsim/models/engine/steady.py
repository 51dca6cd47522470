"""Off-design steady state (eq 24-31): Newton-Raphson on the six (or seven) unknowns.

Unknowns u = [N_L, N_H, Z_f, (Z_b), Z_cH, Z_tL, Z_tH, W_f/W_f,des] (eq 25, plus the fuel
flow); equations = the cycle residuals (eq 26-31) and one power-setting equation: the
fuel flow, N_H, N_L or T41 equals its target. A8 (and A9) are inputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from tvsim.models.atmosphere import isa
from tvsim.models.engine.cycle import CycleModel, CyclePoint, OperatingInputs
from tvsim.models.engine.cycle_newton import solve, steady_problem
from tvsim.models.engine.flowstation import T_STD
from tvsim.models.engine.inlet import freestream
from tvsim.models.engine.solver import SolveResult

__all__ = ["PowerSetting", "SteadyResult", "solve_steady", "pla_setting"]

SettingKind = Literal["wf", "nh", "nl", "t41"]


@dataclass(frozen=True)
class PowerSetting:
    """What fixes the power: main fuel flow [kg/s], NH or NL [rpm], or T41 [K]."""

    kind: SettingKind
    value: float


@dataclass(frozen=True)
class SteadyResult:
    """A solved steady state (``point``) and how the solve went."""

    point: CyclePoint
    unknowns: tuple[float, ...]
    success: bool
    message: str
    iterations: int
    residual_norm: float
    continuation_steps: int


def design_unknowns(model: CycleModel) -> np.ndarray:
    """The unknowns at the design point.

    Parameters
    ----------
    model : CycleModel
        The cycle.

    Returns
    -------
    ndarray
        (NL_rel, NH_rel, Z..., Wf) of the design point.
    """
    return np.array((1.0, 1.0) + model.z_design() + (1.0,))


def _solve(model: CycleModel, setting: PowerSetting, op: OperatingInputs, u0: np.ndarray, tol: float,
           hold_nl_rpm: float | None = None) -> SolveResult:
    if hold_nl_rpm is not None and u0.size == 3 + model.n_z:
        u0 = np.append(u0, op.a8_m2 / model.sizing.a8_m2)
    return solve(model, steady_problem(model, setting.kind, setting.value, hold_nl_rpm), u0, op, tol, 60, full=False)[0]


def solve_steady(
    model: CycleModel,
    setting: PowerSetting,
    op: OperatingInputs,
    u0: np.ndarray | None = None,
    tol: float = 1e-9,
    hold_nl_rpm: float | None = None,
) -> SteadyResult:
    """Solve the steady state for a power setting at an operating condition.

    With ``hold_nl_rpm``, A8 becomes an unknown (starting from ``op.a8_m2``) that holds NL
    at that speed, as the FADEC's NL-by-A8 loop does in afterburning.

    Starts from ``u0`` (default: the design point). If Newton fails from there, walks a
    straight path from the design condition and power to the target in 4, 8, then 16
    steps (continuation), each step starting from the last solution.

    Parameters
    ----------
    model : CycleModel
        The cycle.
    setting : PowerSetting
        What the power is set by (fuel flow, T41 or NH).
    op : OperatingInputs
        Flight condition and nozzle.
    u0 : ndarray | None, optional
        Start of the iteration (default: the design unknowns).
    tol : float, optional
        Convergence: largest residual [-].
    hold_nl_rpm : float | None, optional
        Hold NL at this speed by A8 [rpm] (A8 then an unknown).

    Returns
    -------
    SteadyResult
    """
    d = model.design_point
    start = design_unknowns(model) if u0 is None else np.asarray(u0, dtype=float)
    res = _solve(model, setting, op, start, tol, hold_nl_rpm)
    steps = 0
    if not res.success and u0 is None and hold_nl_rpm is None:
        des_value = {"wf": d.wf_kg_s, "nh": d.nh_rpm, "nl": d.nl_rpm, "t41": d.t41_k}[setting.kind]
        spec = model.spec.design
        des_op = OperatingInputs(altitude_m=spec.altitude_m, mach=spec.mach, a8_m2=model.sizing.a8_m2,
                                 dt_isa_k=spec.dt_isa_k, t7_k=spec.t7_k)
        for n in (4, 8, 16):
            u = design_unknowns(model)
            ok = True
            for k in range(1, n + 1):
                s = k / n
                op_k = replace(
                    op,
                    altitude_m=des_op.altitude_m + s * (op.altitude_m - des_op.altitude_m),
                    mach=des_op.mach + s * (op.mach - des_op.mach),
                    a8_m2=des_op.a8_m2 + s * (op.a8_m2 - des_op.a8_m2),
                    t7_k=op.t7_k if (op.t7_k and (des_op.t7_k is None or s == 1.0)) else (des_op.t7_k if s < 1.0 else op.t7_k),
                )
                set_k = PowerSetting(setting.kind, des_value + s * (setting.value - des_value))
                r_k = _solve(model, set_k, op_k, u, tol)
                if not r_k.success:
                    ok = False
                    break
                u = r_k.x
            steps = n
            if ok:
                res = r_k
                break
    u = res.x
    nz = model.n_z
    if hold_nl_rpm is not None:
        op = replace(op, a8_m2=float(u[3 + nz]) * model.sizing.a8_m2)
    point = model.evaluate(u[0], u[1], tuple(u[2:2 + nz]), u[2 + nz] * model.sizing.wf_des_kg_s, op, full=True)
    return SteadyResult(point, tuple(float(v) for v in u), res.success, res.message, res.iterations,
                        res.residual_norm, steps)


def pla_setting(
    model: CycleModel, pla_deg: float, altitude_m: float, mach: float, dt_isa_k: float = 0.0
) -> tuple[PowerSetting, float | None, float]:
    """The open-loop PLA schedule: (T41 setting, afterburner T7 or None, A8 first guess).

    PLA idle..max dry: corrected T41 (T41 / theta2, theta2 = Tt2 / 288.15 K) linear from
    idle to max, capped at the physical maximum; that keeps the corrected operating point
    of a cold high-altitude inlet near the sea-level one, as flat-rated schedules do. Max
    dry..max AB: dry T41 and T7 linear from the minimum to the maximum afterburner
    temperature; the A8 returned is the first guess sqrt(T7/T7_dry) of the opening that
    holds NL (``solve_steady(hold_nl_rpm=...)`` makes it exact).

    Parameters
    ----------
    model : CycleModel
        The cycle.
    pla_deg : float
        Power lever angle [deg].
    altitude_m : float
        Altitude [m].
    mach : float
        Flight Mach number [-].
    dt_isa_k : float, optional
        Day offset from ISA [K].

    Returns
    -------
    tuple[PowerSetting, float | None, float]
    """
    sch = model.spec.pla
    if sch is None:
        raise ValueError("this engine file has no 'pla' schedule")
    theta2 = freestream(isa(altitude_m, dt_isa_k), mach)[0] / T_STD
    pla = min(max(pla_deg, sch.pla_idle_deg), sch.pla_max_ab_deg)
    f_dry = min((pla - sch.pla_idle_deg) / (sch.pla_max_dry_deg - sch.pla_idle_deg), 1.0)
    t41 = min((sch.t41_idle_k + f_dry * (sch.t41_max_k - sch.t41_idle_k)) * theta2, sch.t41_max_k)
    if pla <= sch.pla_max_dry_deg:
        return PowerSetting("t41", t41), None, 1.0
    f = (pla - sch.pla_max_dry_deg) / (sch.pla_max_ab_deg - sch.pla_max_dry_deg)
    t7 = sch.t7_min_ab_k + f * (sch.t7_max_ab_k - sch.t7_min_ab_k)
    t7_dry = model.design_point.stations["7"].tt
    return PowerSetting("t41", t41), t7, math.sqrt(max(t7 / t7_dry, 1.0))


def solve_pla(
    model: CycleModel,
    pla_deg: float,
    altitude_m: float,
    mach: float,
    dt_isa_k: float = 0.0,
    a8_m2: float | None = None,
    c_a8e: float = 1.0,
    c_thr: float = 1.0,
    vector_eff_rad: float = 0.0,
) -> SteadyResult:
    """Steady state at a PLA through :func:`pla_setting`.

    Dry: the T41 setting at ``a8_m2`` (default the design A8). Afterburning: the max-dry
    point first, then the lit point from it with A8 free to hold the max-dry NL (unless
    ``a8_m2`` is given, which fixes A8 instead).

    Parameters
    ----------
    model : CycleModel
        The cycle.
    pla_deg : float
        Power lever angle [deg].
    altitude_m : float
        Altitude [m].
    mach : float
        Flight Mach number [-].
    dt_isa_k : float, optional
        Day offset from ISA [K].
    a8_m2 : float | None, optional
        Throat area [m^2] (default: the design A8 dry, free to hold NL lit).
    c_a8e : float, optional
        Flow coefficient of the throat under deflection C_A8e [-].
    c_thr : float, optional
        Thrust coefficient of deflection C_thR [-].
    vector_eff_rad : float, optional
        Effective vector angle [rad].

    Returns
    -------
    SteadyResult
    """
    a8 = model.sizing.a8_m2 if a8_m2 is None else a8_m2
    common = dict(altitude_m=altitude_m, mach=mach, dt_isa_k=dt_isa_k, c_a8e=c_a8e, c_thr=c_thr,
                  vector_eff_rad=vector_eff_rad)
    setting, t7, a8_scale = pla_setting(model, pla_deg, altitude_m, mach, dt_isa_k)
    dry_setting = setting if t7 is None else pla_setting(model, model.spec.pla.pla_max_dry_deg, altitude_m, mach, dt_isa_k)[0]
    dry = solve_steady(model, dry_setting, OperatingInputs(a8_m2=a8, **common))
    if t7 is None or not dry.success:
        return dry
    op = OperatingInputs(a8_m2=a8 * a8_scale if a8_m2 is None else a8_m2, t7_k=t7, **common)
    hold = dry.point.nl_rpm if a8_m2 is None else None
    res = solve_steady(model, setting, op, u0=np.array(dry.unknowns), hold_nl_rpm=hold)
    if res.success:
        return res
    # afterburner light-up in steps of T7 from the dry exit temperature
    t7_dry = dry.point.stations["7"].tt
    u = np.array(dry.unknowns)
    for k in range(1, 9):
        t7_k = t7_dry + k / 8 * (t7 - t7_dry)
        op_k = replace(op, t7_k=t7_k, a8_m2=a8 * math.sqrt(t7_k / t7_dry) if a8_m2 is None else a8_m2)
        res = solve_steady(model, setting, op_k, u0=u, hold_nl_rpm=hold)
        if not res.success:
            return res
        u = np.array(res.unknowns)
    return replace(res, continuation_steps=8)
