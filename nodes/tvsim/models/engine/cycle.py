"""The engine cycle: design point (sizing) and off-design evaluation (eq 24-31).

Stations (paper numbering): 0 free stream, 2 fan face, 21 fan exit core side, 13 fan exit
bypass side, 22 booster exit (when there is a booster), 25 HPC inlet, 3 HPC exit, 4 burner
exit, 41 HPT rotor inlet (after the HPT cooling re-enters), 44 HPT exit, 45 LPT inlet (after
the HPT duct and the LPT cooling), 5 LPT exit, 6 core at the mixer, 16 bypass at the mixer,
64 mixed out (after the mixer duct), 7 afterburner exit = nozzle inlet, 8 throat, 9 exit.

Off-design unknowns: N_L and N_H (relative), Z_f, [Z_b], Z_cH, Z_tL, Z_tH, plus the main
fuel flow when the power setting is not the fuel flow. Residuals (eq 26-31):
e1 LP power balance, e2 HP power balance, e3 HPT flow, e4 LPT flow, e5 mixer static
pressure, e6 nozzle throat flow, and with a booster e_b booster/HPC flow compatibility.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from tvsim.models.atmosphere import Ambient, isa
from tvsim.models.engine.afterburner import afterburner
from tvsim.models.engine.burner import burn_fuel, fuel_for_exit_temperature
from tvsim.models.engine.compressor import compress, compress_with_bleed
from tvsim.models.engine.duct import duct
from tvsim.models.engine.flowstation import P_STD, T_STD, FlowStation, Stations, corrected_flow, mix, split
from tvsim.models.engine.inlet import inlet
from tvsim.models.engine.maps import CompressorMap, MapTable, TurbineMap, k_compressor_lookup, k_surge_margin, k_turbine_lookup
from tvsim.models.engine.mixer import area_for_mach, mix_out, static_state
from tvsim.models.engine.nozzle import NozzleResult, k_nozzle_thrust, nozzle_result, nozzle_thrust, throat_capacity
from tvsim.models.engine.spec import EngineSpec
from tvsim.models.engine.turbine import expand
from tvsim.models.gas import GAS, area_ratio, pt_over_ps
from tvsim.errors import TvsimError
from tvsim.models.record import record

__all__ = ["Sizing", "OperatingInputs", "CyclePoint", "CycleModel", "RawEvaluation", "DesignError", "k_offdesign"]


class DesignError(TvsimError, ValueError):
    """The design specification cannot be met (e.g. no bypass ratio gives the mixer ratio)."""

    exit_code = 2


@dataclass(frozen=True)
class Sizing:
    """Design results that off-design needs: scaled maps, areas, design speeds and states."""

    fan: CompressorMap
    booster: CompressorMap | None
    hpc: CompressorMap
    hpt: TurbineMap
    lpt: TurbineMap
    a6_m2: float
    a16_m2: float
    a8_m2: float
    a9_m2: float
    nl_des_rpm: float
    nh_des_rpm: float
    tt2_des_k: float
    tt21_des_k: float
    tt25_des_k: float
    tt41_des_k: float
    tt45_des_k: float
    wf_des_kg_s: float
    w2_des_kg_s: float


@record
class OperatingInputs:
    """Off-design inputs besides the unknowns. ``a9_m2`` None keeps the design A9/A8."""

    altitude_m: float
    mach: float
    a8_m2: float
    a9_m2: float | None = None
    dt_isa_k: float = 0.0
    c_a8e: float = 1.0
    c_thr: float = 1.0
    vector_eff_rad: float = 0.0
    t7_k: float | None = None
    wf_ab_kg_s: float | None = None
    w_ext_w: float = 0.0


@record
class CyclePoint:
    """One evaluated operating point."""

    stations: Stations
    residuals: tuple[float, ...]
    nl_rpm: float
    nh_rpm: float
    wf_kg_s: float
    wf_ab_kg_s: float
    p_fan_w: float
    p_booster_w: float
    p_hpc_w: float
    p_hpt_w: float
    p_lpt_w: float
    hpt_pr: float
    lpt_pr: float
    fan_pr: float
    hpc_pr: float
    sm_fan_pct: float
    sm_hpc_pct: float
    nozzle: NozzleResult | None
    thrust_gross_n: float
    thrust_net_n: float
    thrust_axial_n: float
    thrust_normal_n: float
    ram_drag_n: float
    a8_eff_m2: float
    a9_m2: float
    p_amb_pa: float
    off_map: bool

    @property
    def airflow_kg_s(self) -> float:
        """Engine inlet airflow W2 [kg/s]."""
        return self.stations["2"].w

    @property
    def bypass_ratio(self) -> float:
        """W13 / W21 [-]."""
        return self.stations["13"].w / self.stations["21"].w

    @property
    def t41_k(self) -> float:
        """HPT rotor inlet total temperature [K]."""
        return self.stations["41"].tt

    @property
    def tsfc_kg_n_s(self) -> float:
        """(Wf + Wf_ab) / F_net [kg/(N s)]."""
        return (self.wf_kg_s + self.wf_ab_kg_s) / self.thrust_net_n if self.thrust_net_n > 0 else float("inf")


class ElementConstants(NamedTuple):
    """The engine file's loss, bleed and efficiency figures, as the compiled elements take them."""

    core_duct: float
    booster_duct: float
    burner_loss: float
    hpt_duct: float
    lpt_duct: float
    bypass_duct: float
    mixer_duct: float
    ab_lit_loss: float
    ab_unlit_loss: float
    burner_eff: float
    ab_eff: float
    lpt_frac_w25: float
    hpt_frac_w3: float
    frac_p: float
    frac_w: float
    hpt_mech_eff: float
    lpt_mech_eff: float
    cd8: float
    cfg: float
    lhv: float  # the fuel's lower heating value [J/kg]

    @classmethod
    def of(cls, s: EngineSpec) -> "ElementConstants":
        """The constants of an engine file, in this tuple's order.

        Parameters
        ----------
        s : EngineSpec
            The engine file's model.

        Returns
        -------
        ElementConstants
        """
        L, b = s.losses, s.bleeds
        return cls(*(float(v) for v in (
            L.core_duct, L.booster_duct, L.burner, L.hpt_duct, L.lpt_duct, L.bypass_duct, L.mixer_duct,
            L.afterburner_lit, L.afterburner_unlit, s.burner_eff, s.afterburner_eff, b.lpt_frac_w25, b.hpt_frac_w3,
            b.frac_p, b.frac_w, s.hpt.mech_eff, s.lpt.mech_eff, s.nozzle.cd8, s.nozzle.cfg, s.fuel.lhv_j_kg)))


class DesignConstants(NamedTuple):
    """What off-design takes from the sizing: mixer and nozzle areas, design temperatures."""

    a6_m2: float
    a16_m2: float
    a8_m2: float
    a9_m2: float
    tt2_des_k: float
    tt21_des_k: float
    tt25_des_k: float
    tt41_des_k: float
    tt45_des_k: float


# -- elements shared by the design point and the off-design kernel (compiled) -----------------
@njit(cache=True)
def _hpc_and_burner_air(k: ElementConstants, fs25: FlowStation, pr: float, eff: float):
    fs3, bleed_lpt, p_hpc = compress_with_bleed(fs25, pr, eff, k.lpt_frac_w25, k.frac_p, k.frac_w)
    cool_hpt = split(fs3, fs3.w * k.hpt_frac_w3)
    burner_in = split(fs3, fs3.w - cool_hpt.w)
    return fs3, bleed_lpt, cool_hpt, burner_in, p_hpc


@njit(cache=True)
def _burner(k: ElementConstants, burner_in: FlowStation, cool_hpt: FlowStation, wf: float):
    fs4 = burn_fuel(burner_in, wf, k.burner_eff, k.burner_loss, k.lhv)
    return fs4, mix(fs4, cool_hpt)


@njit(cache=True)
def _lpt_inlet(k: ElementConstants, fs44: FlowStation, bleed_lpt: FlowStation) -> FlowStation:
    return mix(duct(fs44, k.hpt_duct), bleed_lpt)


@njit(cache=True)
def _exhaust(k: ElementConstants, fs6: FlowStation, fs16: FlowStation, a6: float, a16: float, st6, st16,
             t7: float, wf_ab: float):
    """(64, 7, afterburner fuel); ``t7`` and ``wf_ab`` NaN when not given."""
    fs64 = duct(mix_out(fs6, fs16, a6, a16, st6, st16), k.mixer_duct)
    fs7, wfab = afterburner(fs64, k.ab_eff, k.ab_unlit_loss, k.ab_lit_loss, t7, wf_ab, k.lhv)
    return fs64, fs7, wfab


@njit(cache=True)
def _turbine_stage(tmap, fs_in: FlowStation, n_rel: float, tt_des: float, z: float):
    """(exit station, power [W], flow residual, PR, clamped) of a turbine on its map (eq 28-29)."""
    flow, pr, eff, off = k_turbine_lookup(tmap, n_rel / math.sqrt(fs_in.tt / tt_des), z)
    w_map = flow * fs_in.pt / math.sqrt(fs_in.tt)
    fs_out, power = expand(fs_in, pr, eff)
    return fs_out, power, (fs_in.w - w_map) / fs_in.w, pr, off


OFFDESIGN_STATIONS = ("2", "21", "13", "25", "3", "4", "41", "44", "45", "5", "6", "16", "64", "7")
_SCALARS = ("w2", "p_fan", "p_boost", "p_hpc", "p_hpt", "p_lpt", "pr_hpt", "pr_lpt", "pr_fan", "pr_hpc", "sm_fan",
            "sm_hpc", "fg", "fn", "fax", "fnorm", "ram", "a8_eff", "a9", "wf_ab")


@njit(cache=True)
def _station_table(stations: tuple) -> np.ndarray:
    """The flow stations as rows of FlowStation fields (w, tt, pt, far, h)."""
    table = np.empty((len(stations), 5))
    for i, fs in enumerate(stations):
        table[i, 0], table[i, 1], table[i, 2], table[i, 3], table[i, 4] = fs.w, fs.tt, fs.pt, fs.far, fs.h
    return table


@njit(cache=True)
def _thrusts(fg: float, ram_drag_n: float, vec_rad: float):
    """Gross, net, axial and normal thrust of gross thrust ``fg`` deflected by ``vec_rad`` (eq 37)."""
    return fg, fg - ram_drag_n, fg * math.cos(vec_rad) - ram_drag_n, fg * math.sin(vec_rad)


@njit(cache=True)
def k_offdesign(k_t: tuple, d_t: tuple, fan, booster, hpc, hpt, lpt, has_booster: bool,
                 nl_rel: float, nh_rel: float, z: np.ndarray, wf: float, fs2_tt: tuple, p_amb: float, v0: float,
                 a8_m2: float, a9_m2: float, c_a8e: float, c_thr: float, vec_rad: float, t7_k: float, wf_ab: float,
                 w_ext: float, full: bool):
    """One off-design evaluation (eq 24-31, 35, 37), compiled: see :meth:`CycleModel.evaluate`.

    Parameters
    ----------
    k_t, d_t, fan, booster, hpc, hpt, lpt, has_booster : tuple or bool
        :attr:`CycleModel.kernel_model`: constants, each map's ``kernel_args``, booster or not.
    nl_rel, nh_rel, z, wf : float or ndarray
        Spool speeds over design [-], map coefficients (Zf, [Zb], ZcH, ZtL, ZtH) [-], main fuel [kg/s].
    fs2_tt, p_amb, v0, a8_m2, a9_m2, c_a8e, c_thr, vec_rad, t7_k, wf_ab, w_ext : tuple or float
        :meth:`CycleModel.kernel_condition` (SI units, NaN for an input not given).
    full : bool
        Also thrust and surge margins.

    Returns
    -------
    tuple
        (residuals e1..e6 and e_b, stations (14, 5) in OFFDESIGN_STATIONS order, scalars in _SCALARS
        order, k_nozzle_thrust's tuple, clamped lookups per map, clamped surge-margin lookups).
    """
    k, d, fs2_t = ElementConstants(*k_t), DesignConstants(*d_t), FlowStation(*fs2_tt)
    zf = z[0]
    if has_booster:
        zb, zc, ztl, zth = z[1], z[2], z[3], z[4]
    else:
        zb, zc, ztl, zth = 0.0, z[1], z[2], z[3]
    off = np.zeros(5, dtype=np.bool_)
    # fan (eq: map flow at NL corrected, Zf)
    n_f = nl_rel / math.sqrt(fs2_t.tt / d.tt2_des_k)
    wc_f, pr_f, eff_f, off[0] = k_compressor_lookup(fan, n_f, zf)
    w2 = wc_f * (fs2_t.pt / P_STD) / math.sqrt(fs2_t.tt / T_STD)
    fs2 = split(fs2_t, w2)
    fs21f, _ = compress(fs2, pr_f, eff_f)
    fs25_t, p_boost, off[1] = _core_and_booster(has_booster, k, d, booster, fs21f, nl_rel, zb)
    e_b = 0.0
    n_c = nh_rel / math.sqrt(fs25_t.tt / d.tt25_des_k)
    wc_c, pr_c, eff_c, off[2] = k_compressor_lookup(hpc, n_c, zc)
    w25 = wc_c * (fs25_t.pt / P_STD) / math.sqrt(fs25_t.tt / T_STD)
    if has_booster:
        e_b = (fs25_t.w - w25) / fs25_t.w
        w_core = fs25_t.w
    else:
        w_core = w25
    fs25 = split(fs25_t, w_core)
    fs21 = split(fs21f, w_core)
    fs13 = split(fs21f, w2 - w_core)
    p_fan = w2 * (fs21f.h - fs2.h)
    fs3, bleed_lpt, cool_hpt, burner_in, p_hpc = _hpc_and_burner_air(k, fs25, pr_c, eff_c)
    fs4, fs41 = _burner(k, burner_in, cool_hpt, wf)
    fs44, p_hpt, e3, pr_h, off[3] = _turbine_stage(hpt, fs41, nh_rel, d.tt41_des_k, zth)  # eq 28
    fs45 = _lpt_inlet(k, fs44, bleed_lpt)
    fs5, p_lpt, e4, pr_l, off[4] = _turbine_stage(lpt, fs45, nl_rel, d.tt45_des_k, ztl)  # eq 29
    # power balances (eq 26, 27)
    e1 = (p_lpt * k.lpt_mech_eff - p_fan - p_boost) / max(p_lpt * k.lpt_mech_eff, 1.0)
    e2 = (p_hpt * k.hpt_mech_eff - p_hpc - w_ext) / max(p_hpt * k.hpt_mech_eff, 1.0)
    # mixer (eq 30)
    fs6 = duct(fs5, k.lpt_duct)
    fs16 = duct(fs13, k.bypass_duct)
    if fs16.w <= 0.0:  # reversed bypass: keep the residual defined and push back
        fs16 = split(fs16, 1e-6 * w2)
    st6, st16 = static_state(fs6, d.a6_m2), static_state(fs16, d.a16_m2)
    e5 = (st6[0] - st16[0]) / st6[0]
    fs64, fs7, wfab = _exhaust(k, fs6, fs16, d.a6_m2, d.a16_m2, st6, st16, t7_k, wf_ab)
    # nozzle throat (eq 31, 35)
    a8_eff = a8_m2 * k.cd8 * c_a8e
    cap, _ = throat_capacity(fs7, a8_eff, p_amb)
    e6 = (fs7.w - cap) / fs7.w
    res = np.array((e1, e2, e3, e4, e5, e6, e_b))
    stations = _station_table((fs2, fs21, fs13, fs25, fs3, fs4, fs41, fs44, fs45, fs5, fs6, fs16, fs64, fs7))
    a9 = a8_m2 * d.a9_m2 / d.a8_m2 if math.isnan(a9_m2) else a9_m2
    noz, fg, fn, fax, fnorm, sm_f, sm_c, sm_off = _performance(full, k, fan, hpc, fs7, a8_eff, a9, p_amb, c_thr,
                                                               w2 * v0, vec_rad, (n_f, wc_f, pr_f), (n_c, wc_c, pr_c))
    scalars = np.array((w2, p_fan, p_boost, p_hpc, p_hpt, p_lpt, pr_h, pr_l, pr_f, pr_c, sm_f, sm_c, fg, fn, fax,
                        fnorm, w2 * v0, a8_eff, a9, wfab))
    return res, stations, scalars, noz, off, sm_off


@njit(cache=True)
def _core_and_booster(has_booster: bool, k, d, booster, fs21f, nl_rel: float, zb: float):
    """The core duct and, with a booster, its map lookup at (NL corrected, Zb), compression and duct:
    (HPC inlet state at the booster's flow, booster power [W], booster lookup clamped)."""
    fs_c = duct(fs21f, k.core_duct)
    if not has_booster:
        return fs_c, 0.0, False
    n_b = nl_rel / math.sqrt(fs_c.tt / d.tt21_des_k)
    wc_b, pr_b, eff_b, off_b = k_compressor_lookup(booster, n_b, zb)
    w_core = wc_b * (fs_c.pt / P_STD) / math.sqrt(fs_c.tt / T_STD)
    fs22, p_boost = compress(split(fs_c, w_core), pr_b, eff_b)
    return duct(fs22, k.booster_duct), p_boost, off_b


@njit(cache=True)
def _performance(full: bool, k, fan, hpc, fs7, a8_eff: float, a9: float, p_amb: float, c_thr: float, ram: float,
                 vec_rad: float, fan_point: tuple, hpc_point: tuple):
    """Nozzle thrust, gross/net/axial/normal thrust (eq 37) and the fan and HPC surge margins at their
    (corrected speed, corrected flow, PR); zeros unless ``full``. Returns them and the margins' clamps."""
    noz = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0, False)
    fg = fn = fax = fnorm = sm_f = sm_c = 0.0
    sm_off = np.zeros(2, dtype=np.bool_)
    if full:
        noz = k_nozzle_thrust(fs7, a8_eff, a9, p_amb, k.cfg, c_thr)
        fg, fn, fax, fnorm = _thrusts(noz[0], ram, vec_rad)
        sm_f, sm_off[0] = k_surge_margin(fan, *fan_point)
        sm_c, sm_off[1] = k_surge_margin(hpc, *hpc_point)
    return noz, fg, fn, fax, fnorm, sm_f, sm_c, sm_off


def _isentropic_mach(pt_over_ps: float, g: float) -> float:
    """The Mach number of a total-to-static pressure ratio."""
    return math.sqrt(2.0 / (g - 1.0) * (pt_over_ps ** ((g - 1.0) / g) - 1.0))


class CycleModel:
    """Design point and off-design evaluation of one engine specification.

    Parameters
    ----------
    spec : EngineSpec
        The validated engine file.
    tables : dict
        Map tables by name (``config/maps/NAME.json``), from :func:`tvsim.loaders.load_engine`.
    """

    def __init__(self, spec: EngineSpec, tables: dict[str, MapTable]) -> None:
        self.spec = spec
        self.tables = tables
        self.k = ElementConstants.of(spec)
        self.design_point, self.sizing = self._design()
        z = self.sizing
        self.d = DesignConstants(*(float(v) for v in (z.a6_m2, z.a16_m2, z.a8_m2, z.a9_m2, z.tt2_des_k, z.tt21_des_k,
                                                      z.tt25_des_k, z.tt41_des_k, z.tt45_des_k)))
        self._maps = (z.fan, z.booster or z.fan, z.hpc, z.hpt, z.lpt)  # the booster slot unused without one
        self._kernel_model = (tuple(self.k), tuple(self.d), *(m.kernel_args for m in self._maps), z.booster is not None)
        self._inlet_key: tuple | None = None  # the flight condition of the last evaluation ...
        self._inlet_val: tuple = ()  # ... and its (ambient, inlet state per kg/s, flight speed)

    @property
    def kernel_model(self) -> tuple:
        """The engine's arguments of :func:`k_offdesign` (constants, maps, booster or not)."""
        return self._kernel_model

    def kernel_condition(self, op: OperatingInputs) -> tuple:
        """The flight condition and nozzle arguments of :func:`k_offdesign`.

        Parameters
        ----------
        op : OperatingInputs
            Flight condition and nozzle.

        Returns
        -------
        tuple
            (engine face per kg/s, p_amb, flight speed, A8, A9, C_A8e, C_thR, vector angle, T7,
            afterburner fuel, extraction), NaN for None.
        """
        amb, fs2_t, v0 = self._freestream(op)
        nan = math.nan
        return (tuple(fs2_t), amb.p_pa, v0, float(op.a8_m2), nan if op.a9_m2 is None else float(op.a9_m2),
                float(op.c_a8e), float(op.c_thr), float(op.vector_eff_rad), nan if op.t7_k is None else float(op.t7_k),
                nan if op.wf_ab_kg_s is None else float(op.wf_ab_kg_s), float(op.w_ext_w))

    def count_clamped(self, maps, surge_margins) -> None:
        """Add clamped lookups to the maps' off-map counters.

        Parameters
        ----------
        maps : sequence of int or bool
            Clamped lookups per map (fan, booster slot, HPC, HPT, LPT).
        surge_margins : sequence of int or bool
            Clamped surge-margin lookups (fan, HPC), counted on those maps.
        """
        for m, c in zip(self._maps, maps):  # the booster slot is never clamped without one
            m.count(c)
        self.sizing.fan.count(surge_margins[0])
        self.sizing.hpc.count(surge_margins[1])

    def _freestream(self, op: OperatingInputs):
        """(ambient, engine-face state for 1 kg/s, flight speed) at the flight condition; the same
        for every Newton iteration and step at one condition, so kept for the last one."""
        key = (op.altitude_m, op.dt_isa_k, op.mach)
        if key != self._inlet_key:
            amb = isa(op.altitude_m, op.dt_isa_k)
            fs2_t, v0 = inlet(1.0, amb, op.mach, self.spec.inlet_ram_recovery, self.spec.losses.inlet_duct)
            self._inlet_key, self._inlet_val = key, (amb, fs2_t, v0)
        return self._inlet_val

    # -- design point -------------------------------------------------------------------
    def _design_cycle(self, w2: float, bpr: float):
        s, L, d = self.spec, self.spec.losses, self.spec.design
        amb = isa(d.altitude_m, d.dt_isa_k)
        fs2, v0 = inlet(w2, amb, d.mach, s.inlet_ram_recovery, L.inlet_duct)
        fs21f, p_fan = compress(fs2, s.fan.pr, s.fan.eff)
        w_core = w2 / (1.0 + bpr)
        fs21 = fs21f.with_w(w_core)
        fs13 = fs21f.with_w(w2 - w_core)
        p_boost = 0.0
        fs22 = None
        fs_c = duct(fs21, L.core_duct)
        if s.booster is not None:
            fs22, p_boost = compress(fs_c, s.booster.pr, s.booster.eff)
            fs_c = duct(fs22, L.booster_duct)
        fs25 = fs_c
        fs3, bleed_lpt, cool_hpt, burner_in, p_hpc = _hpc_and_burner_air(self.k, fs25, s.hpc.pr, s.hpc.eff)
        wf = fuel_for_exit_temperature(burner_in, d.t4_k, s.burner_eff, self.k.lhv)
        fs4, fs41 = _burner(self.k, burner_in, cool_hpt, wf)
        p_hpt = (p_hpc + s.w_ext_w) / s.hpt.mech_eff
        hpt_pr = GAS.work_to_pr(fs41.tt, p_hpt / fs41.w, s.hpt.eff, fs41.far)
        fs44, _ = expand(fs41, hpt_pr, s.hpt.eff)
        fs45 = _lpt_inlet(self.k, fs44, bleed_lpt)
        p_lpt = (p_fan + p_boost) / s.lpt.mech_eff
        lpt_pr = GAS.work_to_pr(fs45.tt, p_lpt / fs45.w, s.lpt.eff, fs45.far)
        fs5, _ = expand(fs45, lpt_pr, s.lpt.eff)
        fs6 = duct(fs5, L.lpt_duct)
        fs16 = duct(fs13, L.bypass_duct)
        st = {"2": fs2, "21": fs21, "13": fs13, "25": fs25, "3": fs3, "4": fs4, "41": fs41, "44": fs44,
              "45": fs45, "5": fs5, "6": fs6, "16": fs16}
        if fs22 is not None:
            st["22"] = fs22
        powers = dict(p_fan=p_fan, p_booster=p_boost, p_hpc=p_hpc, p_hpt=p_hpt * s.hpt.mech_eff, p_lpt=p_lpt * s.lpt.mech_eff)
        return amb, v0, st, wf, hpt_pr, lpt_pr, bleed_lpt, powers

    def _design_exhaust(self, amb: Ambient, st: dict[str, FlowStation]):
        d, s = self.spec.design, self.spec
        fs6, fs16 = st["6"], st["16"]
        if d.mixer_bypass_mach is not None:  # pyCycle's: the bypass Mach given, the core's for equal statics
            a16 = area_for_mach(fs16, d.mixer_bypass_mach)
            ps16 = static_state(fs16, a16)[0]
            if fs6.pt <= ps16 * 1.0001:
                raise DesignError(f"design: the core total pressure {fs6.pt:.0f} Pa is below the bypass static pressure "
                                  f"{ps16:.0f} Pa at the mixer (lower mixer_bypass_mach)")
            m6 = _isentropic_mach(fs6.pt / ps16, GAS.gamma(fs6.tt, fs6.far))
            if m6 >= 1.0:
                raise DesignError(f"design: core Mach at the mixer would be {m6:.2f} >= 1 (raise mixer_bypass_mach)")
            a6 = area_for_mach(fs6, m6)
            st6 = static_state(fs6, a6)
        else:
            a6 = area_for_mach(fs6, d.mixer_core_mach)
            st6 = static_state(fs6, a6)
            ps6 = st6[0]
            if fs16.pt <= ps6 * 1.0001:
                raise DesignError(
                    f"design: the bypass total pressure {fs16.pt:.0f} Pa is below the core static pressure "
                    f"{ps6:.0f} Pa at the mixer (raise fan PR or the mixer_core_mach)"
                )
            m16 = _isentropic_mach(fs16.pt / ps6, GAS.gamma(fs16.tt))
            if m16 >= 1.0:
                raise DesignError(f"design: bypass Mach at the mixer would be {m16:.2f} >= 1 (lower mixer_core_mach)")
            a16 = area_for_mach(fs16, m16)
        t7 = math.nan if d.t7_k is None else float(d.t7_k)
        fs64, fs7, wfab = _exhaust(self.k, fs6, fs16, a6, a16, st6, static_state(fs16, a16), t7, math.nan)
        # throat and exit: choked throat at design; A9 for full expansion (or a fixed ratio)
        g7 = GAS.gamma(fs7.tt, fs7.far)
        a8_eff = fs7.w / throat_capacity(fs7, 1.0, amb.p_pa)[0]
        a8 = a8_eff / s.nozzle.cd8
        npr = fs7.pt / amb.p_pa
        if s.nozzle.design_expansion == "full" and npr > pt_over_ps(1.0, g7):
            m9 = math.sqrt(2.0 / (g7 - 1.0) * (npr ** ((g7 - 1.0) / g7) - 1.0))
            a9 = a8_eff * area_ratio(m9, g7)
        else:
            a9 = a8 * (s.nozzle.a9_over_a8 or 1.0)
        return a6, a16, fs64, fs7, wfab, a8, a9

    def _design(self) -> tuple[CyclePoint, Sizing]:
        d, s = self.spec.design, self.spec

        def mixer_ratio_error(bpr: float) -> float:
            st = self._design_cycle(1.0, bpr)[2]
            return st["6"].pt / st["16"].pt - d.mixer_pt_ratio

        bpr = d.bypass_ratio if d.bypass_ratio is not None else self._solve_bpr(mixer_ratio_error)
        w2 = d.airflow_kg_s or 1.0
        for _ in range(3 if d.thrust_net_n else 1):
            amb, v0, st, wf, hpt_pr, lpt_pr, bleed, pw = self._design_cycle(w2, bpr)
            a6, a16, fs64, fs7, wfab, a8, a9 = self._design_exhaust(amb, st)
            noz = nozzle_thrust(fs7, a8 * s.nozzle.cd8, a9, amb.p_pa, s.nozzle.cfg, 1.0)
            fn = noz.thrust_gross_n - w2 * v0
            if d.thrust_net_n:
                w2 *= d.thrust_net_n / fn
        st = dict(st, **{"64": fs64, "7": fs7})
        t = self.tables
        fs2, fs25, fs41, fs45 = st["2"], st["25"], st["41"], st["45"]
        wp = lambda fs: fs.w * math.sqrt(fs.tt) / fs.pt  # noqa: E731
        fan = CompressorMap.scaled(t[s.fan.map], corrected_flow(fs2), s.fan.pr, s.fan.eff)
        booster = None
        if s.booster is not None:
            fsb = duct(st["21"], s.losses.core_duct)
            booster = CompressorMap.scaled(t[s.booster.map], corrected_flow(fsb), s.booster.pr, s.booster.eff)
        hpc = CompressorMap.scaled(t[s.hpc.map], corrected_flow(fs25), s.hpc.pr, s.hpc.eff)
        hpt = TurbineMap.scaled(t[s.hpt.map], wp(fs41), hpt_pr, s.hpt.eff)
        lpt = TurbineMap.scaled(t[s.lpt.map], wp(fs45), lpt_pr, s.lpt.eff)
        sizing = Sizing(fan, booster, hpc, hpt, lpt, a6, a16, a8, a9, d.nl_rpm, d.nh_rpm, fs2.tt, st["21"].tt,
                        fs25.tt, fs41.tt, fs45.tt, wf, w2)
        stations = Stations(tuple(st), [list(fs) for fs in st.values()])
        point = CyclePoint(
            stations=stations, residuals=(), nl_rpm=d.nl_rpm, nh_rpm=d.nh_rpm, wf_kg_s=wf, wf_ab_kg_s=wfab,
            p_fan_w=pw["p_fan"], p_booster_w=pw["p_booster"], p_hpc_w=pw["p_hpc"], p_hpt_w=pw["p_hpt"],
            p_lpt_w=pw["p_lpt"], hpt_pr=hpt_pr, lpt_pr=lpt_pr, fan_pr=s.fan.pr, hpc_pr=s.hpc.pr,
            sm_fan_pct=fan.surge_margin_pct(1.0, corrected_flow(fs2), s.fan.pr),
            sm_hpc_pct=hpc.surge_margin_pct(1.0, corrected_flow(fs25), s.hpc.pr),
            nozzle=noz, thrust_gross_n=noz.thrust_gross_n, thrust_net_n=noz.thrust_gross_n - w2 * v0,
            thrust_axial_n=noz.thrust_gross_n - w2 * v0, thrust_normal_n=0.0, ram_drag_n=w2 * v0,
            a8_eff_m2=a8 * s.nozzle.cd8, a9_m2=a9, p_amb_pa=amb.p_pa, off_map=False,
        )
        return point, sizing

    @staticmethod
    def _solve_bpr(f) -> float:
        from scipy.optimize import brentq

        lo, hi = 0.05, 4.0
        try:
            return brentq(f, lo, hi, xtol=1e-12)
        except ValueError:
            raise DesignError(
                f"design: no bypass ratio in [{lo}, {hi}] gives the requested mixer_pt_ratio "
                f"(ratio at the ends: {f(lo) :+.3f}, {f(hi):+.3f} from the target)"
            ) from None

    # -- off-design ---------------------------------------------------------------------
    @property
    def n_z(self) -> int:
        """Number of map coefficients among the unknowns (4, or 5 with a booster)."""
        return 5 if self.sizing.booster is not None else 4

    def z_design(self) -> tuple[float, ...]:
        """Map coefficients of the design point: (Zf, [Zb], ZcH, ZtL, ZtH).

        Returns
        -------
        tuple[float, ...]
        """
        z = self.sizing
        zs = [z.fan.z_design] + ([z.booster.z_design] if z.booster else []) + [z.hpc.z_design, z.lpt.z_design, z.hpt.z_design]
        return tuple(zs)

    def evaluate_raw(self, nl_rel: float, nh_rel: float, z, wf: float, op: OperatingInputs, full: bool = True) -> "RawEvaluation":
        """The compiled evaluation at these unknowns as arrays (what :meth:`point_of` names).

        Parameters
        ----------
        nl_rel : float
            Low-pressure spool speed over its design speed [-].
        nh_rel : float
            High-pressure spool speed over its design speed [-].
        z : sequence of float
            Map coefficients (Zf, [Zb], ZcH, ZtL, ZtH): where each map is read on its third axis [-].
        wf : float
            Main-burner fuel flow [kg/s].
        op : OperatingInputs
            Flight condition and nozzle.
        full : bool, optional
            Also thrust and surge margins.

        Returns
        -------
        RawEvaluation
        """
        cond = self.kernel_condition(op)
        res, stations, scalars, noz, off, sm_off = k_offdesign(
            *self.kernel_model, float(nl_rel), float(nh_rel), np.asarray(z, dtype=float), float(wf), *cond, full)
        any_off = bool(off.any())
        if any_off or sm_off[0] or sm_off[1]:  # the margins are not looked up (none clamped) unless full
            self.count_clamped(off, sm_off)
        if self.sizing.booster is None:
            res = res[:6]
        return RawEvaluation(res, stations, scalars, noz, any_off, float(nl_rel), float(nh_rel), float(wf), cond[1], full)

    def evaluate(
        self, nl_rel: float, nh_rel: float, z: tuple[float, ...], wf: float, op: OperatingInputs, full: bool = True
    ) -> CyclePoint:
        """Evaluate the cycle at given speeds, map coefficients and fuel flow.

        Returns the point with ``residuals`` = (e1, e2, e3, e4, e5, e6[, e_b]); e1 and e2
        are the LP and HP power imbalances (eq 26-27), the others the flow and pressure
        matches (eq 28-31). With ``full`` False, thrust and margins are not computed. The
        arithmetic is one compiled call (:func:`k_offdesign`).

        Parameters
        ----------
        nl_rel : float
            Low-pressure spool speed over its design speed [-].
        nh_rel : float
            High-pressure spool speed over its design speed [-].
        z : tuple[float, ...]
            Map coefficients (Zf, [Zb], ZcH, ZtL, ZtH): where each map is read on its third axis [-].
        wf : float
            Main-burner fuel flow [kg/s].
        op : OperatingInputs
            Flight condition and nozzle.
        full : bool, optional
            Also thrust and surge margins.

        Returns
        -------
        CyclePoint
        """
        return self.point_of(self.evaluate_raw(nl_rel, nh_rel, z, wf, op, full))

    def point_of(self, raw: "RawEvaluation") -> CyclePoint:
        """The :class:`CyclePoint` of an evaluation.

        Parameters
        ----------
        raw : RawEvaluation
            What :meth:`evaluate_raw` returned.

        Returns
        -------
        CyclePoint
        """
        (_, p_fan, p_boost, p_hpc, p_hpt, p_lpt, pr_hpt, pr_lpt, pr_fan, pr_hpc, sm_fan, sm_hpc, fg, fn, fax, fnorm, ram,
         a8_eff, a9, wf_ab) = raw.scalars.tolist()  # _SCALARS
        sz = self.sizing
        return CyclePoint(
            stations=Stations(OFFDESIGN_STATIONS, raw.stations.tolist()),
            residuals=tuple(raw.residuals.tolist()), nl_rpm=raw.nl_rel * sz.nl_des_rpm, nh_rpm=raw.nh_rel * sz.nh_des_rpm,
            wf_kg_s=raw.wf_kg_s, wf_ab_kg_s=wf_ab, p_fan_w=p_fan, p_booster_w=p_boost, p_hpc_w=p_hpc, p_hpt_w=p_hpt,
            p_lpt_w=p_lpt, hpt_pr=pr_hpt, lpt_pr=pr_lpt, fan_pr=pr_fan, hpc_pr=pr_hpc, sm_fan_pct=sm_fan,
            sm_hpc_pct=sm_hpc, nozzle=nozzle_result(raw.nozzle) if raw.full else None, thrust_gross_n=fg,
            thrust_net_n=fn, thrust_axial_n=fax, thrust_normal_n=fnorm, ram_drag_n=ram, a8_eff_m2=a8_eff, a9_m2=a9,
            p_amb_pa=raw.p_amb_pa, off_map=raw.off_map,
        )


class RawEvaluation(NamedTuple):
    """One off-design evaluation as the compiled kernel returns it (:meth:`CycleModel.evaluate_raw`)."""

    residuals: np.ndarray  # e1..e6[, e_b]
    stations: np.ndarray  # (14, 5): OFFDESIGN_STATIONS x FlowStation fields
    scalars: np.ndarray  # in _SCALARS order
    nozzle: tuple  # k_nozzle_thrust's values (zeros when not full)
    off_map: bool
    nl_rel: float
    nh_rel: float
    wf_kg_s: float
    p_amb_pa: float
    full: bool
