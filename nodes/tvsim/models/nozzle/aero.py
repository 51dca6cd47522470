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
9. Check of eq 17 (not used downstream): the same thrust by the momentum theorem, station-7
   stream thrust plus the flaps' gauge pressure forces (``thrust_wall_n``, ``vector_wall_rad``).
   Undeflected the two agree within 3 %; under deflection the wall pressures of assumption 3
   imply a jet turned further than eq 17's (docs/NOZZLE.md, open points).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from tvsim.errors import DomainError
from tvsim.models.gas.flow import pt_over_ps
from tvsim.models.nozzle.aero_kernels import (area_mach_table, k_channel, k_exit_thrust, k_min_section, k_pressures,
                                              k_resultants, k_wall_thrust, pm_table)
from tvsim.models.nozzle.geometry import NozzleGeometry
from tvsim.models.nozzle.kinematics import NozzlePose

__all__ = ["NozzleInlet", "FlapLoads", "NozzleAero"]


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
    thrust_wall_n: float  # |F| by the momentum theorem from the wall pressures (a check of eq 17)
    vector_wall_rad: float  # its vector angle: eq 18 on the wall-force thrust
    choked: bool
    separated: tuple[bool, bool]
    s_conv_m: np.ndarray  # stations along the convergent flap [m]
    p_conv_pa: np.ndarray  # wall static pressure (same both sides), shape (2, n)
    s_div_m: np.ndarray
    p_div_pa: np.ndarray  # shape (2, n): upper, lower


@lru_cache(maxsize=64)
def _tables(g_key: float) -> tuple[np.ndarray, ...]:
    """Start tables of the inverses for a gamma rounded to 1e-4: subsonic and supersonic A/A*, nu(M)."""
    return (*area_mach_table(g_key, False), *area_mach_table(g_key, True), *pm_table(g_key))


class NozzleAero:
    """The load model for one geometry."""

    def __init__(self, geom: NozzleGeometry) -> None:
        self.g = geom
        a = geom.aero
        self._fc = np.linspace(0.0, 1.0, a.points_convergent)
        self._fd = np.linspace(0.0, 1.0, a.points_divergent)
        self._fe = np.linspace(0.0, 1.0, a.points_exit)

    def min_section_ratio(self, pose: NozzlePose) -> float:
        """Minimum channel height / geometric throat height (geometric part of eq 34)."""
        (dux, duy), (dlx, dly), (pux, puy), (plx, ply) = pose.d_upper, pose.d_lower, pose.p_upper, pose.p_lower
        h = k_min_section(float(dux), float(duy), float(dlx), float(dly), float(pux), float(puy), float(plx), float(ply),
                          self._fd)
        return min(h, pose.h8_m) / pose.h8_m

    def c_a8e(self, pose: NozzlePose) -> float:
        """Effective throat-area coefficient (eq 34)."""
        k = self.g.aero.turning_discharge_k
        return self.min_section_ratio(pose) * (1.0 - k * math.sin(pose.vector_geom_rad) ** 2)

    def _wall(self, pose: NozzlePose, inlet: NozzleInlet):
        """(c_a8e, npr, choked, wall pressures conv/upper/lower, separated upper/lower) at one pose."""
        g, gm = self.g, float(inlet.gamma)
        _check_inlet(inlet)
        w = g.width_m
        (dux, duy), (dlx, dly), (pux, puy), (plx, ply) = pose.d_upper, pose.d_lower, pose.p_upper, pose.p_lower
        h_conv, h_div = k_channel(float(dux), float(duy), float(dlx), float(dly), float(pux), float(puy), float(plx),
                                  float(ply), g.h7_m / 2, self._fc, self._fd)
        ff_star = math.sqrt(gm / inlet.r_j_kg_k) * (2 / (gm + 1)) ** ((gm + 1) / (2 * (gm - 1)))
        c_a8e = self.c_a8e(pose)
        a_eff = pose.a8_m2 * c_a8e
        a_star_flow = inlet.w_kg_s * math.sqrt(inlet.tt_k) / (inlet.pt_pa * ff_star)
        npr = inlet.pt_pa / inlet.p_amb_pa
        choked = bool(npr >= pt_over_ps(1.0, gm))
        a_star = a_eff if choked else min(a_star_flow, a_eff)
        decay = g.l_dp_m / (g.aero.turning_relaxation_throat_heights * pose.h8_m)
        p_conv, p_u, p_l, sep_u, sep_l = k_pressures(
            h_conv, h_div, self._fd, w, float(a_star), float(a_eff), float(inlet.pt_pa), gm, choked,
            float(pose.vector_geom_rad), float(decay), g.aero.separation_pressure_ratio * float(inlet.p_amb_pa),
            float(inlet.p_amb_pa), *_tables(round(gm, 4)))
        return c_a8e, npr, choked, p_conv, p_u, p_l, sep_u, sep_l

    def _exit_thrust(self, pose: NozzlePose, inlet: NozzleInlet, p_u: np.ndarray, p_l: np.ndarray):
        """(axial, normal, ideal thrust) [N] of the exit plane (eq 17)."""
        (pux, puy), (plx, ply) = pose.p_upper, pose.p_lower
        seg_x, seg_y = float(pux) - float(plx), float(puy) - float(ply)
        return k_exit_thrust(float(p_u[-1]), float(p_l[-1]), float(pose.upper.ups), float(pose.lower.ups), seg_x, seg_y,
                             self._fe, self.g.width_m, float(inlet.pt_pa), float(inlet.tt_k), float(inlet.gamma),
                             float(inlet.r_j_kg_k), float(inlet.w_kg_s), float(inlet.p_amb_pa))

    def c_th(self, pose: NozzlePose, inlet: NozzleInlet) -> float:
        """Thrust coefficient |F| / F_ideal at one pose (eq 19-20), without the flap resultants."""
        _, _, _, _, p_u, p_l, _, _ = self._wall(pose, inlet)
        fx, fz, f_ideal = self._exit_thrust(pose, inlet, p_u, p_l)
        return math.hypot(fx, fz) / f_ideal

    def loads(self, pose: NozzlePose, inlet: NozzleInlet, with_reference: bool = True,
              reference_pose: NozzlePose | None = None) -> FlapLoads:
        """Wall pressures, flap resultants, coefficients and thrust at one pose.

        ``reference_pose`` (the same A8 and A9 undeflected) gives C_th,axis for C_thR;
        without it C_thR is 1.
        """
        g = self.g
        c_a8e, npr, choked, p_conv, p_u, p_l, sep_u, sep_l = self._wall(pose, inlet)
        s_c = self._fc * g.l_ed_m
        s_d = self._fd * g.l_dp_m
        pe, xe, f_u, xc_u, f_l, xc_l = k_resultants(p_conv, p_u, p_l, s_c, s_d, g.width_m, float(inlet.p_amb_pa))  # eq 21-23
        fx, fz, f_ideal = self._exit_thrust(pose, inlet, p_u, p_l)  # eq 17
        c_th = math.hypot(fx, fz) / f_ideal  # eq 19-20
        c_th_axis = c_th
        if with_reference and abs(float(pose.vector_geom_rad)) > 1e-12 and reference_pose is not None:
            # same Pt, Tt; the undeflected throat passes its own (larger) flow
            ref_inlet = NozzleInlet(inlet.pt_pa, inlet.tt_k, float(inlet.gamma), inlet.r_j_kg_k,
                                    inlet.w_kg_s * self.c_a8e(reference_pose) / c_a8e, inlet.p_amb_pa)
            c_th_axis = self.c_th(reference_pose, ref_inlet)
        c_thr = c_th / c_th_axis  # eq 36
        (dux, duy), (dlx, dly), (pux, puy), (plx, ply) = pose.d_upper, pose.d_lower, pose.p_upper, pose.p_lower
        wx, wz = k_wall_thrust(pe, f_u, f_l, g.h7_m / 2, float(dux), float(duy), float(dlx), float(dly), float(pux),
                               float(puy), float(plx), float(ply), g.h7_m, g.width_m, float(inlet.pt_pa), float(inlet.tt_k),
                               float(inlet.gamma), float(inlet.r_j_kg_k), float(inlet.w_kg_s), float(inlet.p_amb_pa))
        return FlapLoads(
            conv_force_n=(pe, pe), conv_centre_m=(xe, xe), div_force_n=(f_u, f_l),
            div_centre_m=(xc_u, xc_l), c_a8e=c_a8e, c_th=c_th, c_thr=c_thr,
            vector_eff_rad=math.atan2(-fz, fx), thrust_n=math.hypot(fx, fz), thrust_axial_n=fx,
            thrust_normal_n=-fz, npr=npr, thrust_wall_n=math.hypot(wx, wz), vector_wall_rad=math.atan2(-wz, wx),
            choked=choked, separated=(bool(sep_u), bool(sep_l)),
            s_conv_m=s_c, p_conv_pa=np.vstack([p_conv, p_conv]), s_div_m=s_d, p_div_pa=np.vstack([p_u, p_l]),
        )
