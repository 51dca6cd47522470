"""The comprehensive model in one process (the paper's Figs 9-10), multi-rate.

Every model steps at its node's rate from ``config/bus.yaml`` on a common base tick (the
greatest common divisor of the periods). Bus semantics, which the node graph reproduces in
lockstep: at tick k every model due reads the latest outputs published *before* tick k
(sample and hold) and publishes its own at the end of the tick. Deterministic for a seed.

Data flow per tick: flight conditions -> FADEC -> kinematics (inverse) -> actuators (with
the loads) -> kinematics (forward, from the sensed strokes: real A8, A9, deflection, C_A8e)
-> engine (C_A8e, C_thR) and load estimator -> FADEC.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import reduce
from typing import Callable

import numpy as np

from tvsim.models.engine.cycle import CycleModel, OperatingInputs
from tvsim.models.engine.steady import PowerSetting, solve_steady
from tvsim.models.engine.transient import Engine, EngineInputs
from tvsim.models.fadec.control_law import Fadec, FadecOutput, Sensed
from tvsim.models.fadec.params import ControllerConfig
from tvsim.models.gas import GAS
from tvsim.models.hydraulics.bank import ActuatorBank
from tvsim.models.hydraulics.params import CHANNELS, ActuatorConfig
from tvsim.models.nozzle.aero import NozzleInlet
from tvsim.models.nozzle.estimator import Nozzle, a9_for_npr
from tvsim.sim.scenario import Scenario, profile_value

__all__ = ["Rates", "Runner", "SimResult"]

NODES = ("flight_conditions", "controller", "nozzle_kinematics", "actuators", "load_estimator", "engine")


@dataclass(frozen=True)
class Rates:
    """Node periods [s] and the base tick."""

    periods: dict[str, float]
    base_s: float

    @classmethod
    def from_bus(cls, bus) -> "Rates":
        periods = {n: 1.0 / bus.nodes[n].step_rate_hz for n in NODES}
        ticks_us = [int(round(p * 1e6)) for p in periods.values()]
        return cls(periods, reduce(math.gcd, ticks_us) * 1e-6)

    def every(self, node: str) -> int:
        """Node period in base ticks."""
        return int(round(self.periods[node] / self.base_s))


@dataclass
class SimResult:
    """Signals at the engine rate (arrays keyed by name, SI units) and the summary."""

    signals: dict[str, np.ndarray]
    summary: dict
    wall_s: float = 0.0


@dataclass
class _Bus:
    flight: dict = field(default_factory=dict)
    fadec: FadecOutput | None = None
    nozzle_cmd: tuple[float, float, float] = (0.0, 0.0, 0.0)
    stroke_cmd: np.ndarray | None = None
    act_pos: np.ndarray | None = None
    act_sensor: np.ndarray | None = None
    nozzle_state: dict = field(default_factory=dict)
    loads: dict = field(default_factory=dict)
    engine: object = None


class Runner:
    """Wires the models for one scenario.

    Parameters
    ----------
    engine_model, nozzle, act_cfg, ctl_cfg, rates :
        The sized engine, the nozzle, actuator and controller configs, the node rates.
    scenario : Scenario
    controller : {"baseline", "compensated"}, optional
        Overrides the scenario's controller mode.
    """

    def __init__(self, engine_model: CycleModel, nozzle: Nozzle, act_cfg: ActuatorConfig, ctl_cfg: ControllerConfig,
                 rates: Rates, scenario: Scenario, controller: str | None = None) -> None:
        self.m = engine_model
        self.noz = nozzle
        self.rates = rates
        self.sc = scenario
        self.mode = controller or scenario.controller
        self.engine = Engine(engine_model, dt_s=rates.periods["engine"])
        self.bank = ActuatorBank(act_cfg)
        self.fadec = Fadec(ctl_cfg, self.mode, c_a8e_of=self._c_a8e_of)
        self._c_cache: dict = {}

    # -- helpers ------------------------------------------------------------------------
    def _c_a8e_of(self, a8: float, vec: float) -> float:
        key = (round(a8, 5), round(vec, 3))
        c = self._c_cache.get(key)
        if c is None:
            c = self.noz.aero.c_a8e(self.noz.kin.inverse(a8, a8 * 1.3, vec))
            if len(self._c_cache) > 20000:
                self._c_cache.clear()
            self._c_cache[key] = c
        return c

    def _a9(self, a8: float, npr: float) -> float:
        return a9_for_npr(a8, npr, 1.33, self.noz.kin.g.envelope.a9_over_a8)

    def _flight(self, t: float) -> dict:
        return {"pla_deg": profile_value(self.sc.pla_deg, t), "vector_deg": profile_value(self.sc.vector_deg, t)}

    def _op(self, bus: _Bus, wf_ab: float) -> OperatingInputs:
        ns, ld = bus.nozzle_state, bus.loads
        return OperatingInputs(altitude_m=self.sc.altitude_m, mach=self.sc.mach, dt_isa_k=self.sc.dt_isa_k,
                               a8_m2=ns["a8_m2"], a9_m2=ns["a9_m2"], c_a8e=ns["c_a8e"],
                               c_thr=ld.get("c_thr", 1.0), vector_eff_rad=ld.get("vector_eff_rad", 0.0),
                               wf_ab_kg_s=wf_ab)

    def _sensed(self, bus: _Bus) -> Sensed:
        p = bus.engine.point
        return Sensed(p.nl_rpm, p.nh_rpm, p.t41_k, p.stations["3"].pt, p.sm_hpc_pct, p.stations["2"].tt,
                      bus.flight["pla_deg"], bus.flight["vector_deg"], p.nozzle.npr if p.nozzle else 1.0)

    def _inlet(self, p, c_a8e: float) -> NozzleInlet:
        fs7 = p.stations["7"]
        return NozzleInlet(fs7.pt, fs7.tt, GAS.gamma(fs7.tt, fs7.far), GAS.r(fs7.far), fs7.w, p.p_amb_pa)

    def _loads(self, bus: _Bus) -> dict:
        pose = bus.nozzle_state["pose"]
        est = self.noz.at_pose(pose, self._inlet(bus.engine.point, bus.nozzle_state["c_a8e"]))
        f = est.actuator_forces_n
        return {"forces": np.array([f[c] for c in CHANNELS]), "c_thr": est.loads.c_thr,
                "vector_eff_rad": est.loads.vector_eff_rad}

    def _nozzle_state(self, sensed_strokes: np.ndarray) -> dict:
        pose = self.noz.kin.forward(tuple(float(s) for s in sensed_strokes))
        return {"pose": pose, "a8_m2": pose.a8_m2, "a9_m2": pose.a9_m2, "c_a8e": self.noz.aero.c_a8e(pose),
                "vector_geom_deg": math.degrees(pose.vector_geom_rad)}

    # -- trim ---------------------------------------------------------------------------
    def _trim(self) -> _Bus:
        sc, m = self.sc, self.m
        fl = self._flight(0.0)
        from tvsim.models.engine.inlet import freestream
        from tvsim.models.atmosphere import isa

        tt2 = freestream(isa(sc.altitude_m, sc.dt_isa_k), sc.mach)[0]
        nh_d, nl_d = self.fadec.demands(fl["pla_deg"], tt2)
        a8 = m.sizing.a8_m2
        op = OperatingInputs(altitude_m=sc.altitude_m, mach=sc.mach, dt_isa_k=sc.dt_isa_k, a8_m2=a8)
        if sc.open_loop_fuel_kg_s is not None:
            res = solve_steady(m, PowerSetting("wf", profile_value(sc.open_loop_fuel_kg_s, 0.0)), op)
        else:
            res = solve_steady(m, PowerSetting("nh", nh_d), op, hold_nl_rpm=nl_d)
            ab = self.fadec.cfg.afterburner
            if fl["pla_deg"] > ab.pla_light_deg:
                for _ in range(4):  # afterburner fuel from the Wf_ab/P3 schedule at the trimmed P3
                    wf_ab = float(np.interp(fl["pla_deg"], ab.pla_deg, ab.wf_over_p3)) * res.point.stations["3"].pt * 1e-6
                    op = replace(op, a8_m2=res.point.a8_eff_m2 / m.spec.nozzle.cd8, wf_ab_kg_s=wf_ab)
                    res = solve_steady(m, PowerSetting("nh", nh_d), op, u0=np.array(res.unknowns), hold_nl_rpm=nl_d)
        if not res.success:
            raise RuntimeError(f"scenario {sc.name}: no trimmed start ({res.message})")
        p = res.point
        a8 = p.a8_eff_m2 / m.spec.nozzle.cd8
        a9 = self._a9(a8, p.nozzle.npr)
        pose = self.noz.kin.inverse(a8, a9, 0.0)
        strokes = np.array(pose.strokes_m)
        bus = _Bus(flight=fl)
        bus.nozzle_state = self._nozzle_state(strokes)
        op0 = OperatingInputs(altitude_m=sc.altitude_m, mach=sc.mach, dt_isa_k=sc.dt_isa_k, a8_m2=pose.a8_m2,
                              a9_m2=pose.a9_m2, wf_ab_kg_s=p.wf_ab_kg_s)
        self._engine_state = self.engine.initial_state(EngineInputs(p.wf_kg_s, op0))
        bus.engine = self._engine_state
        bus.loads = self._loads(bus) if sc.load_model else {"forces": np.zeros(4), "c_thr": 1.0, "vector_eff_rad": 0.0}
        self._bank_state = self.bank.initial_state(strokes, bus.loads["forces"])
        bus.stroke_cmd, bus.act_pos, bus.act_sensor = strokes.copy(), strokes.copy(), strokes.copy()
        self._fadec_state = self.fadec.initial_state(p.wf_kg_s, a8, p.wf_ab_kg_s, 0.0, self._sensed(bus))
        bus.fadec = FadecOutput(p.wf_kg_s, p.wf_ab_kg_s, a8, 0.0, nh_d, nl_d, "nh", 0, p.wf_ab_kg_s > 0)
        bus.nozzle_cmd = (a8, a9, 0.0)
        return bus

    # -- run ----------------------------------------------------------------------------
    def run(self, progress: Callable[[float], None] | None = None) -> SimResult:
        """Run the scenario; ``progress(fraction)`` is called now and then."""
        import time

        t_wall = time.perf_counter()
        sc, r = self.sc, self.rates
        bus = self._trim()
        n_ticks = int(round(sc.duration_s / r.base_s))
        ev = {n: r.every(n) for n in NODES}
        log: dict[str, list] = {}
        test = sc.actuator_test
        test_ch = CHANNELS.index(test.channel) if test else -1
        for k in range(n_ticks):
            t = k * r.base_s
            nxt = replace(bus)
            if k % ev["flight_conditions"] == 0:
                nxt.flight = self._flight(t)
            if k % ev["controller"] == 0:
                self._fadec_state, out = self.fadec.step(self._fadec_state, self._sensed(bus), r.periods["controller"])
                if sc.open_loop_fuel_kg_s is not None:
                    out = replace(out, wf_kg_s=profile_value(sc.open_loop_fuel_kg_s, t), a8_cmd_m2=bus.nozzle_cmd[0])
                nxt.fadec = out
                npr = bus.engine.point.nozzle.npr if bus.engine.point.nozzle else 1.0
                nxt.nozzle_cmd = (out.a8_cmd_m2, self._a9(out.a8_cmd_m2, npr), out.vector_cmd_deg)
            if k % ev["nozzle_kinematics"] == 0:
                a8c, a9c, vc = bus.nozzle_cmd
                cmd = np.array(self.noz.kin.inverse(a8c, a9c, vc).strokes_m)
                if test is not None:
                    cmd[test_ch] = profile_value(test.stroke_m, t)
                nxt.stroke_cmd = cmd
                nxt.nozzle_state = self._nozzle_state(bus.act_sensor)
            if k % ev["actuators"] == 0:
                loads = bus.loads["forces"].copy()
                if test is not None:
                    loads[test_ch] = test.load_n
                self._bank_state = self.bank.step(self._bank_state, r.periods["actuators"], bus.stroke_cmd, loads)
                nxt.act_pos = self._bank_state.position_m.copy()
                nxt.act_sensor = self._bank_state.sensor_m.copy()
            if k % ev["load_estimator"] == 0 and sc.load_model:
                nxt.loads = self._loads(bus)
            if k % ev["engine"] == 0:
                self._engine_state = self.engine.step(self._engine_state, EngineInputs(bus.fadec.wf_kg_s, self._op(bus, bus.fadec.wf_ab_kg_s)))
                nxt.engine = self._engine_state
                self._record(log, t, bus)
            bus = nxt
            if progress is not None and k % 200 == 0:
                progress(k / n_ticks)
        signals = {k: np.array(v) for k, v in log.items()}
        res = SimResult(signals, {}, time.perf_counter() - t_wall)
        res.summary = summarise(signals, sc, self.mode, self.noz, res.wall_s)
        return res

    def _record(self, log: dict, t: float, bus: _Bus) -> None:
        p = bus.engine.point
        f = bus.fadec
        ns = bus.nozzle_state
        sz = self.m.sizing
        row = {
            "t_s": t, "pla_deg": bus.flight["pla_deg"], "vector_demand_deg": bus.flight["vector_deg"],
            "vector_cmd_deg": f.vector_cmd_deg, "vector_geom_deg": ns["vector_geom_deg"],
            "vector_eff_deg": math.degrees(bus.loads.get("vector_eff_rad", 0.0)),
            "nl_rpm": p.nl_rpm, "nh_rpm": p.nh_rpm, "nl_rel": p.nl_rpm / sz.nl_des_rpm, "nh_rel": p.nh_rpm / sz.nh_des_rpm,
            "nl_demand_rpm": f.nl_demand_rpm, "nh_demand_rpm": f.nh_demand_rpm,
            "wf_kg_s": f.wf_kg_s, "wf_ab_kg_s": f.wf_ab_kg_s, "a8_cmd_m2": f.a8_cmd_m2, "a8_m2": ns["a8_m2"],
            "a9_m2": ns["a9_m2"], "c_a8e": ns["c_a8e"], "a8_eff_m2": ns["a8_m2"] * ns["c_a8e"],
            "c_thr": bus.loads.get("c_thr", 1.0), "t41_k": p.t41_k, "sm_hpc_pct": p.sm_hpc_pct, "sm_fan_pct": p.sm_fan_pct,
            "thrust_net_n": p.thrust_net_n, "thrust_axial_n": p.thrust_axial_n, "thrust_normal_n": p.thrust_normal_n,
            "airflow_kg_s": p.airflow_kg_s, "p3_pa": p.stations["3"].pt, "engine_converged": float(bus.engine.converged),
            "limit_flags": float(f.flags), "in_control": f.in_control,
        }
        for i, c in enumerate(CHANNELS):
            row[f"stroke_cmd_{c}_m"] = bus.stroke_cmd[i]
            row[f"stroke_{c}_m"] = bus.act_pos[i]
            row[f"load_{c}_n"] = bus.loads["forces"][i]
        for key, val in row.items():
            log.setdefault(key, []).append(val)


def summarise(s: dict[str, np.ndarray], sc: Scenario, mode: str, noz: Nozzle, wall_s: float) -> dict:
    """The run's figures (variations relative to the value at t = 0)."""
    def var_pct(key: str) -> float:
        x = s[key]
        return float(np.max(np.abs(x - x[0])) / abs(x[0]) * 100.0)

    lim = noz.kin.g.stroke_limits_m
    span8 = lim.a8[1] - lim.a8[0]
    dev = np.abs(s["stroke_a8_upper_m"] - s["stroke_cmd_a8_upper_m"])
    settle = s["t_s"] > 0.2
    return {
        "scenario": sc.name, "controller": mode, "duration_s": sc.duration_s, "wall_s": wall_s,
        "real_time_factor": sc.duration_s / wall_s if wall_s > 0 else float("inf"),
        "nl_variation_pct": var_pct("nl_rpm"), "nh_variation_pct": var_pct("nh_rpm"),
        "t41_variation_pct": var_pct("t41_k"),
        "sm_hpc_variation_pct": float(np.max(np.abs(s["sm_hpc_pct"] - s["sm_hpc_pct"][0]))),
        "thrust_net_variation_pct": var_pct("thrust_net_n"),
        "sm_hpc_min_pct": float(np.min(s["sm_hpc_pct"])), "t41_max_k": float(np.max(s["t41_k"])),
        "nh_max_rpm": float(np.max(s["nh_rpm"])), "nl_max_rpm": float(np.max(s["nl_rpm"])),
        "a8_tracking_error_max_m2": float(np.max(np.abs(s["a8_m2"][settle] - s["a8_cmd_m2"][settle]))),
        "a8_tracking_error_rms_m2": float(np.sqrt(np.mean((s["a8_m2"][settle] - s["a8_cmd_m2"][settle]) ** 2))),
        "a8_eff_variation_pct": var_pct("a8_eff_m2"),
        "a8_upper_fluctuation_pct": float(np.max(dev[settle]) / span8 * 100.0),
        "c_a8e_min": float(np.min(s["c_a8e"])), "c_thr_min": float(np.min(s["c_thr"])),
        "a8_upper_load_ratio": float(np.max(np.abs(s["load_a8_upper_n"])) / abs(s["load_a8_upper_n"][0]))
        if s["load_a8_upper_n"][0] != 0 else float("nan"),
        "vector_eff_max_deg": float(np.max(s["vector_eff_deg"])),
        "engine_failed_steps": int(np.sum(s["engine_converged"] < 0.5)),
        "loops_in_control": sorted(set(s["in_control"].tolist())),
    }
