"""Two graphs in one ROS domain under /rig_a and /rig_b (issue 26, item 7): run side by side, each
complete (the supervisor checks each lockstep bag's counts: a tick or a sample of the other rig would
break them), each bag the same deterministic run, its namespace in the bag."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from tvsim.bag.reader import iter_raw, mcap_file

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.ros
RUN_TIMEOUT_S = 400.0


def test_two_namespaced_graphs_share_a_domain_apart(tmp_path, ros_env, run_cli):
    env = ros_env()
    bags = {ns: tmp_path / ns for ns in ("rig_a", "rig_b")}
    runs = {ns: subprocess.Popen([sys.executable, "-m", "tvsim", "run", "cruise_vector_20", "--duration", "1", "--namespace", ns,
                                  "--record", str(bag), "--quiet"], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, text=True) for ns, bag in bags.items()}
    outs = {ns: p.communicate(timeout=RUN_TIMEOUT_S)[0] for ns, p in runs.items()}
    for ns, p in runs.items():
        assert p.returncode == 0, f"{ns}: {outs[ns][-3000:]}"
    payload = {}
    for ns, bag in bags.items():
        per_topic: dict[str, list[bytes]] = {}
        for t, ty, _l, _p, d in iter_raw(bag):
            if ty.startswith("tvsim_msgs/msg/") and t.startswith(("/engine", "/nozzle", "/fadec")):
                per_topic.setdefault(t, []).append(d)
        payload[ns] = per_topic
    assert sum(map(len, payload["rig_a"].values())) > 500
    assert payload["rig_a"] == payload["rig_b"]  # the same run on every topic, nothing of the other's
    from mcap.reader import make_reader

    with open(mcap_file(bags["rig_a"]), "rb") as fh:
        clock = next(m for m in make_reader(fh).iter_metadata() if m.name == "tvsim_clock")
    assert clock.metadata["namespace"] == "rig_a"
    rep = run_cli("analyze", str(bags["rig_b"]), "--json", "--out", str(tmp_path / "a"), timeout=240)
    assert rep.returncode == 0 and '"nl_variation_pct"' in rep.stdout, rep.stderr[-2000:]  # analysed as any bag


def test_a_bad_namespace_is_named(run_cli):
    proc = run_cli("run", "cruise_vector_20", "--namespace", "9rig", "--no-record")
    assert proc.returncode == 2 and "--namespace" in proc.stderr and "Traceback" not in proc.stderr
