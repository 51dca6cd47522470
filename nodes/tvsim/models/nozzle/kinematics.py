"""2DCD kinematics: four actuator strokes <-> flap angles, A8, A9, throat tilt, vector angle.

Per side (side-local coordinates, y outward; the lower side is mirrored):

- A8 chain (eq 9-16): the actuator M-K sets the rocker arm's angle about its pivot N
  (triangle M-K-N, eq 10); the rocker's other arm N-H pulls the rod G-H, which sets the
  convergent flap angle epsilon about E (triangle E-G-N, eq 11-12).
- A9 chain (eq 1-4): the square ring holds the pull rod's pin A at height R_A and moves it
  horizontally with the A9 actuator; the rod A-B (length L_AB) sets the divergent flap angle
  upsilon about the throat hinge D, B being the bracket at L_DC along and L_h out of the flap.

Every circle-circle closure is solved in closed form; the branch of each is fixed once from
the reference configuration (all strokes zero), so forward and inverse are exact inverses.

Global conventions: flap direction angles theta are measured from the axis, up positive;
the upper divergent flap has theta_u = upsilon_u, the lower theta_l = -upsilon_l. The
geometric vector angle is delta = -(theta_u + theta_l)/2: positive when both divergent
flaps turn toward the lower side, i.e. the jet is deflected down (normal thrust up).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tvsim.errors import DomainError
from tvsim.models.nozzle.geometry import NozzleGeometry

__all__ = ["SideAngles", "NozzlePose", "Kinematics", "KinematicsError"]


class KinematicsError(DomainError):
    """A linkage that cannot close (out of reach) at the requested pose."""


def _circle_intersections(c0, r0, c1, r1):
    dx, dy = c1[0] - c0[0], c1[1] - c0[1]
    d = math.hypot(dx, dy)
    if d > r0 + r1 or d < abs(r0 - r1) or d == 0.0:
        return None
    a = (r0 * r0 - r1 * r1 + d * d) / (2 * d)
    h = math.sqrt(max(r0 * r0 - a * a, 0.0))
    mx, my = c0[0] + a * dx / d, c0[1] + a * dy / d
    return (mx + h * dy / d, my - h * dx / d), (mx - h * dy / d, my + h * dx / d)


def _side_of(a, b, p) -> float:
    """Sign of the cross product (b - a) x (p - a)."""
    return math.copysign(1.0, (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]))


def _pick(sols, a, b, sign):
    if sols is None:
        return None
    s0, s1 = sols
    return s0 if _side_of(a, b, s0) == sign else s1


@dataclass(frozen=True)
class SideAngles:
    """One side's flap angles [rad] (side-local: epsilon inward, upsilon outward positive)."""

    eps: float  # convergent flap angle from the axis, pointing inward
    ups: float  # divergent flap angle from the axis, pointing outward


@dataclass(frozen=True)
class NozzlePose:
    """Geometry of the whole nozzle at one set of strokes."""

    strokes_m: tuple[float, float, float, float]  # a8_upper, a8_lower, a9_upper, a9_lower
    upper: SideAngles
    lower: SideAngles
    a8_m2: float
    a9_m2: float
    h8_m: float
    h9_m: float
    throat_tilt_rad: float
    vector_geom_rad: float
    d_upper: tuple[float, float]  # throat hinge points, global (x, y)
    d_lower: tuple[float, float]
    p_upper: tuple[float, float]  # exit points, global
    p_lower: tuple[float, float]


class Kinematics:
    """Forward and inverse kinematics of one geometry.

    Raises
    ------
    KinematicsError
        At construction, when the reference pose or any pose on the envelope cannot close.
    """

    def __init__(self, geom: NozzleGeometry) -> None:
        self.g = geom
        g = geom
        self._e = (0.0, g.h7_m / 2)
        self._n = (g.n_x_m, g.n_y_m)
        self._m = (g.m_x_m, g.m_y_m)
        self._bend = math.radians(g.rocker_bend_deg)
        self._r_b = math.hypot(g.l_dc_m, g.l_h_m)
        self._b_off = math.atan2(g.l_h_m, g.l_dc_m)
        # reference pose fixes the branches and the stroke zeros
        h8 = g.reference.a8_m2 / g.width_m
        eps0 = self._eps_for_half_height(h8 / 2)
        ups0 = math.asin(min((g.reference.a9_over_a8 - 1.0) * h8 / (2 * g.l_dp_m), 0.99))
        self._sign_h = self._sign_k = self._sign_b = 0.0
        g_pt = self._g_point(eps0)
        h_sols = _circle_intersections(self._n, g.l_nh_m, g_pt, g.l_gh_m)
        if h_sols is None:
            raise KinematicsError("nozzle geometry: rod G-H cannot reach the rocker at the reference pose")
        h_pt = max(h_sols, key=lambda p: p[0])  # the rocker's rod arm points downstream
        self._sign_h = _side_of(self._n, g_pt, h_pt)
        self._l_mk0 = 0.0
        self._l_mk0 = self._actuator_length(eps0)
        d0 = self._d_point(eps0)
        b0 = self._b_point(d0, ups0)
        self._x_a0 = 0.0
        self._x_a0 = self._x_a(d0, ups0)
        self._sign_b = _side_of((self._x_a0, g.r_a_m), d0, b0)
        # convergent angles the forward solve searches: the envelope's, 10 deg either side
        env = g.envelope
        self._eps_bracket = (self._eps_for_half_height(env.a8_m2[1] / g.width_m / 2) - math.radians(10.0),
                             self._eps_for_half_height(env.a8_m2[0] / g.width_m / 2) + math.radians(10.0))
        self._eps_table = None
        try:
            e_grid = np.linspace(self._eps_bracket[0], self._eps_bracket[1], 400)
            s_grid = np.array([self._actuator_length(e) for e in e_grid])
            if np.all(np.diff(s_grid) > 0):
                self._eps_table = (s_grid, e_grid)
            elif np.all(np.diff(s_grid) < 0):
                self._eps_table = (s_grid[::-1], e_grid[::-1])
        except KinematicsError:
            self._eps_table = None  # part of the bracket unreachable: the bracketed solve remains

    # -- A8 chain -----------------------------------------------------------------------
    def _eps_for_half_height(self, half: float) -> float:
        s = (self.g.h7_m / 2 - half) / self.g.l_ed_m
        if not -1.0 < s < 1.0:
            raise KinematicsError(f"half throat height {half:.4f} m is out of reach of the convergent flap")
        return math.asin(s)

    def _g_point(self, eps: float):
        return (self._e[0] + self.g.l_eg_m * math.cos(eps), self._e[1] - self.g.l_eg_m * math.sin(eps))

    def _d_point(self, eps: float):
        return (self._e[0] + self.g.l_ed_m * math.cos(eps), self._e[1] - self.g.l_ed_m * math.sin(eps))

    def _h_point(self, eps: float):
        gp = self._g_point(eps)
        h = _pick(_circle_intersections(self._n, self.g.l_nh_m, gp, self.g.l_gh_m), self._n, gp, self._sign_h)
        if h is None:
            raise KinematicsError(f"rod G-H cannot reach the rocker at convergent angle {math.degrees(eps):.2f} deg")
        return h

    def _k_point_from_h(self, h):
        ang = math.atan2(h[1] - self._n[1], h[0] - self._n[0]) + self._bend
        return (self._n[0] + self.g.l_kn_m * math.cos(ang), self._n[1] + self.g.l_kn_m * math.sin(ang))

    def _actuator_length(self, eps: float) -> float:
        k = self._k_point_from_h(self._h_point(eps))
        return math.hypot(k[0] - self._m[0], k[1] - self._m[1]) - self._l_mk0

    def _eps_from_a8_stroke(self, stroke: float) -> float:
        """Forward A8 chain: actuator stroke -> convergent angle.

        A start from a dense table of the closed-form inverse, then Newton (bracketed)."""
        if self._eps_table is not None:
            s_tab, e_tab = self._eps_table
            if s_tab[0] <= stroke <= s_tab[-1]:
                eps = float(np.interp(stroke, s_tab, e_tab))
                for _ in range(8):
                    f = self._actuator_length(eps) - stroke
                    if abs(f) < 1e-14:
                        return eps
                    de = 1e-7
                    df = (self._actuator_length(eps + de) - f - stroke) / de
                    eps -= f / df
                return eps
        lo, hi = self._eps_bracket
        f_lo, f_hi = self._actuator_length(lo) - stroke, self._actuator_length(hi) - stroke
        if f_lo * f_hi > 0:
            raise KinematicsError(f"A8 stroke {stroke:.4f} m is outside the linkage's reach")
        eps = 0.5 * (lo + hi)
        for _ in range(100):  # safeguarded Newton (bisection fallback)
            f = self._actuator_length(eps) - stroke
            if abs(f) < 1e-14:
                break
            if (f < 0) == (f_lo < 0):
                lo, f_lo = eps, f
            else:
                hi = eps
            de = 1e-7
            df = (self._actuator_length(eps + de) - self._actuator_length(eps - de)) / (2 * de)
            nxt = eps - f / df if df != 0 else 0.5 * (lo + hi)
            eps = nxt if lo < nxt < hi else 0.5 * (lo + hi)
        return eps

    # -- A9 chain -----------------------------------------------------------------------
    def _b_point(self, d, ups: float):
        return (d[0] + self._r_b * math.cos(ups + self._b_off), d[1] + self._r_b * math.sin(ups + self._b_off))

    def _x_a(self, d, ups: float) -> float:
        b = self._b_point(d, ups)
        dy = self.g.r_a_m - b[1]
        if abs(dy) >= self.g.l_ab_m:
            raise KinematicsError(f"pull rod A-B cannot reach the square ring at divergent angle {math.degrees(ups):.2f} deg")
        return b[0] - math.sqrt(self.g.l_ab_m ** 2 - dy * dy) - self._x_a0  # eq 3: rod angle from dy / L_AB

    def _ups_from_a9_stroke(self, d, stroke: float) -> float:
        a = (self._x_a0 + stroke, self.g.r_a_m)
        b = _pick(_circle_intersections(d, self._r_b, a, self.g.l_ab_m), a, d, self._sign_b)
        if b is None:
            raise KinematicsError(f"A9 stroke {stroke:.4f} m: pull rod cannot reach the divergent flap")
        return math.atan2(b[1] - d[1], b[0] - d[0]) - self._b_off

    def rod_angle(self, d, ups: float) -> float:
        """Angle delta of the pull rod A-B with the horizontal [rad] (eq 3)."""
        b = self._b_point(d, ups)
        return math.asin((self.g.r_a_m - b[1]) / self.g.l_ab_m)

    # -- global assembly ----------------------------------------------------------------
    @staticmethod
    def _to_global(p, upper: bool):
        return (p[0], p[1] if upper else -p[1])

    def side_points(self, side: SideAngles, upper: bool) -> dict[str, tuple[float, float]]:
        """Side-local points E, G, D, P, B, H, K, N, M, A of one side."""
        d = self._d_point(side.eps)
        h = self._h_point(side.eps)
        return {
            "E": self._e, "G": self._g_point(side.eps), "D": d,
            "P": (d[0] + self.g.l_dp_m * math.cos(side.ups), d[1] + self.g.l_dp_m * math.sin(side.ups)),
            "B": self._b_point(d, side.ups), "H": h, "K": self._k_point_from_h(h), "N": self._n, "M": self._m,
            "A": (self._x_a(d, side.ups) + self._x_a0, self.g.r_a_m),
        }

    def pose_from_angles(self, upper: SideAngles, lower: SideAngles) -> NozzlePose:
        """Pose (areas, tilt, vector angle, strokes) from the four flap angles."""
        g = self.g
        du, dl = self._d_point(upper.eps), self._d_point(lower.eps)
        pu = (du[0] + g.l_dp_m * math.cos(upper.ups), du[1] + g.l_dp_m * math.sin(upper.ups))
        pl = (dl[0] + g.l_dp_m * math.cos(lower.ups), dl[1] + g.l_dp_m * math.sin(lower.ups))
        du_g, dl_g = self._to_global(du, True), self._to_global(dl, False)
        pu_g, pl_g = self._to_global(pu, True), self._to_global(pl, False)
        h8 = math.hypot(du_g[0] - dl_g[0], du_g[1] - dl_g[1])
        h9 = math.hypot(pu_g[0] - pl_g[0], pu_g[1] - pl_g[1])
        tilt = math.atan2(du_g[0] - dl_g[0], du_g[1] - dl_g[1])
        strokes = (self._actuator_length(upper.eps), self._actuator_length(lower.eps),
                   self._x_a(du, upper.ups), self._x_a(dl, lower.ups))
        return NozzlePose(strokes, upper, lower, h8 * g.width_m, h9 * g.width_m, h8, h9, tilt,
                          -0.5 * (upper.ups - lower.ups), du_g, dl_g, pu_g, pl_g)

    def forward(self, strokes_m: tuple[float, float, float, float]) -> NozzlePose:
        """Four strokes (A8 upper, A8 lower, A9 upper, A9 lower) [m] -> pose."""
        s8u, s8l, s9u, s9l = strokes_m
        if not all(math.isfinite(s) for s in strokes_m):
            raise KinematicsError(f"strokes {tuple(strokes_m)} m must be finite")
        eu, el = self._eps_from_a8_stroke(s8u), self._eps_from_a8_stroke(s8l)
        uu = self._ups_from_a9_stroke(self._d_point(eu), s9u)
        ul = self._ups_from_a9_stroke(self._d_point(el), s9l)
        return self.pose_from_angles(SideAngles(eu, uu), SideAngles(el, ul))

    def _throat(self, a8_m2: float, tilt: float) -> tuple[float, float]:
        """Convergent angles (upper, lower) giving throat length A8/W at a tilt [rad]."""
        g = self.g
        h8 = a8_m2 / g.width_m
        eu = el = self._eps_for_half_height(h8 / 2)
        for _ in range(60):  # 2x2 Newton: throat length and tilt
            du, dl = self._d_point(eu), self._d_point(el)
            r = (math.hypot(du[0] - dl[0], du[1] + dl[1]) - h8, math.atan2(du[0] - dl[0], du[1] + dl[1]) - tilt)
            if abs(r[0]) < 1e-15 and abs(r[1]) < 1e-15:
                break
            h = 1e-8
            jac = []
            for de in ((h, 0.0), (0.0, h)):
                du2, dl2 = self._d_point(eu + de[0]), self._d_point(el + de[1])
                r2 = (math.hypot(du2[0] - dl2[0], du2[1] + dl2[1]) - h8, math.atan2(du2[0] - dl2[0], du2[1] + dl2[1]) - tilt)
                jac.append(((r2[0] - r[0]) / h, (r2[1] - r[1]) / h))
            a, c = jac[0]
            b, d = jac[1]
            det = a * d - b * c
            if det == 0.0 or not math.isfinite(det):
                raise KinematicsError(f"no throat of A8 {a8_m2:g} m^2 at a tilt of {math.degrees(tilt):g} deg")
            eu -= (d * r[0] - b * r[1]) / det
            el -= (-c * r[0] + a * r[1]) / det
        return eu, el

    def inverse_angles(self, a8_m2: float, a9_m2: float, vector_deg: float) -> tuple[SideAngles, SideAngles]:
        """Flap angles for A8, A9 and a geometric vector angle (throat tilted per config)."""
        g = self.g
        if not all(math.isfinite(v) for v in (a8_m2, a9_m2, vector_deg)):
            raise KinematicsError(f"demand A8 {a8_m2!r} m^2, A9 {a9_m2!r} m^2, vector {vector_deg!r} deg must be finite")
        delta = math.radians(vector_deg)
        eu, el = self._throat(a8_m2, math.radians(g.throat_tilt_per_deg * vector_deg))
        du, dl = self._d_point(eu), self._d_point(el)
        h9 = a9_m2 / g.width_m

        def exit_height(beta: float) -> float:
            uu, ul = beta - delta, beta + delta
            pu = (du[0] + g.l_dp_m * math.cos(uu), du[1] + g.l_dp_m * math.sin(uu))
            pl = (dl[0] + g.l_dp_m * math.cos(ul), -(dl[1] + g.l_dp_m * math.sin(ul)))
            return math.hypot(pu[0] - pl[0], pu[1] - pl[1])

        beta = math.asin(max(min((h9 - a8_m2 / g.width_m) / (2 * g.l_dp_m), 0.99), -0.99))
        for _ in range(60):
            f = exit_height(beta) - h9
            if abs(f) < 1e-15:
                break
            df = (exit_height(beta + 1e-8) - exit_height(beta - 1e-8)) / 2e-8
            if df == 0.0 or not math.isfinite(df):
                raise KinematicsError(f"no divergent flap angle gives A9 {a9_m2:g} m^2")
            beta -= f / df
        return SideAngles(eu, beta - delta), SideAngles(el, beta + delta)

    def clamp_demand(self, a8_m2: float, a9_m2: float, vector_deg: float) -> tuple[float, float, float, bool]:
        """The demand saturated to the envelope (A8, A9/A8, vector angle), and whether it was clipped."""
        if not all(math.isfinite(v) for v in (a8_m2, a9_m2, vector_deg)):
            raise KinematicsError(f"demand A8 {a8_m2!r} m^2, A9 {a9_m2!r} m^2, vector {vector_deg!r} deg must be finite")
        env = self.g.envelope
        a8 = min(max(a8_m2, env.a8_m2[0]), env.a8_m2[1])
        a9 = min(max(a9_m2, a8 * env.a9_over_a8[0]), a8 * env.a9_over_a8[1])
        vec = min(max(vector_deg, env.vector_deg[0]), env.vector_deg[1])
        return a8, a9, vec, (a8, a9, vec) != (a8_m2, a9_m2, vector_deg)

    def inverse(self, a8_m2: float, a9_m2: float, vector_deg: float) -> NozzlePose:
        """Demands -> pose (including the four strokes)."""
        up, lo = self.inverse_angles(a8_m2, a9_m2, vector_deg)
        return self.pose_from_angles(up, lo)

    def stroke_flags(self, strokes_m) -> list[str]:
        """Names of the strokes beyond their limits."""
        g = self.g
        names = ("a8_upper", "a8_lower", "a9_upper", "a9_lower")
        lim = (g.stroke_limits_m.a8, g.stroke_limits_m.a8, g.stroke_limits_m.a9, g.stroke_limits_m.a9)
        return [n for n, s, (lo, hi) in zip(names, strokes_m, lim) if not lo <= s <= hi]

    def validate_envelope(self, n: int = 5) -> None:
        """Close every linkage over the envelope corners and a grid inside; strokes within limits.

        Raises
        ------
        KinematicsError
            Naming the pose that fails.
        """
        env = self.g.envelope
        for i in range(n):
            a8 = env.a8_m2[0] + (env.a8_m2[1] - env.a8_m2[0]) * i / (n - 1)
            for j in range(n):
                ratio = env.a9_over_a8[0] + (env.a9_over_a8[1] - env.a9_over_a8[0]) * j / (n - 1)
                for k in range(n):
                    vec = env.vector_deg[0] + (env.vector_deg[1] - env.vector_deg[0]) * k / (n - 1)
                    try:
                        pose = self.inverse(a8, a8 * ratio, vec)
                    except (KinematicsError, ValueError, ZeroDivisionError) as exc:
                        raise KinematicsError(f"envelope: A8 {a8:.3f} m^2, A9/A8 {ratio:.2f}, vector {vec:+.1f} deg: {exc}") from None
                    bad = self.stroke_flags(pose.strokes_m)
                    if bad:
                        raise KinematicsError(
                            f"envelope: A8 {a8:.3f} m^2, A9/A8 {ratio:.2f}, vector {vec:+.1f} deg needs strokes "
                            f"{', '.join(f'{b} {s:+.4f} m' for b, s in zip(('a8_upper', 'a8_lower', 'a9_upper', 'a9_lower'), pose.strokes_m) if b in bad)} beyond stroke_limits_m"
                        )
