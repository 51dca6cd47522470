"""The FADEC control law (the paper's plan: NH by main fuel, NL by A8), with protection.

Fuel: velocity-form PI loops d(Wf)/dt = kp de/dt + ki e, e = target - measured, for the NH
demand and for each limit (T41 max, NH max, NL max, HPC surge-margin minimum). The smallest
fuel-rate demand wins (min selection), then the fuel-rate limits, then the floors (minimum
fuel, the Wf/P3 deceleration schedule) and the ceiling; one integrator for all loops, so the
transfer between loops is bumpless and nothing winds up. ``in_control`` names the winner.

A8: the scheduled A8(PLA) times (1 + trim), the trim from a velocity-form PI on NL (opening
A8 raises NL) within +-trim_max, then rate- and range-limited. In the *compensated* mode the
result is an effective throat area and the geometric command is A8_eff / C_A8e(pose): the
throat-area loss of the vector deflection (eq 34) is fed forward from the nozzle model
instead of waiting for the NL error (beyond the paper). The fed-forward C_A8e passes a
first-order lag (``compensation.c_a8e_lag_s``, 50 ms: five control periods) so that the
A8 stroke commands never step by more than the deflection alone makes them step: unshaped,
the compensation doubled the upper A8 stroke rate at the start of a return from 20 deg and
the actuators' error with it; shaped, NL still moves 0.10 % instead of 0.09 %.

Afterburner: above the light-off PLA, fuel from the Wf_ab/P3 schedule, rate-limited; the NL
loop opens A8 to hold NL. Vector angle: the flight-side demand, range- and rate-limited.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Callable

from tvsim.models.fadec.params import ControllerConfig
from tvsim.models.interp import interp1
from tvsim.models.record import record

__all__ = ["Sensed", "FadecState", "FadecOutput", "Fadec", "LIMIT_BITS"]

LIMIT_BITS = {"t41_max": 1, "nh_max": 2, "nl_max": 4, "sm_min": 8, "wf_rate": 64, "a8_range": 128,
              "a8_rate": 256, "vector_rate": 512, "wf_min": 16, "decel": 32}  # = FadecCommand.LIMIT_*


@record
class Sensed:
    """What the FADEC reads each step (engine sensors, flight side, nozzle feedback)."""

    nl_rpm: float
    nh_rpm: float
    t41_k: float
    p3_pa: float
    sm_hpc_pct: float
    tt2_k: float
    pla_deg: float
    vector_demand_deg: float
    npr: float
    a9_over_a8: float  # of the nozzle demand last sent (the FADEC's own A9 schedule)


@record
class FadecState:
    """Integrators and held values."""

    wf_kg_s: float
    wf_ab_kg_s: float
    a8_trim: float  # NL-loop trim of the scheduled A8 (fraction)
    a8_cmd_m2: float  # last geometric command (for the rate limit)
    vector_deg: float
    prev_errors: tuple[float, ...]  # nh, nh_max, nl_max, t41_max, sm_min, nl
    in_control: str = "nh"
    flags: int = 0
    c_a8e_ff: float = 1.0  # compensated mode: the fed-forward C_A8e after its lag filter


@record
class FadecOutput:
    """Commands of one step."""

    wf_kg_s: float
    wf_ab_kg_s: float
    a8_cmd_m2: float  # geometric
    vector_cmd_deg: float
    nh_demand_rpm: float
    nl_demand_rpm: float
    in_control: str
    flags: int
    ab_lit: bool


class Fadec:
    """The control law; ``c_a8e_of`` gives C_A8e for (A8, vector angle, A9/A8) in compensated mode.

    Parameters
    ----------
    cfg : ControllerConfig
    mode : {"baseline", "compensated"}
    c_a8e_of : callable, optional
        (a8_geometric_m2, vector_deg, a9_over_a8) -> C_A8e; required in compensated mode.
    """

    def __init__(self, cfg: ControllerConfig, mode: str = "baseline",
                 c_a8e_of: Callable[[float, float, float], float] | None = None) -> None:
        if mode not in ("baseline", "compensated"):
            raise ValueError(f"mode must be 'baseline' or 'compensated' (got {mode!r})")
        if mode == "compensated" and c_a8e_of is None:
            raise ValueError("compensated mode needs c_a8e_of")
        self.cfg = cfg
        self.mode = mode
        self.c_a8e_of = c_a8e_of
        arr = lambda v: tuple(float(x) for x in v)  # noqa: E731 - the schedule tables as float tuples, once
        s, ab, a8 = cfg.schedules, cfg.afterburner, cfg.a8_schedule
        self._nh_tab = (arr(s.pla_deg), arr(s.nh_corr_rpm))
        self._nl_tab = (arr(s.pla_deg), arr(s.nl_corr_rpm))
        self._a8_tab = (arr(a8.wf_ab_over_p3), arr(a8.a8_m2))
        self._ab_tab = (arr(ab.pla_deg), arr(ab.wf_over_p3))
        g = cfg.gains  # the fuel loops in their min-select order: (name, kp, ki)
        self._fuel_loops = tuple((name, float(gk.kp), float(gk.ki)) for name, gk in (
            ("nh", g.nh), ("nh_max", g.nh_max), ("nl_max", g.nl_max), ("t41_max", g.t41_max), ("sm_min", g.sm_min)))

    def demands(self, pla_deg: float, tt2_k: float) -> tuple[float, float]:
        """(NH, NL) physical demands [rpm] from the corrected schedules.

        Parameters
        ----------
        pla_deg : float
            Power lever angle [deg].
        tt2_k : float
            Fan inlet total temperature [K].

        Returns
        -------
        tuple of float
            (NH, NL) demands [rpm].
        """
        s = self.cfg.schedules
        pla = min(pla_deg, s.pla_deg[-1])
        th = math.sqrt(tt2_k / 288.15)
        return interp1(pla, *self._nh_tab) * th, interp1(pla, *self._nl_tab) * th

    def a8_scheduled(self, wf_ab_kg_s: float, p3_pa: float) -> float:
        """Open-loop A8 for the afterburner fuel being delivered [m^2].

        Parameters
        ----------
        wf_ab_kg_s : float
            Afterburner fuel flow delivered [kg/s].
        p3_pa : float
            HPC delivery pressure [Pa].

        Returns
        -------
        float
            A8 [m^2].
        """
        return interp1(wf_ab_kg_s / max(p3_pa * 1e-6, 1e-3), *self._a8_tab)

    def initial_state(self, wf_kg_s: float, a8_geom_m2: float, wf_ab_kg_s: float = 0.0, vector_deg: float = 0.0,
                      sensed: Sensed | None = None) -> FadecState:
        """Bumpless start from a trimmed engine (the trim absorbs the A8 the trim found).

        Parameters
        ----------
        wf_kg_s : float
            Trimmed main fuel flow [kg/s].
        a8_geom_m2 : float
            Trimmed geometric throat area [m^2].
        wf_ab_kg_s : float, optional
            Trimmed afterburner fuel flow [kg/s].
        vector_deg : float, optional
            Trimmed vector angle [deg].
        sensed : Sensed | None, optional
            The first reading (sets the held values and the compensated trim).

        Returns
        -------
        FadecState
        """
        a8_eff, c_ff = a8_geom_m2, 1.0
        if self.mode == "compensated":
            if sensed is None:
                raise ValueError("compensated mode: initial_state needs the sensed inputs (their A9/A8 for C_A8e)")
            c_ff = self.c_a8e_of(a8_geom_m2, vector_deg, sensed.a9_over_a8)
            a8_eff = a8_geom_m2 * c_ff
        p3 = sensed.p3_pa if sensed is not None else 1e6
        trim = a8_eff / self.a8_scheduled(wf_ab_kg_s, p3) - 1.0
        errs = self._errors(sensed) if sensed is not None else (0.0,) * 6
        return FadecState(wf_kg_s, wf_ab_kg_s, trim, a8_geom_m2, vector_deg, errs, c_a8e_ff=c_ff)

    def _errors(self, s: Sensed, demands: tuple[float, float] | None = None) -> tuple[float, ...]:
        """The six loop errors at the readings ``s`` (``demands``: the (NH, NL) demands when the caller has them)."""
        lim = self.cfg.limits
        nh_d, nl_d = self.demands(s.pla_deg, s.tt2_k) if demands is None else demands
        return (nh_d - s.nh_rpm, lim.nh_max_rpm - s.nh_rpm, lim.nl_max_rpm - s.nl_rpm,
                lim.t41_max_k - s.t41_k, s.sm_hpc_pct - lim.sm_hpc_min_pct, nl_d - s.nl_rpm)

    def vector_step(self, current_deg: float, demand_deg: float, dt: float) -> float:
        """The vector-angle command after one step of ``dt`` toward the demand: range, then rate.

        Parameters
        ----------
        current_deg : float
            The command now [deg].
        demand_deg : float
            The pilot's demand [deg].
        dt : float
            Time step [s].

        Returns
        -------
        float
            The next command [deg].
        """
        lim = self.cfg.limits
        target = min(max(demand_deg, -lim.vector_range_deg), lim.vector_range_deg)
        dv = lim.vector_rate_deg_s * dt
        return current_deg + min(max(target - current_deg, -dv), dv)

    def hold(self, state: FadecState, last: FadecOutput, dt: float) -> tuple[FadecState, FadecOutput]:
        """Accommodation of a lost engine input (docs/FAULTS.md): the last fuel and A8 commands held (the fuel never
        raised), the vector angle stepped toward neutral at its rate; the state follows the angle, so the return to
        :meth:`step` is bumpless.

        Parameters
        ----------
        state : FadecState
            The controller state.
        last : FadecOutput
            The last commands.
        dt : float
            Time step [s].

        Returns
        -------
        tuple
            (new state, the held commands).
        """
        out = replace(last, vector_cmd_deg=self.vector_step(state.vector_deg, 0.0, dt))
        return replace(state, vector_deg=out.vector_cmd_deg), out

    def step(self, state: FadecState, s: Sensed, dt: float) -> tuple[FadecState, FadecOutput]:
        """One control step of ``dt`` seconds.

        Parameters
        ----------
        state : FadecState
            The controller state.
        s : Sensed
            This step's readings.
        dt : float
            Time step [s].

        Returns
        -------
        tuple
            (new state, commands).
        """
        cfg, lim, g = self.cfg, self.cfg.limits, self.cfg.gains
        nh_d, nl_d = self.demands(s.pla_deg, s.tt2_k)
        errs = self._errors(s, (nh_d, nl_d))
        prev = state.prev_errors
        rates = [kp * (e - ep) / dt + ki * e for (_, kp, ki), e, ep in zip(self._fuel_loops, errs, prev)]
        k = min(range(len(rates)), key=rates.__getitem__)  # the first smallest, as argmin
        wf_dot, winner = rates[k], self._fuel_loops[k][0]
        flags = 0 if winner == "nh" else LIMIT_BITS[winner]
        if wf_dot > lim.wf_rate_up_kg_s2:
            wf_dot, winner, flags = lim.wf_rate_up_kg_s2, ("wf_rate" if winner == "nh" else winner), flags | LIMIT_BITS["wf_rate"]
        elif wf_dot < -lim.wf_rate_down_kg_s2:
            wf_dot, winner, flags = -lim.wf_rate_down_kg_s2, ("wf_rate" if winner == "nh" else winner), flags | LIMIT_BITS["wf_rate"]
        wf = state.wf_kg_s + wf_dot * dt
        floor = max(lim.wf_min_kg_s, lim.wf_over_p3_min * s.p3_pa * 1e-6)
        if wf < floor:
            wf, winner, flags = floor, "decel", flags | LIMIT_BITS["decel"]
        wf = min(wf, lim.wf_max_kg_s)
        # afterburner
        ab = cfg.afterburner
        lit = s.pla_deg > ab.pla_light_deg
        wf_ab_target = interp1(s.pla_deg, *self._ab_tab) * s.p3_pa * 1e-6 if lit else 0.0
        step_ab = ab.rate_kg_s2 * dt
        wf_ab = state.wf_ab_kg_s + min(max(wf_ab_target - state.wf_ab_kg_s, -step_ab), step_ab)
        # NL by A8: scheduled A8 with a PI trim (velocity form), then range and rate limits
        g8 = g.nl_a8
        tmax = cfg.a8_schedule.trim_max
        trim = state.a8_trim + (g8.kp * (errs[5] - prev[5]) / dt + g8.ki * errs[5]) * dt
        trim = min(max(trim, -tmax), tmax)
        a8_state = self.a8_scheduled(wf_ab, s.p3_pa) * (1.0 + trim)
        # vector angle: range then rate
        v_target = min(max(s.vector_demand_deg, -lim.vector_range_deg), lim.vector_range_deg)
        vec = self.vector_step(state.vector_deg, s.vector_demand_deg, dt)
        if abs(v_target - vec) > 1e-9:
            flags |= LIMIT_BITS["vector_rate"]
        a8_geom = a8_state
        lo, hi = lim.a8_range_m2
        c_ff = state.c_a8e_ff
        if self.mode == "compensated":
            c_now = self.c_a8e_of(min(max(a8_state, lo), hi), vec, s.a9_over_a8)
            c_ff = c_ff + dt / (cfg.compensation.c_a8e_lag_s + dt) * (c_now - c_ff)  # shaped: see the module docstring
            a8_geom = a8_state / c_ff  # eq 34 fed forward
        if a8_geom < lo or a8_geom > hi:
            flags |= LIMIT_BITS["a8_range"]
            a8_geom = min(max(a8_geom, lo), hi)
        da = lim.a8_rate_m2_s * dt
        if abs(a8_geom - state.a8_cmd_m2) > da:
            flags |= LIMIT_BITS["a8_rate"]
            a8_geom = state.a8_cmd_m2 + math.copysign(da, a8_geom - state.a8_cmd_m2)
        new = FadecState(wf_kg_s=wf, wf_ab_kg_s=wf_ab, a8_trim=trim, a8_cmd_m2=a8_geom, vector_deg=vec,
                         prev_errors=errs, in_control=winner, flags=flags, c_a8e_ff=c_ff)  # every field
        return new, FadecOutput(wf, wf_ab, a8_geom, vec, nh_d, nl_d, winner, flags, lit)
