"""The supervisor: launches the nodes and the recorder as processes, drives the clock, watches.

``run(...)`` returns (exit code, one-line reason). Lockstep: announce tick k on /tvsim/tick,
wait for every node's answer, advance. Realtime: announce the start, then watch for the
duration. Any child process exit, a node that stops answering, or SIGINT/SIGTERM ends the
run; everything started is stopped (SIGINT, then SIGKILL after a grace period) and the bag is
closed by the recorder on its SIGINT.
"""

from __future__ import annotations

import json
import os
import platform
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

__all__ = ["GRAPH_NODES", "RunResult", "run"]

GRAPH_NODES = ("flight_conditions", "controller", "nozzle_kinematics", "actuators", "load_estimator", "engine")
READY_TIMEOUT_S = 90.0
ANSWER_TIMEOUT_S = 20.0


@dataclass
class RunResult:
    """Outcome of a supervised run."""

    code: int
    reason: str
    bag: Path | None
    sim_s: float
    wall_s: float


def _pump(proc: subprocess.Popen, prefix: str, quiet: bool) -> None:
    for line in proc.stdout:
        if not quiet:
            sys.stderr.write(f"[{prefix}] {line}")


def _git_rev(root: Path) -> str:
    try:
        return subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=5).stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _manifest(scenario_path: Path, clock: str, controller: str | None) -> dict:
    from tvsim.paths import config_dir, repo_root

    cfg = {p.relative_to(config_dir()).as_posix(): p.read_text() for p in sorted(config_dir().glob("*/*.yaml"))
           if p.parent.name in ("engine", "nozzle", "actuator", "controller")}
    cfg["bus.yaml"] = (config_dir() / "bus.yaml").read_text()
    return {"scenario_file": scenario_path.read_text(), "config": json.dumps(cfg), "git_revision": _git_rev(repo_root()),
            "clock_mode": clock, "controller": controller or "", "host": platform.node(),
            "python": platform.python_version(), "started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


class _Stop(Exception):
    pass


def run(scenario: str, clock: str = "lockstep", record: Path | None = None, duration: float | None = None,
        controller: str | None = None, quiet: bool = False, progress=None) -> RunResult:
    """Run a scenario through the node graph."""
    import rclpy
    from rosgraph_msgs.msg import Clock
    from tvsim_msgs.msg import LockstepTick, NodeHealth

    from tvsim.bus.ros import message_class, qos_profile
    from tvsim.bus.topics import load_bus
    from tvsim.loaders import _named, load_scenario
    from tvsim.sim.runner import Rates

    sc = load_scenario(scenario)
    sc_path = _named("scenarios", scenario)
    bus = load_bus()
    rates = Rates.from_bus(bus)
    sim_s = duration or sc.duration_s
    n_ticks = int(round(sim_s / rates.base_s))
    procs: dict[str, subprocess.Popen] = {}
    stop_reason: list[str] = []

    def on_signal(signum, frame):  # noqa: ARG001
        stop_reason.append(f"stopped by {signal.Signals(signum).name}")

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    rclpy.init(args=["--ros-args", "--disable-external-lib-logs"], signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    node = rclpy.create_node("supervisor")
    t_wall0 = time.monotonic()
    code, reason = 0, "completed"
    try:
        base = [sys.executable, "-m", "tvsim"]
        ros = (["--scenario", scenario, "--clock", clock] + (["--controller", controller] if controller else [])
               + (["--recording"] if record is not None else []))
        launch = []
        if record is not None:
            import tempfile

            mf = Path(tempfile.mkdtemp(prefix="tvsim-run-")) / "manifest.json"
            mf.write_text(json.dumps(_manifest(sc_path, clock, controller)))
            launch.append(("recorder", base + ["record", "--out", str(record), "--clock", clock, "--manifest", str(mf)]))
        launch += [(n, base + ["node", n] + ros) for n in GRAPH_NODES]
        for name, cmd in launch:
            p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=os.environ.copy(),
                                 start_new_session=True)
            procs[name] = p
            threading.Thread(target=_pump, args=(p, name, quiet), daemon=True).start()
        tick_spec, done_spec = bus.topic("/tvsim/tick"), bus.topic("/tvsim/tick_done")
        tick_pub = node.create_publisher(LockstepTick, "/tvsim/tick", qos_profile(bus.qos_of(tick_spec)))
        clock_pub = node.create_publisher(Clock, "/clock", qos_profile(bus.qos_of(bus.topic("/clock"))))
        answers: dict[int, set] = {}
        health: dict[str, float] = {}
        node.create_subscription(LockstepTick, "/tvsim/tick_done",
                                 lambda m: answers.setdefault(int(m.tick), set()).add(m.node_name),
                                 qos_profile(bus.qos_of(done_spec)))
        states: dict[str, int] = {}

        def on_health(m) -> None:
            health[m.node_name] = time.monotonic()
            states[m.node_name] = m.state

        node.create_subscription(NodeHealth, "/tvsim/health", on_health, qos_profile(bus.qos_of(bus.topic("/tvsim/health"))))

        def check():
            if stop_reason:
                raise _Stop(stop_reason[0])
            for name, p in procs.items():
                rc = p.poll()
                if rc is not None:
                    raise _Stop(f"process {name} exited with code {rc}")

        # readiness: every node alive (health) and every data topic matched
        t_ready = time.monotonic()
        while True:
            rclpy.spin_once(node, timeout_sec=0.05)
            check()
            missing = [n for n in GRAPH_NODES if states.get(n) != NodeHealth.STATE_RUNNING]
            unmatched = [t.name for t in bus.topics if t.publisher in GRAPH_NODES and node.count_publishers(t.name) < 1]
            want_tick = len(GRAPH_NODES) + (1 if record is not None else 0)
            if not missing and not unmatched and tick_pub.get_subscription_count() >= want_tick:
                break
            if time.monotonic() - t_ready > READY_TIMEOUT_S:
                raise _Stop(f"not ready after {READY_TIMEOUT_S:g} s: nodes {missing or 'ok'}, topics {sorted(set(unmatched)) or 'ok'}")
        t_run0 = time.monotonic()
        if clock == "lockstep":
            for k in range(n_ticks):
                t_ns = int(round(k * rates.base_s * 1e9))
                tick = LockstepTick(tick=k)
                tick.header.stamp.sec, tick.header.stamp.nanosec = t_ns // 1_000_000_000, t_ns % 1_000_000_000
                tick_pub.publish(tick)
                cl = Clock()
                cl.clock = tick.header.stamp
                clock_pub.publish(cl)
                t_ask = time.monotonic()
                while len(answers.get(k, ())) < len(GRAPH_NODES):
                    rclpy.spin_once(node, timeout_sec=0.01)
                    check()
                    if time.monotonic() - t_ask > ANSWER_TIMEOUT_S:
                        late = sorted(set(GRAPH_NODES) - answers.get(k, set()))
                        raise _Stop(f"no answer to tick {k} from {', '.join(late)} within {ANSWER_TIMEOUT_S:g} s")
                answers.pop(k, None)
                if progress is not None and k % 100 == 0:
                    progress(k * rates.base_s, sim_s, time.monotonic() - t_run0)
        else:
            tick_pub.publish(LockstepTick(tick=0))
            hb_limit = 2 * 0.1 + 0.5
            while time.monotonic() - t_run0 < sim_s:
                rclpy.spin_once(node, timeout_sec=0.02)
                check()
                now = time.monotonic()
                if now - t_run0 > 2.0:
                    silent = [n for n in GRAPH_NODES if now - health.get(n, 0.0) > hb_limit]
                    if silent:
                        raise _Stop(f"no heartbeat from {', '.join(silent)} for {hb_limit:g} s")
                if progress is not None:
                    progress(now - t_run0, sim_s, now - t_run0)
    except _Stop as exc:
        code, reason = 1, str(exc)
    finally:
        try:
            node.get_logger()  # the node may still publish the stop
            tick_pub.publish(LockstepTick(tick=0, stop=True))  # noqa: F821 - defined once launched
        except (NameError, RuntimeError):
            pass
        _stop_all(procs, record is not None)
        node.destroy_node()
        rclpy.try_shutdown()
        for s, h in old.items():
            signal.signal(s, h)
    if code == 0 and stop_reason:
        code, reason = 130, stop_reason[0]
    return RunResult(code, reason, record, sim_s, time.monotonic() - t_wall0)


def _stop_all(procs: dict[str, subprocess.Popen], recording: bool, grace_s: float = 4.0) -> None:
    """Nodes first (stop tick, then SIGINT), the recorder last so it sees everything."""
    nodes = {n: p for n, p in procs.items() if n != "recorder"}
    deadline = time.monotonic() + 1.0
    while time.monotonic() < deadline and any(p.poll() is None for p in nodes.values()):
        time.sleep(0.02)
    for p in nodes.values():
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    _reap(nodes, grace_s)
    if recording and "recorder" in procs:
        time.sleep(0.3)
        rec = procs["recorder"]
        if rec.poll() is None:
            rec.send_signal(signal.SIGINT)
        _reap({"recorder": rec}, grace_s)


def _reap(procs: dict[str, subprocess.Popen], grace_s: float) -> None:
    deadline = time.monotonic() + grace_s
    for p in procs.values():
        try:
            p.wait(timeout=max(deadline - time.monotonic(), 0.05))
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout=5)
