"""./tvsim identify-laws: each deflection law against every section V trend (real processes, the real model)."""

from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_a_law_is_judged_on_every_trend_and_calibration_fits_only_the_flow_level(run_cli):
    plain = json.loads(run_cli("identify-laws", "--tilt", "0.4", "--json", check_rc=0).stdout)["laws"]
    cal = json.loads(run_cli("identify-laws", "--tilt", "0.4", "--calibrate", "--json", check_rc=0).stdout)["laws"]
    assert [(r["throat_tilt_per_deg"], r["a8"]) for r in plain] == [(0.4, "held"), (0.4, "trimmed (NL loop settled)")]
    for r in plain + cal:
        assert [t["name"] for t in r["trends"]][0].startswith("flow capacity") and len(r["trends"]) == 5
        assert r["reproduced"] == sum(t["reproduced"] for t in r["trends"])
    assert plain[0]["turning_discharge_k"] == 0.35  # the geometry file's
    flow = cal[0]["trends"][0]["value"]
    assert flow.startswith("-6.50 %"), flow  # fitted: the paper's -6.5 % on the mean
    assert cal[0]["turning_discharge_k"] != 0.35 and 0.0 <= cal[0]["turning_discharge_k"] <= 1.5


def test_the_committed_law_table_is_current(run_cli, tmp_path):
    out = tmp_path / "laws.md"
    run_cli("identify-laws", "--out", str(out), check_rc=0)
    want = (ROOT / "docs/nozzle-laws.md").read_text().split("\n", 4)[-1]  # after the title and the command line
    assert out.read_text().split("\n", 4)[-1] == want, "docs/nozzle-laws.md is stale: ./tvsim identify-laws --out docs/nozzle-laws.md"
