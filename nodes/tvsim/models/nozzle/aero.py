"""Reduced-order aerodynamic loads of the 2DCD nozzle (eq 17-23, 34, 36).

Assumptions (also in docs/NOZZLE.md):

1. Quasi-1D isentropic flow from the nozzle inlet state (Pt7, Tt7, gamma, R, W7). The
   channel height at a fraction f along the flaps is the distance between the upper and
   lower wall points at that fraction; area = height x W (side walls parallel).
2. Convergent flaps: subsonic branch of A/A*, A* = W7 sqrt(Tt)/(Pt ff*) (= the effective
   throat when choked). Deflection acts downstream of the throat only (the paper's CFD:
   convergent loads nearly unchanged), apart from the small throat tilt.
3. Divergent flaps, choked: supersonic branch of A/A8_eff, then a Prandtl-Meyer turning
   correction for the flap rotation at the hinge: the wall turned into the flow by the vector
   angle is compressed (nu_wall = nu_1D - delta), the wall turned away is expanded
   (nu_wall = nu_1D + delta), as waves from the hinge whose strength at the wall relaxes as
   exp(-s / (c H8)) along the flap: the core flow turns with the flaps within about one
   throat height (c configurable, 1 by default), so the disturbance is a hinge-region one.
   Where the compression would
   take the flow below Mach 1 the wall stays at the sonic pressure: the sonic line moves
   downstream on the expansion side and upstream of the hinge on the compression side, so the
   compression wall carries p* near the hinge. Shock losses of the weak compression are
   neglected (isentropic turning).
4. Unchoked: subsonic diffusion in the divergent section (the nozzle acts as a venturi).
5. Over-expansion: Summerfield's criterion, the wall separates where p < k p_amb
   (k = 0.4 by default, configurable); downstream of separation the wall sees p_amb.
6. Loads are gauge (p - p_amb): the outer side of every flap sees ambient pressure.
   F (eq 21), X_C (eq 22) on the divergent flaps from the hinge D, P_E (eq 23) and its centre
   X_E from E on the convergent flaps; S(x) = W (constant width).
7. Flow coefficient (eq 34): C_A8e = (minimum channel section / geometric A8) x
   (1 - k sin^2 delta). The first factor is geometric: when a divergent flap turns inward
   past the axis direction, the minimum section moves off the hinge line. The second is a
   throat-turning discharge loss (sonic-line curvature grows with the turning), with one
   coefficient k calibrated to the paper's CFD (about 6.5 % at 20 deg).
8. Thrust (eq 17-20): the exit plane integral, with the wall pressures at the exit
   interpolated across it, the flow direction varying linearly from wall to wall, velocity
   from the isentropic expansion to the local pressure, and the mass flux renormalised to
   W7. C_th = F / F_ideal (fully expanded ideal), C_thR = C_th / C_th(undeflected) (eq 36),
   effective vector angle from eq 18.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from tvsim.errors import DomainError
from tvsim.models.nozzle.geometry import NozzleGeometry
from tvsim.models.nozzle.kinematics import NozzlePose

__all__ = ["NozzleInlet", "FlapLoads", "NozzleAero", "prandtl_meyer", "mach_from_prandtl_meyer"]


@dataclass(frozen=True)
class NozzleInlet:
    """Nozzle inlet state (station 7) and ambient pressure."""

    pt_pa: float
    tt_k: float
    gamma: float
    r_j_kg_k: float
    w_kg_s: float
    p_amb_pa: float


def _check_inlet(inlet: NozzleInlet) -> None:
    """The model's domain: a finite state with outflow (Pt7 above ambient), hot gas, gamma above 1."""
    v = (inlet.pt_pa, inlet.tt_k, inlet.gamma, inlet.r_j_kg_k, inlet.w_kg_s, inlet.p_amb_pa)
    if not all(math.isfinite(x) for x in v) or min(inlet.tt_k, inlet.r_j_kg_k, inlet.w_kg_s, inlet.p_amb_pa) <= 0 \
            or inlet.gamma <= 1.0:
        raise DomainError(f"nozzle inlet {inlet}: every value must be finite and positive, gamma > 1")
    if not (200.0 <= inlet.tt_k <= 3500.0 and inlet.pt_pa <= 1e8 and 100.0 <= inlet.p_amb_pa <= 2e5 and inlet.w_kg_s <= 1e4
            and inlet.gamma <= 2.0 and inlet.r_j_kg_k <= 1e4):
        raise DomainError(f"nozzle inlet {inlet}: outside the model's range (Tt 200-3500 K, Pt <= 100 MPa, "
                          "p_amb 100 Pa-200 kPa, W <= 10 t/s, gamma <= 2)")
    if inlet.pt_pa <= inlet.p_amb_pa:
        raise DomainError(f"nozzle inlet Pt7 {inlet.pt_pa:.0f} Pa not above ambient {inlet.p_amb_pa:.0f} Pa: no outflow")


@dataclass(frozen=True)
class FlapLoads:
    """Resultants per flap and the flow coefficients of one evaluation."""

    conv_force_n: tuple[float, float]  # P_E (upper, lower), eq 23
    conv_centre_m: tuple[float, float]  # X_E from E
    div_force_n: tuple[float, float]  # F (upper, lower), eq 21
    div_centre_m: tuple[float, float]  # X_C from D, eq 22
    c_a8e: float
    c_th: float
    c_thr: float
    vector_eff_rad: float
    thrust_n: float
    thrust_axial_n: float
    thrust_normal_n: float
    npr: float
    choked: bool
    separated: tuple[bool, bool]
    s_conv_m: np.ndarray  # stations along the convergent flap [m]
    p_conv_pa: np.ndarray  # wall static pressure (same both sides), shape (2, n)
    s_div_m: np.ndarray
    p_div_pa: np.ndarray  # shape (2, n): upper, lower


def prandtl_meyer(m: np.ndarray, g: float) -> np.ndarray:
    """Prandtl-Meyer function nu(M) [rad] (M >= 1)."""
    m = np.maximum(m, 1.0)
    a = math.sqrt((g + 1) / (g - 1))
    b = np.sqrt(m * m - 1.0)
    return a * np.arctan(b / a) - np.arctan(b)


@lru_cache(maxsize=64)
def _pm_table(g_key: float) -> tuple[np.ndarray, np.ndarray]:
    m = 1.0 + np.geomspace(1e-8, 9.0, 6000)
    return prandtl_meyer(m, g_key), m


def mach_from_prandtl_meyer(nu: np.ndarray, g: float) -> np.ndarray:
    """Inverse of :func:`prandtl_meyer`: table start, then Newton (vectorised)."""
    nu = np.clip(nu, 0.0, 0.95 * (math.pi / 2) * (math.sqrt((g + 1) / (g - 1)) - 1))
    tab_nu, tab_m = _pm_table(round(g, 4))
    m = np.maximum(np.interp(nu, tab_nu, tab_m), 1.0 + 1e-12)
    for _ in range(10):
        f = prandtl_meyer(m, g) - nu
        df = np.sqrt(m * m - 1.0) / (m * (1 + 0.5 * (g - 1) * m * m))
        step = f / np.maximum(df, 1e-9)
        m = np.maximum(m - step, 1.0 + 1e-12)
        if float(np.max(np.abs(step))) < 1e-12:
            break
    return np.where(nu <= 0.0, 1.0, m)


@lru_cache(maxsize=64)
def _area_mach_table(g_key: float, supersonic: bool) -> tuple[np.ndarray, np.ndarray]:
    """(A/A*, Mach) on one branch, dense in log(A/A* - 1), for a gamma rounded to 1e-4."""
    g = g_key
    if supersonic:
        m = 1.0 + np.geomspace(1e-7, 5.0, 6000)
    else:
        m = 1.0 - np.geomspace(1e-7, 1.0 - 1e-4, 6000)
    ar = (1 / m) * ((2 / (g + 1)) * (1 + 0.5 * (g - 1) * m * m)) ** ((g + 1) / (2 * (g - 1)))
    order = np.argsort(ar)
    return ar[order], m[order]


def _mach_from_area(ar: np.ndarray, g: float, supersonic: bool) -> np.ndarray:
    """Vectorised A/A* -> Mach on one branch: table interpolation, then one Newton step."""
    ar = np.maximum(ar, 1.0)
    tab_ar, tab_m = _area_mach_table(round(g, 4), supersonic)
    m = np.interp(ar, tab_ar, tab_m)
    k = (g + 1) / (2 * (g - 1))
    t = 1 + 0.5 * (g - 1) * m * m
    base = ((2 / (g + 1)) * t) ** k
    df = base * ((m * m - 1) / (m * m * t))
    ok = np.abs(df) > 1e-9
    m = np.where(ok, m - (base / m - ar) / np.where(ok, df, 1.0), m)
    m = np.maximum(m, 1.0) if supersonic else np.minimum(m, 1.0)
    return np.where(ar <= 1.0 + 1e-12, 1.0, m)


def _mach_from_area_newton(ar: np.ndarray, g: float, supersonic: bool) -> np.ndarray:
    """Vectorised A/A* -> Mach on one branch (Newton on the flow function); the reference."""
    ar = np.maximum(ar, 1.0)
    # starting points from the asymptotes: subsonic M ~ 1/ar-like, supersonic from the
    # near-sonic expansion M - 1 ~ sqrt(2 (ar - 1) / (g + 1)) blended with the large-ar form
    if supersonic:
        m = 1.0 + np.sqrt(2.0 * (ar - 1.0) / (g + 1.0)) * (1.0 + 0.3 * (ar - 1.0)) + 1e-6
    else:
        m = np.clip(0.58 / ar, 1e-3, 0.99)
    k = (g + 1) / (2 * (g - 1))
    for _ in range(60):
        t = 1 + 0.5 * (g - 1) * m * m
        base = ((2 / (g + 1)) * t) ** k
        f = base / m - ar
        df = base * ((m * m - 1) / (m * m * t))
        step = f / np.where(np.abs(df) < 1e-12, -1e-12, df)
        m_new = np.maximum(m - step, 1.0 + 1e-9) if supersonic else np.clip(m - step, 1e-6, 1.0 - 1e-9)
        done = float(np.max(np.abs(m_new - m))) < 1e-13
        m = m_new
        if done:
            break
    return np.where(ar <= 1.0 + 1e-12, 1.0, m)


def _pt_over_p(m: np.ndarray, g: float) -> np.ndarray:
    return (1 + 0.5 * (g - 1) * m * m) ** (g / (g - 1))


def _trapz(y: np.ndarray, x: np.ndarray) -> float:
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * (x[1:] - x[:-1])))


class NozzleAero:
    """The load model for one geometry."""

    def __init__(self, geom: NozzleGeometry) -> None:
        self.g = geom
        a = geom.aero
        self._fc = np.linspace(0.0, 1.0, a.points_convergent)
        self._fd = np.linspace(0.0, 1.0, a.points_divergent)
        self._fe = np.linspace(0.0, 1.0, a.points_exit)

    def _walls(self, pose: NozzlePose):
        """Global wall points (upper, lower) of both flaps, shape (n, 2) each."""
        g = self.g
        e_u = np.array([0.0, g.h7_m / 2])
        e_l = np.array([0.0, -g.h7_m / 2])
        du, dl = np.array(pose.d_upper), np.array(pose.d_lower)
        pu, pl = np.array(pose.p_upper), np.array(pose.p_lower)
        fc, fd = self._fc[:, None], self._fd[:, None]
        return (e_u + fc * (du - e_u), e_l + fc * (dl - e_l), du + fd * (pu - du), dl + fd * (pl - dl))

    def min_section_ratio(self, pose: NozzlePose) -> float:
        """Minimum channel height / geometric throat height (geometric part of eq 34)."""
        _, _, du_w, dl_w = self._walls(pose)
        def min_dist(points: np.ndarray, seg0: np.ndarray, seg1: np.ndarray) -> float:
            d = seg1 - seg0
            rel = points - seg0
            t = np.clip((rel[:, 0] * d[0] + rel[:, 1] * d[1]) / float(d[0] * d[0] + d[1] * d[1]), 0.0, 1.0)
            gap = points - (seg0 + t[:, None] * d)
            return float(np.min(np.hypot(gap[:, 0], gap[:, 1])))
        h = min(min_dist(du_w, dl_w[0], dl_w[-1]), min_dist(dl_w, du_w[0], du_w[-1]), pose.h8_m)
        return h / pose.h8_m

    def c_a8e(self, pose: NozzlePose) -> float:
        """Effective throat-area coefficient (eq 34)."""
        k = self.g.aero.turning_discharge_k
        return self.min_section_ratio(pose) * (1.0 - k * math.sin(pose.vector_geom_rad) ** 2)

    def loads(self, pose: NozzlePose, inlet: NozzleInlet, with_reference: bool = True,
              reference_pose: NozzlePose | None = None) -> FlapLoads:
        """Wall pressures, flap resultants, coefficients and thrust at one pose.

        ``reference_pose`` (the same A8 and A9 undeflected) gives C_th,axis for C_thR;
        without it C_thR is computed against a symmetric copy of ``pose``.
        """
        g, gm = self.g, inlet.gamma
        _check_inlet(inlet)
        w = g.width_m
        cu, cl, du_w, dl_w = self._walls(pose)
        h_conv = np.hypot(cu[:, 0] - cl[:, 0], cu[:, 1] - cl[:, 1])  # element-wise: reproducible bits
        h_div = np.hypot(du_w[:, 0] - dl_w[:, 0], du_w[:, 1] - dl_w[:, 1])
        ff_star = math.sqrt(gm / inlet.r_j_kg_k) * (2 / (gm + 1)) ** ((gm + 1) / (2 * (gm - 1)))
        c_a8e = self.c_a8e(pose)
        a_eff = pose.a8_m2 * c_a8e
        a_star_flow = inlet.w_kg_s * math.sqrt(inlet.tt_k) / (inlet.pt_pa * ff_star)
        npr = inlet.pt_pa / inlet.p_amb_pa
        choked = bool(npr >= float(_pt_over_p(np.array(1.0), gm)))
        a_star = a_eff if choked else min(a_star_flow, a_eff)
        p_conv = inlet.pt_pa / _pt_over_p(_mach_from_area(h_conv * w / a_star, gm, False), gm)
        delta = pose.vector_geom_rad
        if choked:
            m1d = _mach_from_area(h_div * w / a_eff, gm, True)
            nu = prandtl_meyer(m1d, gm)
            turn = delta * np.exp(-self._fd * g.l_dp_m / (g.aero.turning_relaxation_throat_heights * pose.h8_m))
            p_u = inlet.pt_pa / _pt_over_p(mach_from_prandtl_meyer(nu - turn, gm), gm)
            p_l = inlet.pt_pa / _pt_over_p(mach_from_prandtl_meyer(nu + turn, gm), gm)
        else:
            p_u = p_l = inlet.pt_pa / _pt_over_p(_mach_from_area(h_div * w / a_star, gm, False), gm)
        sep = []
        p_div = []
        k_sep = g.aero.separation_pressure_ratio * inlet.p_amb_pa
        for p in (p_u, p_l):  # Summerfield: separated from the first point below k p_amb
            below = np.nonzero(p < k_sep)[0]
            if below.size:
                p = p.copy()
                p[below[0]:] = inlet.p_amb_pa
            sep.append(bool(below.size))
            p_div.append(p)
        s_c = self._fc * g.l_ed_m
        s_d = self._fd * g.l_dp_m
        q_c = p_conv - inlet.p_amb_pa
        pe = w * _trapz(q_c, s_c)  # eq 23
        xe = w * _trapz(q_c * s_c, s_c) / pe if pe != 0 else 0.0
        forces, centres = [], []
        for p in p_div:
            q = p - inlet.p_amb_pa
            f = w * _trapz(q, s_d)  # eq 21
            forces.append(f)
            centres.append(w * _trapz(q * s_d, s_d) / f if f != 0 else 0.0)  # eq 22
        fx, fz, f_ideal = self._exit_thrust(pose, inlet, p_div[0][-1], p_div[1][-1])
        c_th = math.hypot(fx, fz) / f_ideal  # eq 19-20
        c_th_axis = c_th
        if with_reference and abs(delta) > 1e-12 and reference_pose is not None:
            # same Pt, Tt; the undeflected throat passes its own (larger) flow
            ref_inlet = NozzleInlet(inlet.pt_pa, inlet.tt_k, gm, inlet.r_j_kg_k,
                                    inlet.w_kg_s * self.c_a8e(reference_pose) / c_a8e, inlet.p_amb_pa)
            c_th_axis = self.loads(reference_pose, ref_inlet, with_reference=False).c_th
        c_thr = c_th / c_th_axis  # eq 36
        return FlapLoads(
            conv_force_n=(pe, pe), conv_centre_m=(xe, xe), div_force_n=(forces[0], forces[1]),
            div_centre_m=(centres[0], centres[1]), c_a8e=c_a8e, c_th=c_th, c_thr=c_thr,
            vector_eff_rad=math.atan2(-fz, fx), thrust_n=math.hypot(fx, fz), thrust_axial_n=fx,
            thrust_normal_n=-fz, npr=npr, choked=bool(choked), separated=(sep[0], sep[1]),
            s_conv_m=s_c, p_conv_pa=np.vstack([p_conv, p_conv]), s_div_m=s_d, p_div_pa=np.vstack(p_div),
        )

    def _exit_thrust(self, pose: NozzlePose, inlet: NozzleInlet, p_up: float, p_lo: float) -> tuple[float, float, float]:
        """Eq 17 over the exit segment; returns (F_x, F_z jet-side with z up, F_ideal)."""
        gm, r = inlet.gamma, inlet.r_j_kg_k
        cp = gm * r / (gm - 1)
        pu, pl = np.array(pose.p_upper), np.array(pose.p_lower)
        fe = self._fe
        mid = 0.5 * (fe[1:] + fe[:-1])
        p = p_lo + mid * (p_up - p_lo)
        th = -pose.lower.ups + mid * (pose.upper.ups + pose.lower.ups)
        seg = pu - pl
        n = np.array([seg[1], -seg[0]]) / math.hypot(float(seg[0]), float(seg[1]))  # exit normal, downstream
        seg_len = math.hypot(float(seg[0]), float(seg[1]))
        da = seg_len * self.g.width_m / (fe.size - 1)
        ratio = np.clip(p / inlet.pt_pa, 1e-6, 1.0)
        v = np.sqrt(2 * cp * inlet.tt_k * (1 - ratio ** ((gm - 1) / gm)))
        t = inlet.tt_k - v * v / (2 * cp)
        rho = p / (r * t)
        vn = v * (np.cos(th) * n[0] + np.sin(th) * n[1])
        dm = rho * np.maximum(vn, 0.0) * da
        dm *= inlet.w_kg_s / max(float(dm.sum()), 1e-12)  # renormalise to the throat flow
        gauge = (p - inlet.p_amb_pa) * da
        fx = float(np.sum(dm * v * np.cos(th)) + np.sum(gauge) * n[0])
        fz = float(np.sum(dm * v * np.sin(th)) + np.sum(gauge) * n[1])
        v_ideal = math.sqrt(2 * cp * inlet.tt_k * (1 - (inlet.p_amb_pa / inlet.pt_pa) ** ((gm - 1) / gm))) if inlet.pt_pa > inlet.p_amb_pa else 0.0
        return fx, fz, max(inlet.w_kg_s * v_ideal, 1e-9)
