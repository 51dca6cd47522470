"""./tvsim sweep: a matrix of in-process runs in worker processes, one table."""

from __future__ import annotations

import csv
import json

from tvsim.configio import load_model
from tvsim.loaders import _named
from tvsim.sweep import SweepSpec, expand


def test_the_shipped_sweeps_load_and_expand():
    cc = load_model(_named("sweeps", "control_comparison"), SweepSpec)
    assert len(expand(cc)) == 8 and {"controller", "vector_peak_deg"} == set(expand(cc)[0])
    assert len(expand(load_model(_named("sweeps", "flight_envelope"), SweepSpec))) == 8


def test_a_small_sweep_runs_in_parallel_and_writes_one_table(tmp_path, run_cli):
    spec = tmp_path / "tiny.yaml"
    spec.write_text("name: tiny\nscenario: cruise_vector_20\nmatrix:\n  controller: [baseline, compensated]\n"
                    "  duration_s: [1.5]\n  vector_peak_deg: [20.0]\n")
    out = tmp_path / "out"
    proc = run_cli("sweep", str(spec), "--jobs", "2", "--out", str(out), "--json", timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    res = json.loads(proc.stdout)
    assert res["runs"] == 2 and res["failed"] == 0 and res["scenario_s_per_wall_s"] > 0
    rows = list(csv.DictReader((out / "summary.csv").open()))
    by = {r["controller"]: float(r["nl_variation_pct"]) for r in rows}
    assert by["compensated"] < by["baseline"]  # the compensated FADEC holds NL better under deflection
    assert (out / "runs" / "000" / "summary.json").is_file() and "| run |" in (out / "summary.md").read_text()


def test_a_bad_sweep_file_is_a_one_line_error(tmp_path, run_cli):
    spec = tmp_path / "bad.yaml"
    spec.write_text("name: bad\nscenario: cruise_vector_20\nmatrix:\n  controller: [turbo]\n")
    proc = run_cli("sweep", str(spec))
    assert proc.returncode == 2 and "matrix.controller" in proc.stderr and "Traceback" not in proc.stderr
