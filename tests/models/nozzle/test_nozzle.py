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
    (lambda d: d["aero"].update(characteristics=10), r"noz\.yaml: aero: .*characteristics: must be odd"),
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
    """Paper V-B and conclusions (1)-(2), where the model reproduces them (docs/NOZZLE.md says where not)."""
    pts = spectrum[cond]
    for side in (0, 1):
        conv = [e.loads.conv_force_n[side] for e in pts]
        assert max(conv) / min(conv) - 1 < 0.08  # convergent flaps: nearly unchanged
    up = [e.loads.div_force_n[0] for e in pts]
    lo = [e.loads.div_force_n[1] for e in pts]
    assert up[-1] > 1.8 * up[0] and all(b > a for a, b in zip(up, up[1:]))  # upper divergent rises
    assert all(b < a for a, b in zip(lo, lo[1:]))  # lower divergent resultant falls
    a8u = [abs(e.actuator_forces_n["a8_upper"]) for e in pts]
    assert all(b > a for a, b in zip(a8u, a8u[1:])) and a8u[-1] > 1.3 * a8u[0]  # upper A8 rises strongly
    a9u = [e.actuator_forces_n["a9_upper"] for e in pts]
    a9l = [e.actuator_forces_n["a9_lower"] for e in pts]
    if cond != "ground70":  # at ground PLA 70 the upper A9 load first grows, then falls back (docs/NOZZLE.md)
        assert all(b < a for a, b in zip(a9u, a9u[1:]))  # upper A9 load falls (tension positive)
    assert a9l[-1] > a9l[0] and all(b > a for a, b in zip(a9l[1:], a9l[2:]))  # lower A9 load rises (from 5 deg on)
    assert pts[0].upper.f_a8_n == pytest.approx(pts[0].lower.f_a8_n, rel=1e-9)  # symmetric at 0 deg


@pytest.mark.parametrize("cond", ["ground70", "ground110", "super"])
def test_paper_coefficients(spectrum, cond):
    pts = spectrum[cond]
    c = [e.loads.c_a8e for e in pts]
    assert c[0] == pytest.approx(1.0) and c[2] > 0.98  # little change below 10 deg
    assert 0.92 < c[4] < 0.97  # about 6.5 % lower at 20 deg
    assert pts[0].loads.c_thr == 1.0 and 0.98 < pts[4].loads.c_thr < 1.0  # a loss of 0.25-1.4 % at 20 deg
    for e, ang in zip(pts[1:], (5.0, 10.0, 15.0, 20.0)):  # the jet follows the flaps, overturned by up to 25 %
        assert 0.8 * ang < math.degrees(e.loads.vector_eff_rad) < 1.3 * ang


@pytest.mark.parametrize("cond", ["ground70", "ground110", "super"])
def test_exit_plane_checks_the_momentum_thrust_undeflected(spectrum, cond):
    """Undeflected, the exit plane alone (quasi-1D exit state, flow angle linear between the walls)
    gives the momentum theorem's thrust within 1 % and no vector; deflected, the same direction."""
    e0, e20 = spectrum[cond][0].loads, spectrum[cond][4].loads
    assert abs(e0.vector_exit_rad) < 1e-9 and abs(e0.vector_eff_rad) < 1e-9
    assert e0.thrust_exit_n == pytest.approx(e0.thrust_n, rel=0.01)
    assert e20.vector_exit_rad > 0.1 and e20.thrust_exit_n == pytest.approx(e20.thrust_n, rel=0.05)


def _moc(nozzle, pose, gamma=1.33, c_a8e=1.0, n=None, rays=None):
    from tvsim.models.nozzle.aero import _tables
    from tvsim.models.nozzle.aero_kernels import k_moc_walls

    a, t = nozzle.aero.g.aero, _tables(round(gamma, 4))
    pts = [float(v) for v in (*pose.d_lower, *pose.d_upper, *pose.p_lower, *pose.p_upper)]
    return k_moc_walls(*pts, gamma, a.sonic_start_mach, c_a8e, n or a.characteristics, rays or a.fan_rays_per_rad,
                       nozzle.aero._fd, t[4], t[2], t[3])


def test_moc_hinge_fans_are_prandtl_meyer_and_mirror(nozzle):
    """The divergent walls start with the centred fan of their turn from the axial start flow
    (nu0 + the turn, exactly); the nozzle at -delta is the mirror of +delta; no sonic clamps."""
    from tvsim.models.nozzle.aero_kernels import _pm

    m0, g = nozzle.aero.g.aero.sonic_start_mach, 1.33
    pose = nozzle.kin.inverse(0.25, 0.40, 0.0)
    nu_u, nu_l, th0, m_start, clamps = _moc(nozzle, pose, g)
    assert th0 == 0.0 and m_start == m0 and clamps == 0
    assert nu_u[0] == pytest.approx(_pm(m0, g) + pose.upper.ups, abs=1e-12)
    np.testing.assert_allclose(nu_u, nu_l, atol=1e-12)
    for vec in (8.0, 20.0):
        up, dn = nozzle.kin.inverse(0.25, 0.40, vec), nozzle.kin.inverse(0.25, 0.40, -vec)
        a, b = _moc(nozzle, up, g, 0.95), _moc(nozzle, dn, g, 0.95)
        np.testing.assert_allclose(a[0], b[1], atol=1e-9)
        np.testing.assert_allclose(a[1], b[0], atol=1e-9)
        assert a[2] == pytest.approx(-b[2], abs=1e-12) and a[4] == b[4] == 0
        if vec < 10:  # both flaps still open away from the axial start flow: a fan at each hinge
            assert a[2] == 0.0 and a[0][0] == pytest.approx(_pm(a[3], g) + up.upper.ups, abs=1e-12)
        else:  # the upper flap is turned into the flow: the start is turned parallel to it, no fan there
            assert a[2] == pytest.approx(up.upper.ups, abs=1e-12) and a[0][0] == pytest.approx(_pm(a[3], g), abs=1e-12)
        assert a[1][0] == pytest.approx(_pm(a[3], g) + up.lower.ups + a[2], abs=1e-9)  # the lower flap's fan


def test_symmetric_pose_marches_half_the_channel_to_the_same_walls(nozzle):
    """An undeflected pose (the load model marches it from the axis point, half the start points
    and no lower fan) gives the wall of the whole channel's march, to round-off."""
    from tvsim.models.nozzle.aero import _tables
    from tvsim.models.nozzle.aero_kernels import k_moc_walls

    a, t = nozzle.aero.g.aero, _tables(1.33)
    pose = nozzle.kin.inverse(0.25, 0.40, 0.0)
    (dx, dy), (px, py) = pose.d_upper, pose.p_upper
    half = k_moc_walls(dx, 0.0, dx, dy, px, 0.0, px, py, 1.33, a.sonic_start_mach, 1.0, a.characteristics // 2 + 1,
                       a.fan_rays_per_rad, nozzle.aero._fd, t[4], t[2], t[3])
    whole = _moc(nozzle, pose, 1.33)
    assert a.characteristics % 2 == 1 and half[3] == whole[3] and half[4] == whole[4] == 0
    np.testing.assert_allclose(half[0], whole[0], atol=1e-12)
    np.testing.assert_allclose(whole[1], whole[0], atol=1e-12)


@pytest.mark.parametrize("cond", ["ground110", "super"])
def test_moc_resolution_is_converged(nozzle, engine, cond):
    """Loads and thrust at the default resolution of the march within 1 % (vector 0.3 deg) of one
    three times finer in start points and six times in fan rays."""
    from tvsim.models.nozzle.aero import NozzleAero
    from tvsim.models.nozzle.estimator import Nozzle

    g = nozzle.aero.g
    fine = Nozzle(nozzle.kin, NozzleAero(g.model_copy(update={"aero": g.aero.model_copy(
        update={"characteristics": 3 * g.aero.characteristics, "fan_rays_per_rad": 6 * g.aero.fan_rays_per_rad})})))
    h, m, p = {"ground110": (0.0, 0.0, 110.0), "super": (10000.0, 1.2, 110.0)}[cond]
    a, b = load_point(engine, nozzle, h, m, p, 20.0)[0], load_point(engine, fine, h, m, p, 20.0)[0]
    for x, y in zip(a.loads.div_force_n + (a.loads.thrust_n,), b.loads.div_force_n + (b.loads.thrust_n,)):
        assert x == pytest.approx(y, rel=0.01, abs=300.0)
    assert abs(math.degrees(a.loads.vector_eff_rad - b.loads.vector_eff_rad)) < 0.3


def test_loads_grow_with_engine_power(spectrum):
    assert abs(spectrum["ground110"][0].actuator_forces_n["a8_upper"]) > abs(spectrum["ground70"][0].actuator_forces_n["a8_upper"])
    assert abs(spectrum["ground110"][0].actuator_forces_n["a9_upper"]) > abs(spectrum["ground70"][0].actuator_forces_n["a9_upper"])


def test_committed_spectrum_is_current(run_cli, tmp_path):
    proc = run_cli("loads", "--spectrum", "--out", str(tmp_path), check_rc=0)
    assert (tmp_path / "flap_loads.png").stat().st_size > 1000
    assert (tmp_path / "spectrum.csv").read_text() == (ROOT / "docs/nozzle-spectrum/spectrum.csv").read_text(), \
        "docs/nozzle-spectrum is stale: run ./tvsim loads --spectrum --out docs/nozzle-spectrum"
