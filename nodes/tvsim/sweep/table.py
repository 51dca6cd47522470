"""A sweep's results as files: ``summary.csv`` and ``summary.md`` (one row per run), ``runs/NNN/summary.json``,
``sweep.json``, and for a Monte Carlo study ``statistics.csv`` (per combination of the listed axes: mean,
standard deviation and percentiles of each column over the samples).

``summary.csv`` and the runs' files hold only what the runs computed, so the same sweep gives the same
bytes on any backend; the wall time and the backend are in ``summary.md`` and ``sweep.json``.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from tvsim.jsonio import dumps

__all__ = ["write_tables", "statistics", "PERCENTILES"]

PERCENTILES = (5, 50, 95)
TIMING = ("wall_s", "real_time_factor")  # how long a run took, not what it computed


def _computed(summ: dict) -> dict:
    return {k: v for k, v in summ.items() if k not in TIMING}


def _fmt(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else ("-" if v is None else str(v))


def statistics(rows: list[tuple[int, dict, dict]], columns: list[str], sampled: list[str]) -> list[dict]:
    """Per combination of the listed axes (not ``sampled``): n, mean, std and percentiles of each column over its samples."""
    groups: dict[str, list[dict]] = {}
    for _, ov, summ in rows:
        if "error" in summ:
            continue
        combo = {k: v for k, v in ov.items() if k != "sample" and k not in sampled}
        groups.setdefault(json.dumps(combo, sort_keys=True), []).append(summ)
    out = []
    for combo, summs in groups.items():
        row: dict = {**json.loads(combo), "n": len(summs)}
        for c in columns:
            x = np.array([float(s[c]) for s in summs if isinstance(s.get(c), (int, float))])
            if x.size == 0:
                continue
            row[f"{c}_mean"], row[f"{c}_std"] = float(np.mean(x)), float(np.std(x, ddof=1)) if x.size > 1 else 0.0
            for p, v in zip(PERCENTILES, np.percentile(x, PERCENTILES)):
                row[f"{c}_p{p}"] = float(v)
        out.append(row)
    return out


def write_tables(out: Path, spec, rows: list[tuple[int, dict, dict]], keys_of: dict[int, str],
                 wall_s: float, where: str, reused: set[int]) -> dict:
    """Write the files of the module docstring for ``rows`` (index, overrides, summary); return what ``sweep.json`` holds."""
    keys = list(dict.fromkeys(k for _, ov, _ in rows for k in ov))
    columns = spec.table_columns
    for i, ov, summ in rows:
        d = out / "runs" / f"{i:03d}"
        d.mkdir(parents=True, exist_ok=True)
        (d / "summary.json").write_text(dumps({"key": keys_of[i], "overrides": ov, "summary": _computed(summ)}))
    with (out / "summary.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["run", *keys, *columns, "error"])
        for i, ov, summ in rows:
            w.writerow([i, *(ov.get(k) for k in keys), *(summ.get(c) for c in columns), summ.get("error", "")])
    lines = [f"# Sweep `{spec.name}`", "", spec.description, "",
             "| run | " + " | ".join(keys + columns) + " |", "|" + "---|" * (1 + len(keys) + len(columns))]
    for i, ov, summ in rows:
        cells = [_fmt(ov.get(k)) for k in keys] + ([_fmt(summ.get(c)) for c in columns] if "error" not in summ
                                                    else [summ["error"]] + [""] * (len(columns) - 1))
        lines.append(f"| {i} | " + " | ".join(cells) + " |")
    sampled = spec.sampled_axes()
    stats = statistics(rows, columns, sampled) if sampled else []
    if stats:
        _write_statistics(out, lines, stats, columns)
    sim_s = sum(float(s.get("duration_s", 0.0)) for i, _, s in rows if "error" not in s and i not in reused)
    rate = f", {sim_s / wall_s:.1f} scenario-seconds per wall second" if sim_s > 0 and wall_s > 0 else ""
    lines += ["", f"{len(rows)} runs ({len(reused)} reused from an earlier run of this sweep) on {where}, {wall_s:.1f} s wall{rate}."]
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    result = {"runs": len(rows), "failed": sum(1 for _, _, s in rows if "error" in s), "reused": len(reused), "where": where,
              "wall_s": wall_s, "scenario_s_per_wall_s": sim_s / wall_s if wall_s > 0 else 0.0, "out": str(out),
              "rows": [{"overrides": ov, **{c: summ.get(c) for c in columns}, **({"error": summ["error"]} if "error" in summ else {})}
                       for _, ov, summ in rows]}
    if stats:
        result["statistics"] = stats
    (out / "sweep.json").write_text(json.dumps(result, indent=2))
    return result


def _write_statistics(out: Path, lines: list[str], stats: list[dict], columns: list[str]) -> None:
    heads = list(dict.fromkeys(k for r in stats for k in r))
    with (out / "statistics.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(heads)
        for r in stats:
            w.writerow([r.get(h) for h in heads])
    combo_keys = [h for h in heads if h != "n" and not any(h.startswith(f"{c}_") for c in columns)]
    lines += ["", "## Over the samples (statistics.csv)", "",
              "| " + " | ".join(combo_keys + ["n", "column", "mean", "std"] + [f"p{p}" for p in PERCENTILES]) + " |",
              "|" + "---|" * (len(combo_keys) + 4 + len(PERCENTILES))]
    for r in stats:
        for c in columns:
            if f"{c}_mean" in r:
                cells = [_fmt(r.get(k)) for k in combo_keys] + [str(r["n"]), c, _fmt(r[f"{c}_mean"]), _fmt(r[f"{c}_std"])]
                lines.append("| " + " | ".join(cells + [_fmt(r[f"{c}_p{p}"]) for p in PERCENTILES]) + " |")
