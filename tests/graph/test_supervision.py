"""The supervisor's restart policy, ./tvsim graph on a live system, and ./tvsim demo."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from tvsim.bag.reader import iter_raw
from tvsim.bag.signals import bag_summary
from tvsim.bus.topics import load_bus
from tvsim.graph.recorder_node import header_stamp_ns

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.ros


def _start(args: list[str], env: dict) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "tvsim", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, cwd=ROOT, env=env)


def _node_process(sup: psutil.Process, name: str, timeout: float = 60.0) -> psutil.Process:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        for c in sup.children(recursive=True):
            cmd = c.cmdline()
            if "node" in cmd and name in cmd:
                return c
        time.sleep(0.2)
    raise AssertionError(f"no {name} process")


def _wait_messages(bag: Path, topic: str, n: int, timeout: float = 90.0) -> None:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if list(bag.glob("*.mcap")) and sum(1 for _ in iter_raw(bag, [topic])) >= n:
            return
        time.sleep(0.5)
    raise AssertionError("the run did not get going")


def _stamps(bag: Path, topic: str) -> list[int]:
    return [header_stamp_ns(d) for _, _, _, _, d in iter_raw(bag, [topic])]


def test_restart_policy_brings_a_killed_node_back(tmp_path, ros_env):
    bag = tmp_path / "restart"
    sup = _start(["run", "cruise_vector_20", "--clock", "realtime", "--duration", "20", "--record", str(bag),
                  "--restart", "load_estimator", "--quiet"], ros_env())
    victim = _node_process(psutil.Process(sup.pid), "load_estimator")
    _wait_messages(bag, "/nozzle/loads", 100)  # two seconds into the run
    victim.kill()
    out, err = sup.communicate(timeout=120)
    assert sup.returncode == 0, err[-2000:]
    assert "process load_estimator exited" in out and "restart 1/3" in out and "load_estimator rejoined" in out, out + err
    st = _stamps(bag, "/nozzle/loads")
    gaps = [(b - a) * 1e-9 for a, b in zip(st, st[1:])]
    assert max(gaps) > 1.0, (out, len(st), max(gaps))  # the gap while it was down (start-up takes seconds)
    after = [s for s in st if s > st[gaps.index(max(gaps))]]
    assert len(after) > 50  # and it published again at its rate after rejoining
    assert all(b > a for a, b in zip(st, st[1:]))


def test_abort_policy_is_the_default_and_restart_needs_a_known_node(run_cli, ros_env):
    bus = load_bus()
    assert all(bus.nodes[n].on_exit == "abort" for n in ("engine", "controller", "actuators"))
    proc = run_cli("run", "cruise_vector_20", "--restart", "nosuchnode", "--no-record", "--quiet", env=ros_env())
    assert proc.returncode == 2 and "unknown node(s) nosuchnode" in proc.stderr and "Traceback" not in proc.stderr


def test_graph_shows_the_live_nodes_topics_and_rates(ros_env):
    env = ros_env()
    sup = _start(["run", "cruise_vector_20", "--clock", "realtime", "--duration", "40", "--no-record", "--quiet"], env)
    try:
        deadline = time.monotonic() + 120
        g = None
        while time.monotonic() < deadline:
            proc = subprocess.run([sys.executable, "-m", "tvsim", "graph", "--json", "--window", "3"], capture_output=True,
                                  text=True, cwd=ROOT, env=env, timeout=60)
            g = json.loads(proc.stdout)
            if g["topics"].get("/engine/state", {}).get("count", 0) > 100 and len(g["nodes"]) >= 7:
                break
            time.sleep(1)
        assert g is not None
        names = {n.split("/")[-1] for n in g["nodes"]}
        assert {"engine", "controller", "nozzle_kinematics", "actuators", "load_estimator", "flight_conditions",
                "supervisor"} <= names
        eng = g["topics"]["/engine/state"]
        assert eng["publishers"] == ["engine"]
        assert set(eng["subscribers"]) >= {"controller", "load_estimator"}
        for topic in ("/engine/state", "/nozzle/actuator_state", "/nozzle/loads"):
            v = g["topics"][topic]
            assert v["rate_hz"] == pytest.approx(v["configured_hz"], rel=0.1), (topic, v)
    finally:
        sup.terminate()
        sup.communicate(timeout=30)
    empty = ros_env()
    proc = subprocess.run([sys.executable, "-m", "tvsim", "graph", "--window", "0.5"], capture_output=True, text=True,
                          cwd=ROOT, env=empty, timeout=60)
    assert proc.returncode == 1 and "no nodes on ROS domain" in proc.stdout


def test_demo_runs_records_and_summarises(tmp_path, run_cli, ros_env):
    bag = tmp_path / "demo"
    proc = run_cli("demo", "--duration", "6", "--record", str(bag), timeout=240, env=ros_env())
    assert proc.returncode == 0, proc.stderr[-2000:]
    for text in ("NL variation during deflection", "paper", "in-process", str(bag), "fig17.png"):
        assert text in proc.stdout
    summary = json.loads((bag / "summary.json").read_text())
    assert summary["clock"] == "realtime" and summary["sim_s"] == 6
    nl = next(r for r in summary["figures"] if r["key"] == "nl_variation_pct")
    assert 0.05 < nl["graph"] < 3.0 and nl["paper"] == 1.78
    assert (bag / "fig17.png").stat().st_size > 20_000
    assert (bag / "metadata.yaml").is_file()
    assert (bag / "run.rrd").stat().st_size > 10_000 and "rerun" in proc.stdout
    rep = json.loads(run_cli("analyze", str(bag), "--json", timeout=120).stdout)
    for name, t in rep["topics"].items():  # a realtime run: every data topic at its configured rate within 2 %
        if name.startswith(("/fcc", "/fadec", "/nozzle", "/engine")):
            assert t["rate_hz"] == pytest.approx(t["configured_hz"], rel=0.02), (name, t)
            assert t["gaps"] == 0 and t["stamps_monotonic"], name


def test_bag_summary_of_a_lockstep_run_equals_the_inprocess_summary(tmp_path, ros_env):
    from tvsim.sim_cli import build_runner

    bag = tmp_path / "ls"
    proc = subprocess.run([sys.executable, "-m", "tvsim", "run", "cruise_vector_20", "--duration", "1.2", "--record",
                           str(bag), "--quiet"], capture_output=True, text=True, cwd=ROOT, env=ros_env(), timeout=240)
    assert proc.returncode == 0, proc.stderr[-2000:]
    got, run = bag_summary(bag)
    runner = build_runner("cruise_vector_20", None)
    runner.sc = runner.sc.model_copy(update={"duration_s": 1.2})
    ref = runner.run()
    assert run.rows_skipped == 0
    assert run.signals["t_s"] == pytest.approx(ref.signals["t_s"], abs=1e-12)  # int ns stamps vs k * dt
    for key, sig in ref.signals.items():
        if key != "t_s":
            assert list(run.signals[key]) == list(sig), key
    for key, val in ref.summary.items():
        if key not in ("wall_s", "real_time_factor"):
            assert got[key] == val, key
