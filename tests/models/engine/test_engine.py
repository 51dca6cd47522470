"""The turbofan: design reproduced off-design, closure, trends of the paper, transients."""

from __future__ import annotations

import numpy as np
import pytest

from tvsim.errors import ConfigError
from tvsim.loaders import load_engine
from tvsim.models.engine.cycle import CycleModel, OperatingInputs
from tvsim.models.engine.solver import pairwise_sum
from tvsim.models.engine.steady import PowerSetting, solve_pla, solve_steady
from tvsim.models.engine.transient import Engine, EngineInputs


@pytest.fixture(scope="module")
def model() -> CycleModel:
    return CycleModel(*load_engine("default"))


@pytest.fixture(scope="module")
def reference() -> CycleModel:
    return CycleModel(*load_engine("reference_mixedflow"))


def _op(m, alt=0.0, mach=0.0, **kw):
    return OperatingInputs(altitude_m=alt, mach=mach, a8_m2=kw.pop("a8_m2", m.sizing.a8_m2), **kw)


@pytest.mark.parametrize("name", ["model", "reference"])
def test_off_design_at_design_reproduces_design(name, request):
    m = request.getfixturevalue(name)
    d = m.design_point
    spec = m.spec.design
    op = OperatingInputs(altitude_m=spec.altitude_m, mach=spec.mach, a8_m2=m.sizing.a8_m2, t7_k=spec.t7_k)
    r = solve_steady(m, PowerSetting("wf", d.wf_kg_s), op)
    assert r.success and r.residual_norm < 1e-9
    assert r.point.thrust_net_n == pytest.approx(d.thrust_net_n, rel=1e-6)
    assert r.point.airflow_kg_s == pytest.approx(d.airflow_kg_s, rel=1e-6)
    assert r.point.nl_rpm == pytest.approx(d.nl_rpm, rel=1e-6)


def test_reference_design_meets_its_targets(reference):
    d = reference.design_point
    assert d.thrust_net_n == pytest.approx(24465.38, rel=1e-6)
    assert d.stations["6"].pt / d.stations["16"].pt == pytest.approx(1.05, rel=1e-9)
    assert d.stations["4"].tt == pytest.approx(1777.78, abs=1e-3)
    assert d.stations["7"].tt == pytest.approx(1888.89, abs=1e-3)
    assert d.nozzle.regime == "supersonic" and d.nozzle.p9_pa == pytest.approx(d.p_amb_pa, rel=1e-6)


def test_mass_and_energy_close(model):
    r = solve_pla(model, 90.0, 0.0, 0.0)
    p = r.point
    st = p.stations
    assert st["7"].w == pytest.approx(st["2"].w + p.wf_kg_s + p.wf_ab_kg_s, rel=1e-9)
    s = model.spec
    assert abs(p.p_lpt_w * s.lpt.mech_eff - p.p_fan_w) / p.p_fan_w < 1e-8
    assert abs(p.p_hpt_w * s.hpt.mech_eff - p.p_hpc_w) / p.p_hpc_w < 1e-8


@pytest.mark.parametrize("alt, mach", [(0.0, 0.0), (10000.0, 0.8)])
def test_thrust_and_airflow_rise_with_pla(model, alt, mach):
    pts = [solve_pla(model, pla, alt, mach) for pla in (10, 30, 50, 70, 80, 95, 110)]
    assert all(r.success for r in pts)
    thrust = [r.point.thrust_net_n for r in pts]
    air = [r.point.airflow_kg_s for r in pts]
    assert all(b > a for a, b in zip(thrust, thrust[1:])), thrust
    assert all(b >= a * (1 - 1e-6) for a, b in zip(air, air[1:])), air
    assert air[3] > air[0] * 1.3


def test_closing_a8_raises_lpt_back_pressure_and_lowers_nl(model):
    wf = 1.2
    open_ = solve_steady(model, PowerSetting("wf", wf), _op(model))
    closed = solve_steady(model, PowerSetting("wf", wf), _op(model, a8_m2=0.92 * model.sizing.a8_m2))
    assert open_.success and closed.success
    assert closed.point.stations["5"].pt > open_.point.stations["5"].pt
    assert closed.point.lpt_pr < open_.point.lpt_pr
    assert closed.point.nl_rpm < open_.point.nl_rpm


def test_vector_coefficients_at_fixed_fuel(model):
    wf = 0.53
    base = solve_steady(model, PowerSetting("wf", wf), _op(model, 10000.0, 0.8))
    defl = solve_steady(model, PowerSetting("wf", wf), _op(model, 10000.0, 0.8, c_a8e=0.935))
    thr = solve_steady(model, PowerSetting("wf", wf), _op(model, 10000.0, 0.8, c_thr=0.995))
    assert defl.point.nl_rpm < base.point.nl_rpm
    assert defl.point.airflow_kg_s < base.point.airflow_kg_s
    # the mixed-flow model: the squeezed bypass pushes a little more air into the core, so
    # T41 moves by well under 1 % (the paper: "little effect on turbine front temperature")
    assert abs(defl.point.t41_k / base.point.t41_k - 1.0) < 0.01
    assert thr.point.thrust_gross_n == pytest.approx(0.995 * base.point.thrust_gross_n, rel=1e-6)
    assert thr.point.nl_rpm == pytest.approx(base.point.nl_rpm, rel=1e-9)


@pytest.mark.parametrize("integrator", ["euler", "heun"])
def test_transient_settles_on_the_steady_solution(model, integrator):
    eng = Engine(model, integrator=integrator)
    op = _op(model)
    state = eng.initial_state(EngineInputs(0.9, op))
    inputs = EngineInputs(1.3, op)
    for _ in range(300):
        state = eng.step(state, inputs)
        assert np.isfinite(state.nl_rpm) and state.converged
    ss = solve_steady(model, PowerSetting("wf", 1.3), op).point
    assert state.point.nl_rpm == pytest.approx(ss.nl_rpm, rel=1e-3)
    assert state.point.nh_rpm == pytest.approx(ss.nh_rpm, rel=1e-3)
    assert state.point.thrust_net_n == pytest.approx(ss.thrust_net_n, rel=1e-3)


def test_a_steps_point_is_the_evaluation_at_its_solution(model):
    """The compiled solve hands back the kernel outputs of the evaluation at the solution it returns."""
    eng = Engine(model)
    op = _op(model)
    state = eng.initial_state(EngineInputs(0.9, op))
    for wf in (1.3, 1.3, 0.7):
        new = eng.step(state, EngineInputs(wf, op))
        again = model.evaluate(state.nl_rpm / model.sizing.nl_des_rpm, state.nh_rpm / model.sizing.nh_des_rpm,
                               new.z, wf, op, full=True)
        assert new.converged and new.point == again
        state = new


def test_pairwise_sum_is_numpys_sum_bit_for_bit():
    """The Broyden update's sums keep numpy's order, so the compiled solve repeats the Python one's bits."""
    rng = np.random.default_rng(7)
    for n in range(1, 40):
        for _ in range(50):
            a = rng.normal(size=n) * 10.0 ** rng.integers(-8, 8, size=n)
            assert pairwise_sum(a) == np.sum(a)


def test_failed_step_keeps_last_good_state(model):
    eng = Engine(model)
    op = _op(model)
    state = eng.initial_state(EngineInputs(1.0, op))
    bad = eng.step(state, EngineInputs(-5.0, op))  # negative fuel: no solution
    assert not bad.converged and bad.failed_steps == 1
    assert bad.nl_rpm == state.nl_rpm and bad.point is state.point
    assert np.isfinite(bad.residual_norm)


def test_bad_engine_file(tmp_path):
    text = (load_engine.__globals__["engine_path"](None)).read_text().replace("pr: 4.2", "pr: 0.5")
    p = tmp_path / "e.yaml"
    p.write_text(text)
    with pytest.raises(ConfigError, match=r"e\.yaml: fan\.pr: Input should be greater than 1"):
        load_engine(p)
    p.write_text(text.replace("pr: 0.5", "pr: 4.2").replace("map: AXI5", "map: AXI6"))
    with pytest.raises(ConfigError, match=r"fan\.map: must be one of \["):
        load_engine(p)


def test_steady_vector_takes_the_nozzle_models_coefficients(run_cli, model):
    """steady --vector-deg: C_A8e, C_thR and the effective angle are the nozzle model's at the solved point (a
    fixed point of engine and nozzle); --paper-curves takes the fits of the paper's curves and says so."""
    import json

    from tvsim.loaders import load_nozzle
    from tvsim.models.nozzle.estimator import engine_coefficients

    d = json.loads(run_cli("steady", "--alt", "0", "--mach", "0", "--pla", "110", "--vector-deg", "20", "--json",
                           check_rc=0).stdout)
    assert d["coefficients_from"] == "nozzle model" and d["success"]
    res = solve_pla(model, 110.0, 0.0, 0.0, c_a8e=d["c_a8e"], c_thr=d["c_thr"], vector_eff_rad=np.radians(d["vector_eff_deg"]))
    again = engine_coefficients(load_nozzle(), res.point, res.point.a8_eff_m2 / (model.spec.nozzle.cd8 * d["c_a8e"]), 20.0)
    assert again == pytest.approx((d["c_a8e"], d["c_thr"], np.radians(d["vector_eff_deg"])), abs=1e-6)
    assert 0.9 < d["c_a8e"] < 0.97 and 0.98 < d["c_thr"] < 1.0
    p = json.loads(run_cli("steady", "--alt", "0", "--mach", "0", "--pla", "110", "--vector-deg", "20", "--paper-curves",
                           "--json", check_rc=0).stdout)
    assert p["coefficients_from"].startswith("paper's curves") and p["c_a8e"] == pytest.approx(0.935)


@pytest.mark.parametrize("lhv", [43.124e6, 44.8439e6])
def test_the_burner_releases_the_fuels_heating_value(lhv):
    """Energy balance of the burner for kerosene and for pyCycle's Jet-A(g): air at 298.15 K burnt at full
    efficiency, the products cooled back to 298.15 K give up the fuel's LHV per kg of fuel; and the fuel for an
    exit temperature is the inverse of burning it."""
    from tvsim.models.engine.burner import burn_fuel, fuel_for_exit_temperature
    from tvsim.models.engine.flowstation import FlowStation
    from tvsim.models.gas.thermo import T_REF, k_h

    air = FlowStation(10.0, T_REF, 1.0e6, 0.0, k_h(T_REF, 0.0))
    wf = 0.2
    out = burn_fuel(air, wf, 1.0, 0.0, lhv)
    released = out.w * (out.h - k_h(T_REF, out.far))  # enthalpy above the products at the reference temperature
    assert released == pytest.approx(wf * lhv, rel=1e-9)
    assert fuel_for_exit_temperature(air, out.tt, 1.0, lhv) == pytest.approx(wf, rel=1e-9)


def test_the_reference_case_burns_pycycles_fuel(reference):
    """config/engine/reference_mixedflow.yaml takes pyCycle's fuel convention (its elements' heat of combustion,
    44.84 MJ/kg): its main-burner fuel-air ratio is then pyCycle's published one. Published: OpenMDAO/pyCycle
    example_cycles/tests/benchmark_mixedflow_turbofan.py (Apache-2.0), FAR_core 0.0311108 (fuel over the
    burner's inlet flow)."""
    from tvsim.models.gas.thermo import LHV_ELEMENTS_J_KG

    assert reference.spec.fuel.lhv_j_kg == pytest.approx(LHV_ELEMENTS_J_KG, rel=1e-5)
    d = reference.design_point
    assert d.stations["4"].far == pytest.approx(0.0311108, rel=0.015)  # the burner's exit, before the cooling air
    assert d.wf_ab_kg_s / d.stations["64"].w == pytest.approx(0.0387162, rel=0.015)  # FAR_ab: over the afterburner's inflow
    assert d.airflow_kg_s / 0.45359237 == pytest.approx(53.83467876, rel=0.005)  # W [lbm/s]
    # pyCycle's mixer: the bypass stream at Mach 0.4463, the core's area for equal static pressures
    from tvsim.models.engine.mixer import static_state

    ps16, m16, _ = static_state(d.stations["16"], reference.sizing.a16_m2)
    ps6, m6, _ = static_state(d.stations["6"], reference.sizing.a6_m2)
    assert m16 == pytest.approx(0.4463, rel=1e-9) and ps6 == pytest.approx(ps16, rel=1e-9) and 0.4 < m6 < 0.7
    assert d.thrust_gross_n / 4.4482216152605 == pytest.approx(6802.813118, rel=0.005)  # Fg [lbf]
    assert d.stations["3"].tt * 1.8 == pytest.approx(1287.084732, rel=0.005)  # Tt3 [degR]
