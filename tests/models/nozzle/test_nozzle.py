"""2DCD nozzle: kinematics round trip, geometry validation, symmetry, load trends (paper V)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from tvsim.errors import ConfigError
from tvsim.loaders import load_engine, load_nozzle
from tvsim.models.engine.cycle import CycleModel
from tvsim.models.nozzle.mechanics import side_forces
from tvsim.nozzle_cli import load_point

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def nozzle():
    return load_nozzle()


@pytest.fixture(scope="module")
def engine():
    return CycleModel(*load_engine())


def test_round_trip_over_the_envelope(nozzle):
    env = nozzle.kin.g.envelope
    worst = 0.0
    for a8 in np.linspace(*env.a8_m2, 5):
        for ratio in np.linspace(*env.a9_over_a8, 4):
            for vec in np.linspace(*env.vector_deg, 5):
                pose = nozzle.kin.inverse(a8, a8 * ratio, vec)
                back = nozzle.kin.forward(pose.strokes_m)
                worst = max(worst, abs(back.a8_m2 - a8), abs(back.a9_m2 - a8 * ratio),
                            abs(math.degrees(back.vector_geom_rad) - vec) * 1e-3,
                            *(abs(x - y) for x, y in zip(back.strokes_m, pose.strokes_m)))
                assert not nozzle.kin.stroke_flags(pose.strokes_m)
    assert worst < 1e-9


def test_zero_deflection_is_symmetric(nozzle):
    pose = nozzle.kin.inverse(0.25, 0.35, 0.0)
    s = pose.strokes_m
    assert s[0] == pytest.approx(s[1], abs=1e-12) and s[2] == pytest.approx(s[3], abs=1e-12)
    assert pose.throat_tilt_rad == pytest.approx(0.0, abs=1e-12)


def test_stroke_limits_are_reported(nozzle):
    pose = nozzle.kin.inverse(0.36, 0.72, 20.0)
    flags = nozzle.kin.stroke_flags(tuple(x * 3 for x in pose.strokes_m))
    assert flags


def _bad(tmp_path, edit) -> Path:
    d = yaml.safe_load((ROOT / "config/nozzle/default.yaml").read_text())
    edit(d)
    p = tmp_path / "noz.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


@pytest.mark.parametrize("edit, pattern", [
    (lambda d: d.update(l_ab_m=0.12), r"noz\.yaml: linkage: .*pull rod A-B cannot reach"),
    (lambda d: d.update(l_gh_m=0.05), r"noz\.yaml: linkage: .*rod G-H cannot reach"),
    (lambda d: d["stroke_limits_m"].update(a9=[-0.01, 0.01]), r"noz\.yaml: linkage: envelope: .* beyond stroke_limits_m"),
    (lambda d: d.update(l_eg_m=0.9), r"noz\.yaml: l_eg_m: must be below l_ed_m"),
    (lambda d: d["envelope"].update(vector_deg=[20, -20]), r"envelope\.vector_deg: must be \[low, high\]"),
    (lambda d: d.update(width_m=-1), r"noz\.yaml: width_m: Input should be greater than 0"),
])
def test_geometry_validation(tmp_path, edit, pattern):
    with pytest.raises(ConfigError, match=pattern):
        load_nozzle(_bad(tmp_path, edit))


def test_moment_arm_matches_paper_eq2(nozzle):
    pose = nozzle.kin.inverse(0.25, 0.35, 0.0)
    g = nozzle.kin.g
    pts = nozzle.kin.side_points(pose.upper, True)
    delta = nozzle.kin.rod_angle(pts["D"], pose.upper.ups)
    ups = pose.upper.ups
    d_paper = math.sin(ups + delta) * (g.l_h_m / math.tan(ups + delta) + g.l_dc_m)  # eq 2
    sf = side_forces(nozzle.kin, pose.upper, 0.0, 0.0, 1000.0, 0.2)
    assert sf.d_m == pytest.approx(d_paper, rel=1e-9)
    assert sf.f_a9_n == pytest.approx(sf.f_ab_n * math.cos(delta), rel=1e-9)  # eq 4
    assert abs(sf.f_ab_n * sf.d_m) == pytest.approx(1000.0 * 0.2, rel=1e-9)  # eq 1


@pytest.fixture(scope="module")
def spectrum(engine, nozzle):
    out = {}
    for name, h, m, p in (("ground70", 0.0, 0.0, 70.0), ("ground110", 0.0, 0.0, 110.0), ("super", 10000.0, 1.2, 110.0)):
        out[name] = [load_point(engine, nozzle, h, m, p, a)[0] for a in (0.0, 5.0, 10.0, 15.0, 20.0)]
    return out


@pytest.mark.parametrize("cond", ["ground70", "ground110", "super"])
def test_paper_load_trends(spectrum, cond):
    pts = spectrum[cond]
    conv = [e.loads.conv_force_n[0] for e in pts]
    assert max(conv) / min(conv) - 1 < 0.08  # convergent flaps: nearly unchanged
    up = [e.loads.div_force_n[0] for e in pts]
    lo = [e.loads.div_force_n[1] for e in pts]
    assert up[-1] > 1.3 * up[0] and all(b > 0.98 * a for a, b in zip(up, up[1:]))  # upper divergent rises
    assert all(b < a for a, b in zip(lo, lo[1:]))  # lower divergent resultant falls
    a8u = [abs(e.actuator_forces_n["a8_upper"]) for e in pts]
    assert all(b > a for a, b in zip(a8u, a8u[1:])) and a8u[-1] > 1.15 * a8u[0]  # upper A8 rises strongly
    a9u = [e.actuator_forces_n["a9_upper"] for e in pts]
    a9l = [e.actuator_forces_n["a9_lower"] for e in pts]
    assert a9u[-1] < a9u[0]  # upper A9 load falls (tension positive)
    assert all(b > a for a, b in zip(a9l, a9l[1:]))  # lower A9 load rises
    assert pts[0].upper.f_a8_n == pytest.approx(pts[0].lower.f_a8_n, rel=1e-9)  # symmetric at 0 deg


@pytest.mark.parametrize("cond", ["ground70", "ground110", "super"])
def test_paper_coefficients(spectrum, cond):
    pts = spectrum[cond]
    c = [e.loads.c_a8e for e in pts]
    assert c[0] == pytest.approx(1.0) and c[2] > 0.98  # little change below 10 deg
    assert 0.92 < c[4] < 0.97  # about 6.5 % lower at 20 deg
    assert 0.99 < pts[4].loads.c_thr < 1.0
    for e, ang in zip(pts[1:], (5.0, 10.0, 15.0, 20.0)):
        assert abs(math.degrees(e.loads.vector_eff_rad) - ang) < 0.1 * ang + 0.5


@pytest.mark.parametrize("cond", ["ground70", "ground110", "super"])
def test_wall_force_thrust_checks_eq17_undeflected(spectrum, cond):
    """The momentum theorem on the wall pressures gives eq 17's thrust within 3 % (quasi-1D, no
    divergence loss) and no vector undeflected; deflected, the jet turns the same way."""
    e0, e20 = spectrum[cond][0].loads, spectrum[cond][4].loads
    assert abs(e0.vector_wall_rad) < 1e-9
    assert e0.thrust_wall_n == pytest.approx(e0.thrust_n, rel=0.03)
    assert e20.vector_wall_rad > 0.1 and e20.thrust_wall_n == pytest.approx(e20.thrust_n, rel=0.05)


def test_loads_grow_with_engine_power(spectrum):
    assert abs(spectrum["ground110"][0].actuator_forces_n["a8_upper"]) > abs(spectrum["ground70"][0].actuator_forces_n["a8_upper"])
    assert abs(spectrum["ground110"][0].actuator_forces_n["a9_upper"]) > abs(spectrum["ground70"][0].actuator_forces_n["a9_upper"])


def test_committed_spectrum_is_current(run_cli, tmp_path):
    proc = run_cli("loads", "--spectrum", "--out", str(tmp_path), check_rc=0)
    assert (tmp_path / "flap_loads.png").stat().st_size > 1000
    assert (tmp_path / "spectrum.csv").read_text() == (ROOT / "docs/nozzle-spectrum/spectrum.csv").read_text(), \
        "docs/nozzle-spectrum is stale: run ./tvsim loads --spectrum --out docs/nozzle-spectrum"
