"""Identification of the deflection law against every section V trend at once (issue 24, item 2).

A law here is how the nozzle makes a geometric vector angle: the throat line tilted by
``throat_tilt_per_deg`` x the angle (> 0 with the jet, < 0 against it; the flaps' common motion
keeps A8), and whether A8 is then held (the frozen inlet) or trimmed by the NL loop (the coupled
inlet: the engine's loops settled). Each law runs the whole load spectrum
(:func:`tvsim.sim.paper_figures.spectrum_figures`) and is judged on each trend as the paper
states it, with the loads read as signed ratios (the A8 loads keep their sign here, so that is
also the ratio of magnitudes). A law's nozzle is the geometry file's with the tilt replaced; it
is not validated over the whole envelope (a negative tilt needs A9 strokes beyond today's limits
at -20 deg and the smallest A8): only the spectrum's poses are used, and a pose the linkage
cannot place is reported as such.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["TILTS", "Trend", "judge", "law_nozzle", "calibrate_discharge", "identify", "markdown"]

TILTS = (-0.4, -0.2, 0.0, 0.2, 0.4, 0.6)
TOLERANCE = 0.30  # a figure is reproduced within +-30 % of the paper's (the done-when)


@dataclass(frozen=True)
class Trend:
    """One section V trend: what tvsim gives and whether that is the paper's."""

    name: str
    value: str
    reproduced: bool


def _within(x: float, target: float) -> bool:
    return abs(x - target) <= TOLERANCE * abs(target)


def judge(fig: dict) -> list[Trend]:
    """The section V-A/V-B trends of one spectrum (a :func:`spectrum_figures` block)."""
    flow = fig["flow_capacity_change_pct_20deg_by_condition"]
    spread = max(flow.values()) - min(flow.values())
    lower = fig["a8_lower_load_ratio_by_deg_by_condition"]
    # "first rises, then falls": above 1 at some angle below 20 deg, and lower at 20 deg than that peak
    rise_fall = [c for c, r in lower.items()
                 if max(list(r.values())[1:-1]) > 1.0 and list(r.values())[-1] < max(list(r.values())[1:-1])]
    eff = fig["effective_vector_angle_deg_20deg_by_condition"]
    below = all(v < 20.0 for v in eff.values())
    closer = eff["ground_pla110"] > eff["ground_pla70"]
    mean_lower = fig["a8_lower_load_ratio_by_deg"]
    return [
        Trend("flow capacity -6.5 %, the same in every state",
              f"{fig['flow_capacity_change_pct_20deg']:.2f} % (spread {spread:.2f} points)",
              _within(fig["flow_capacity_change_pct_20deg"], -6.5) and spread < 1.0),
        Trend("C_thR -0.5 %", f"{fig['thrust_coeff_change_pct_20deg']:.2f} %",
              _within(fig["thrust_coeff_change_pct_20deg"], -0.5)),
        Trend("upper A8 load about 2x", f"{fig['a8_upper_load_ratio_20deg']:.2f}x",
              _within(fig["a8_upper_load_ratio_20deg"], 2.0)),
        Trend("lower A8 load first rises, then falls",
              " ".join(f"{v:.2f}" for v in mean_lower.values()) + f" ({len(rise_fall)}/5 states)", len(rise_fall) == 5),
        Trend("effective angle slightly below geometric, closer at high power",
              f"{min(eff.values()):.1f}-{max(eff.values()):.1f} deg", below and closer),
    ]


def law_nozzle(base, tilt: float, discharge_k: float | None = None):
    """The nozzle ``base`` with its throat tilt per degree replaced by ``tilt`` (and its throat
    turning-loss coefficient by ``discharge_k``, when given)."""
    from tvsim.models.nozzle.aero import NozzleAero
    from tvsim.models.nozzle.estimator import Nozzle
    from tvsim.models.nozzle.kinematics import Kinematics

    g = base.kin.g
    update: dict = {"throat_tilt_per_deg": float(tilt)}
    if discharge_k is not None:
        update["aero"] = g.aero.model_copy(update={"turning_discharge_k": float(discharge_k)})
    g = g.model_copy(update=update)
    return Nozzle(Kinematics(g), NozzleAero(g))


DISCHARGE_K_RANGE = (0.0, 1.5)  # 1 - k sin^2(vector): k 0 (no turning loss) to 1.5 (a 17 % loss at 20 deg)
FLOW_TARGET_PCT = -6.5  # the paper's flow capacity change at 20 deg (V-A)


def calibrate_discharge(engine_model, base_nozzle, tilt: float, coupled: bool) -> float:
    """The turning-loss coefficient that gives the law the paper's mean flow capacity change at 20 deg
    (secant on the spectrum's mean; C_A8e is linear in it at a pose), within DISCHARGE_K_RANGE."""
    from tvsim.sim.paper_figures import spectrum_figures

    def flow(k: float) -> float:
        return spectrum_figures(engine_model, law_nozzle(base_nozzle, tilt, k), coupled=coupled)[
            "flow_capacity_change_pct_20deg"] - FLOW_TARGET_PCT

    k0 = base_nozzle.kin.g.aero.turning_discharge_k
    k1, f0 = k0 + 0.2, flow(k0)
    for _ in range(6):
        f1 = flow(k1)
        if abs(f1) < 1e-4 or f1 == f0:
            break
        k0, k1, f0 = k1, k1 - f1 * (k1 - k0) / (f1 - f0), f1
        k1 = min(max(k1, DISCHARGE_K_RANGE[0]), DISCHARGE_K_RANGE[1])
    return k1


def identify(engine_model, base_nozzle, tilts=TILTS, progress=None, calibrate: bool = False) -> list[dict]:
    """One row per law (tilt x inlet): its trends, or why it has none. With ``calibrate``, each law's
    throat turning-loss coefficient is first set so that its mean flow capacity change at 20 deg is the
    paper's (:func:`calibrate_discharge`): the flow level is then fitted, its spread over the states and
    every other trend are the law's predictions."""
    from tvsim.models.nozzle.kinematics import KinematicsError
    from tvsim.sim.paper_figures import spectrum_figures

    rows = []
    for tilt in tilts:
        for coupled in (False, True):
            law = {"throat_tilt_per_deg": float(tilt), "a8": "trimmed (NL loop settled)" if coupled else "held"}
            try:
                k = calibrate_discharge(engine_model, base_nozzle, tilt, coupled) if calibrate \
                    else base_nozzle.kin.g.aero.turning_discharge_k
                law["turning_discharge_k"] = k
                noz = law_nozzle(base_nozzle, tilt, k)
                trends = judge(spectrum_figures(engine_model, noz, coupled=coupled))
                rows.append({**law, "trends": [t.__dict__ for t in trends], "reproduced": sum(t.reproduced for t in trends)})
            except KinematicsError as exc:
                rows.append({**law, "trends": [], "reproduced": 0, "error": str(exc)})
            if progress is not None:
                progress()
    return rows


def markdown(rows: list[dict]) -> str:
    """Law x trend: the value, with a tick where it is the paper's."""
    names = next((r["trends"] for r in rows if r["trends"]), [])
    head = "| tilt / deg | A8 | turning loss k | " + " | ".join(t["name"] for t in names) + " | reproduced |"
    out = [head, "|---|---|---|" + "---|" * len(names) + "---|"]
    for r in rows:
        if not r["trends"]:
            out.append(f"| {r['throat_tilt_per_deg']:+.2f} | {r['a8']} | - | " + " | ".join("-" for _ in names)
                       + f" | none: {r.get('error', '')} |")
            continue
        cells = [("**yes** " if t["reproduced"] else "no ") + t["value"] for t in r["trends"]]
        out.append(f"| {r['throat_tilt_per_deg']:+.2f} | {r['a8']} | {r['turning_discharge_k']:.3f} | " + " | ".join(cells)
                   + f" | {r['reproduced']}/{len(cells)} |")
    return "\n".join(out) + "\n"
