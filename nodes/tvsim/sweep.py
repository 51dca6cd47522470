"""``./tvsim sweep SPEC``: a matrix of scenarios through the in-process runner, in parallel.

A sweep file (``config/sweeps/NAME.yaml``) names a base scenario and a matrix of overrides;
every combination is one run (its own worker process), and the summaries go into one table
(CSV and Markdown) with each run's ``summary.json`` beside it.

Overrides: ``controller`` (baseline, compensated), ``altitude_m``, ``mach``, ``dt_isa_k``,
``duration_s``, ``pla_deg`` (a constant PLA), ``vector_peak_deg`` (the base vector profile
scaled so that its largest value is this).
"""

from __future__ import annotations

import csv
import itertools
import json
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Literal

from pydantic import Field

from tvsim.configio import StrictModel

__all__ = ["SweepSpec", "expand", "run_sweep"]


class Matrix(StrictModel):
    """Values to combine (every list optional; the base scenario's value when absent)."""

    controller: list[Literal["baseline", "compensated"]] | None = None
    altitude_m: list[float] | None = None
    mach: list[float] | None = None
    dt_isa_k: list[float] | None = None
    duration_s: list[float] | None = None
    pla_deg: list[float] | None = None
    vector_peak_deg: list[float] | None = None


class SweepSpec(StrictModel):
    """A sweep file."""

    name: str
    description: str = ""
    scenario: str
    matrix: Matrix
    columns: list[str] = Field(default_factory=lambda: ["nl_variation_pct", "sm_hpc_variation_pct", "a8_upper_fluctuation_pct",
                                                        "t41_max_k", "sm_hpc_min_pct", "c_a8e_min", "engine_failed_steps"])


def expand(spec: SweepSpec) -> list[dict]:
    """The runs: one dict of overrides per combination, in a stable order."""
    axes = {k: v for k, v in spec.matrix.model_dump().items() if v}
    keys = list(axes)
    return [dict(zip(keys, combo)) for combo in itertools.product(*(axes[k] for k in keys))] or [{}]


def _scenario(base, ov: dict):
    upd = {k: v for k, v in ov.items() if k in ("controller", "altitude_m", "mach", "dt_isa_k", "duration_s")}
    if "pla_deg" in ov:
        upd["pla_deg"] = [[0.0, float(ov["pla_deg"])]]
    if "vector_peak_deg" in ov:
        peak = max(abs(p[1]) for p in base.vector_deg) or 1.0
        upd["vector_deg"] = [[p[0], p[1] * float(ov["vector_peak_deg"]) / peak] for p in base.vector_deg]
    tag = "_".join(f"{k}={v}" for k, v in ov.items()) or "base"
    upd["name"] = f"{base.name}[{tag}]"
    return type(base).model_validate({**base.model_dump(), **upd})


def _one(base_name: str, ov: dict) -> tuple[dict, dict]:
    """Worker: one run's summary (or the error), with its overrides."""
    from tvsim.bus.topics import load_bus
    from tvsim.loaders import load_actuators, load_controller, load_engine, load_nozzle, load_scenario
    from tvsim.models.engine.cycle import CycleModel
    from tvsim.sim.runner import Rates, Runner

    try:
        sc = _scenario(load_scenario(base_name), ov)
        runner = Runner(CycleModel(*load_engine()), load_nozzle(), load_actuators(), load_controller(),
                        Rates.from_bus(load_bus()), sc, None)
        return ov, runner.run().summary
    except Exception as exc:  # noqa: BLE001 - one failed combination is a row with its reason, not a lost sweep
        return ov, {"error": f"{type(exc).__name__}: {exc}"}


def run_sweep(spec: SweepSpec, out: Path, jobs: int, progress=None) -> dict:
    """Run every combination on ``jobs`` worker processes; write summary.csv/.md and runs/*/summary.json."""
    from tvsim.jsonio import dumps

    runs = expand(spec)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    rows: list[tuple[int, dict, dict]] = []
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        futs = {pool.submit(_one, spec.scenario, ov): i for i, ov in enumerate(runs)}
        for fut in as_completed(futs):
            ov, summ = fut.result()
            rows.append((futs[fut], ov, summ))
            if progress is not None:
                progress(len(rows), len(runs))
    wall = time.perf_counter() - t0
    rows.sort(key=lambda r: r[0])
    keys = list(runs[0]) if runs else []
    for i, ov, summ in rows:
        d = out / "runs" / f"{i:03d}"
        d.mkdir(parents=True, exist_ok=True)
        (d / "summary.json").write_text(dumps({"overrides": ov, "summary": summ}))
    with (out / "summary.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["run", *keys, *spec.columns, "error"])
        for i, ov, summ in rows:
            w.writerow([i, *(ov.get(k) for k in keys), *(summ.get(c) for c in spec.columns), summ.get("error", "")])
    fmt = (lambda v: f"{v:.4g}" if isinstance(v, float) else ("-" if v is None else str(v)))
    lines = [f"# Sweep `{spec.name}`", "", spec.description, "",
             "| run | " + " | ".join(keys + spec.columns) + " |", "|" + "---|" * (1 + len(keys) + len(spec.columns))]
    for i, ov, summ in rows:
        cells = [fmt(ov.get(k)) for k in keys] + ([fmt(summ.get(c)) for c in spec.columns] if "error" not in summ
                                                   else [summ["error"]] + [""] * (len(spec.columns) - 1))
        lines.append(f"| {i} | " + " | ".join(cells) + " |")
    sim_s = sum(float(s.get("duration_s", 0.0)) for _, _, s in rows if "error" not in s)
    lines += ["", f"{len(rows)} runs, {jobs} workers, {wall:.1f} s wall, {sim_s / wall:.1f} scenario-seconds per wall second."]
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    result = {"runs": len(rows), "failed": sum(1 for _, _, s in rows if "error" in s), "wall_s": wall,
              "scenario_s_per_wall_s": sim_s / wall if wall > 0 else 0.0, "out": str(out)}
    (out / "sweep.json").write_text(json.dumps(result, indent=2))
    return result
