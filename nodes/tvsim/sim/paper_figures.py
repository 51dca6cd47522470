"""Section V of the paper, figure by figure, as it defines them: the load spectrum's trends over its
five flight states, the actuator test's displacement fluctuation and the Fig 17 run's disturbances.

Each spectrum figure is given for every flight state (``..._by_condition``) and as the mean over
the five; loads are read as signed ratios F(angle) / F(0 deg) (every A8 load here is a compression
of the same sign at each angle, so the signed ratio is also the ratio of magnitudes; where a load
changes sign its ratio is negative). The spectrum is computed with the engine inlet frozen (the
CFD's boundary conditions of the undeflected engine) or coupled (the FADEC loops settled at the
deflection: :func:`tvsim.sim.spectrum.load_point`).
"""

from __future__ import annotations

import math
from statistics import fmean

import numpy as np

__all__ = ["spectrum_figures", "actuator_test_figures", "run_figures", "paper_config", "PAPER_VALUES", "markdown"]

GROUND_STATE = "ground_pla110"  # the actuator test's headline state: the largest load change of the ground states


# the paper's section V values (numbers read from its text and figures; trends as it states them)
PAPER_VALUES = {
    "flow_capacity_change_pct_20deg": (-6.5, "C_A8e(20 deg) / C_A8e(0) - 1, the same in every state (V-A)"),
    "thrust_coeff_change_pct_20deg": (-0.5, "C_thR(20 deg) / C_thR(0) - 1 (V-A)"),
    "a8_upper_load_ratio_20deg": (2.0, "upper A8 actuator load at 20 deg / at 0 deg: rises about 2x (V-B)"),
    "a8_lower_load_ratio_by_deg": ("first rises, then falls", "lower A8 actuator load / at 0 deg, 0-20 deg (V-B)"),
    "effective_vector_angle_deg_20deg": ("slightly below 20", "jet angle at 20 deg geometric, closer at high power (V-A)"),
    "a8_displacement_fluctuation_pct": (1.225, f"actuator test (V-C): max |x - x_cmd| / commanded displacement, upper A8, "
                                        f"loads 0-20-0 deg at {GROUND_STATE}"),
    "nl_variation_pct": (1.78, "Fig 17: max |NL - NL(0)| / NL(0)"),
    "sm_hpc_variation_pct": (2.88, "Fig 17: max |SM_HPC - SM_HPC(0)| (tvsim: margin points; the paper states no unit)"),
}


def _fmt(v) -> str:
    if isinstance(v, dict):
        return ", ".join(f"{k}: {_fmt(x)}" for k, x in v.items())
    return v if isinstance(v, str) else f"{v:.3g}"


def markdown(block: dict) -> str:
    """The block as a Markdown table: the paper's value, tvsim's (frozen and coupled spectrum), by state."""
    rows = ["| figure | paper | tvsim (frozen inlet) | tvsim (coupled) | by flight state (frozen) | definition |",
            "|---|---|---|---|---|---|"]
    for key, (paper, definition) in PAPER_VALUES.items():
        coupled = block["coupled_spectrum"].get(key, "")
        by = block.get(f"{key}_by_condition", "")
        rows.append(f"| `{key}` | {_fmt(paper)} | {_fmt(block[key])} | {_fmt(coupled) if coupled != '' else ''} | "
                    f"{_fmt(by) if by != '' else ''} | {definition.replace('|', chr(92) + '|')} |")
    return "\n".join(rows) + "\n"


def _mean_by(by: dict[str, float]) -> float:
    return float(fmean(by.values()))


def spectrum_figures(engine_model, nozzle, coupled: bool = False) -> dict:
    """The section V-A/V-B figures of the load spectrum (5 flight states x 0-20 deg)."""
    from tvsim.sim.spectrum import ANGLES, SPECTRUM, load_point

    pts = {(name, a): load_point(engine_model, nozzle, h, m, p, a, coupled=coupled)[0]
           for name, h, m, p in SPECTRUM for a in ANGLES}
    names = [c[0] for c in SPECTRUM]
    top = ANGLES[-1]
    flow = {c: (pts[c, top].loads.c_a8e / pts[c, 0.0].loads.c_a8e - 1.0) * 100.0 for c in names}
    thrust = {c: (pts[c, top].loads.c_thr / pts[c, 0.0].loads.c_thr - 1.0) * 100.0 for c in names}
    upper = {c: pts[c, top].upper.f_a8_n / pts[c, 0.0].upper.f_a8_n for c in names}
    lower = {c: {f"{a:g}": pts[c, a].lower.f_a8_n / pts[c, 0.0].lower.f_a8_n for a in ANGLES} for c in names}
    eff = {c: math.degrees(pts[c, top].loads.vector_eff_rad) for c in names}
    return {
        "inlet": "coupled (FADEC loops settled)" if coupled else "frozen (undeflected engine)",
        "flow_capacity_change_pct_20deg": _mean_by(flow), "flow_capacity_change_pct_20deg_by_condition": flow,
        "thrust_coeff_change_pct_20deg": _mean_by(thrust), "thrust_coeff_change_pct_20deg_by_condition": thrust,
        "a8_upper_load_ratio_20deg": _mean_by(upper), "a8_upper_load_ratio_20deg_by_condition": upper,
        "a8_lower_load_ratio_by_deg": {f"{a:g}": float(fmean(lower[c][f"{a:g}"] for c in names)) for a in ANGLES},
        "a8_lower_load_ratio_by_deg_by_condition": lower,
        "effective_vector_angle_deg_20deg": _mean_by(eff), "effective_vector_angle_deg_20deg_by_condition": eff,
    }


def actuator_test_figures(bank, engine_model, nozzle) -> dict:
    """The section V-C actuator test at every flight state: the upper A8 actuator held at its command
    while the loads follow 0 -> 20 -> 0 deg; the fluctuation over the command and over the stroke."""
    from tvsim.sim.actuator_test import load_disturbance
    from tvsim.sim.spectrum import SPECTRUM

    by = {c[0]: load_disturbance(bank, engine_model, nozzle, c[0])[0] for c in SPECTRUM}
    return {
        "a8_displacement_fluctuation_pct": by[GROUND_STATE]["fluctuation_pct_of_command"],
        "a8_displacement_fluctuation_state": GROUND_STATE,
        "a8_displacement_fluctuation_pct_by_condition": {c: d["fluctuation_pct_of_command"] for c, d in by.items()},
        "a8_displacement_fluctuation_pct_of_stroke_by_condition": {c: d["fluctuation_pct_of_stroke"] for c, d in by.items()},
        "a8_upper_load_change_n_by_condition": {c: d["load_change_n"] for c, d in by.items()},
    }


def run_figures(signals: dict) -> dict:
    """The Fig 17 run's disturbances from its signals: NL and NH in %, fan and HPC surge margins in
    margin points and relative to their undeflected value."""
    def var(key: str) -> float:
        x = np.asarray(signals[key], dtype=float)
        return float(np.max(np.abs(x - x[0])))

    def rel(key: str) -> float:
        x0 = float(np.asarray(signals[key], dtype=float)[0])
        return var(key) / abs(x0) * 100.0

    return {
        "nl_variation_pct": rel("nl_rpm"), "nh_variation_pct": rel("nh_rpm"),
        "sm_hpc_variation_pct": var("sm_hpc_pct"), "sm_unit": "margin points (SM in %)",
        "sm_hpc_variation_rel_pct": rel("sm_hpc_pct"),
        "sm_fan_variation_points": var("sm_fan_pct"), "sm_fan_variation_rel_pct": rel("sm_fan_pct"),
    }


def paper_config(engine_model, nozzle, bank, fig17_signals: dict, configuration: str) -> dict:
    """The output contract's ``paper_config`` block: spectrum figures (frozen and coupled inlet), the
    actuator test and the Fig 17 run, for the configuration named."""
    frozen = spectrum_figures(engine_model, nozzle)
    return {"configuration": configuration, **frozen,
            "coupled_spectrum": spectrum_figures(engine_model, nozzle, coupled=True),
            **actuator_test_figures(bank, engine_model, nozzle), **run_figures(fig17_signals)}
