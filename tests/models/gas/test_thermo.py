"""Gas model: known property values, continuity at the polynomial split, inversions."""

from __future__ import annotations

import math

import pytest

from tvsim.models.gas import GAS, flow_function, mach_from_flow_function, q_lambda, lambda_from_mach
from tvsim.models.gas.flow import impulse_mach, mach_from_area_ratio, area_ratio, tt_over_ts


def test_air_at_300k():
    assert GAS.cp(300.0) == pytest.approx(1005.0, rel=3e-3)
    assert GAS.gamma(300.0) == pytest.approx(1.400, abs=2e-3)
    assert GAS.r() == pytest.approx(287.05, rel=1e-4)


def test_products_are_heavier_in_cp_and_stoich_far():
    assert GAS.far_stoich == pytest.approx(0.068, abs=0.002)
    assert GAS.cp(1600.0, 0.03) > GAS.cp(1600.0, 0.0)
    assert 1.27 < GAS.gamma(1700.0, 0.03) < 1.31


@pytest.mark.parametrize("far", [0.0, 0.02, 0.05])
def test_continuous_at_1000k(far):
    lo, hi = 1000.0 - 1e-9, 1000.0 + 1e-9
    assert GAS.cp(lo, far) == pytest.approx(GAS.cp(hi, far), rel=1e-4)
    assert GAS.h(lo, far) == pytest.approx(GAS.h(hi, far), abs=200.0)
    assert GAS.phi(lo, far) == pytest.approx(GAS.phi(hi, far), abs=0.5)


@pytest.mark.parametrize("t", [220.0, 600.0, 1400.0, 2100.0])
def test_inversions_round_trip(t):
    assert GAS.t_from_h(GAS.h(t, 0.03), 0.03, 500.0) == pytest.approx(t, abs=1e-6)
    assert GAS.t_from_phi(GAS.phi(t, 0.03), 0.03, 500.0) == pytest.approx(t, abs=1e-6)


def test_compression_then_expansion_is_reversible_at_unit_efficiency():
    t2, dh = GAS.compress(288.15, 10.0, 1.0)
    t3, dh2 = GAS.expand(t2, 10.0, 1.0)
    assert t3 == pytest.approx(288.15, abs=1e-6) and dh2 == pytest.approx(dh, rel=1e-9)
    assert GAS.work_to_pr(t2, dh, 1.0) == pytest.approx(10.0, rel=1e-8)


def test_gas_dynamic_functions():
    g, r = 1.4, 287.05
    m, choked = mach_from_flow_function(flow_function(0.5, g, r), g, r)
    assert m == pytest.approx(0.5, abs=1e-10) and not choked
    assert mach_from_flow_function(1.1 * flow_function(1.0, g, r), g, r) == (1.0, True)
    assert area_ratio(2.0, g) == pytest.approx(1.6875, rel=1e-4)
    assert mach_from_area_ratio(1.6875, g, True) == pytest.approx(2.0, abs=1e-6)
    assert q_lambda(1.0, g) == pytest.approx(1.0, abs=1e-12)
    assert q_lambda(lambda_from_mach(0.5, g), g) == pytest.approx(area_ratio(1.0, g) / area_ratio(0.5, g), rel=1e-9)
    tt = 600.0
    imp = math.sqrt(r * tt / (g * tt_over_ts(0.4, g))) * (1 + g * 0.16) / 0.4
    assert impulse_mach(imp, tt, g, r) == pytest.approx(0.4, abs=1e-9)
