"""Node-graph commands: run (supervisor), node (one node), record, demo."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Optional

import typer

__all__ = ["run_cmd", "node_cmd", "record_cmd", "demo_cmd"]

NODE_MODULES = {
    "flight_conditions": "tvsim.graph.flight_conditions_node",
    "controller": "tvsim.graph.controller_node",
    "nozzle_kinematics": "tvsim.graph.nozzle_kinematics_node",
    "actuators": "tvsim.graph.actuators_node",
    "load_estimator": "tvsim.graph.load_estimator_node",
    "engine": "tvsim.graph.engine_node",
}


def _default_bag(scenario: str) -> Path:
    from tvsim.paths import repo_root

    return repo_root() / "bags" / f"{time.strftime('%Y%m%d-%H%M%S')}_{Path(scenario).stem}"


def run_cmd(
    scenario: str = typer.Argument(..., help="Scenario name under config/scenarios/ or a path."),
    clock: str = typer.Option("lockstep", "--clock", help="lockstep (deterministic, /tvsim/tick) or realtime (wall clock)."),
    record: Optional[Path] = typer.Option(None, "--record", help="Bag directory to write (default: a new dated one under bags/)."),
    no_record: bool = typer.Option(False, "--no-record", help="Run without the recorder."),
    duration: Optional[float] = typer.Option(None, "--duration", min=0.01, help="Simulated seconds (default: the scenario's)."),
    domain: Optional[int] = typer.Option(None, "--domain", min=0, max=232, help="ROS_DOMAIN_ID for this run."),
    controller: Optional[str] = typer.Option(None, "--controller", help="baseline or compensated (default: the scenario's)."),
    quiet: bool = typer.Option(False, "--quiet", help="Do not echo the nodes' output."),
) -> None:
    """Run a scenario through the node graph: six node processes, the recorder, the supervisor.

    Examples: ./tvsim run cruise_vector_20  |  ./tvsim run cruise_vector_20 --clock realtime --record bags/rt1  |  ./tvsim run pla_transient --no-record --duration 3
    """
    import os

    from tvsim.graph.supervisor import run

    if clock not in ("lockstep", "realtime"):
        raise typer.BadParameter("must be lockstep or realtime", param_hint="--clock")
    if controller not in (None, "baseline", "compensated"):
        raise typer.BadParameter("must be baseline or compensated", param_hint="--controller")
    if domain is not None:
        os.environ["ROS_DOMAIN_ID"] = str(domain)
    bag = None if no_record else (record or _default_bag(scenario))

    def progress(t, total, wall):
        rtf = t / wall if wall > 0 else 0.0
        sys.stderr.write(f"\r[supervisor] sim {t:6.2f} / {total:g} s  RTF {rtf:5.2f}  ")
        sys.stderr.flush()

    res = run(scenario, clock, bag, duration, controller, quiet, progress if not quiet else None)
    sys.stderr.write("\n")
    if res.code != 0:
        typer.echo(f"tvsim run: {res.reason}", err=True)
        raise typer.Exit(res.code)
    typer.echo(f"run complete: {res.sim_s:g} s simulated in {res.wall_s:.1f} s" + (f", bag {res.bag}" if res.bag else ""))


def node_cmd(
    name: str = typer.Argument(..., help="Node: " + ", ".join(NODE_MODULES)),
    scenario: str = typer.Option("cruise_vector_20", "--scenario", help="Scenario name or path."),
    clock: str = typer.Option("lockstep", "--clock", help="lockstep or realtime."),
    controller: Optional[str] = typer.Option(None, "--controller", help="baseline or compensated."),
    recording: bool = typer.Option(False, "--recording", help="A recorder runs: wait for it to subscribe too."),
) -> None:
    """Run one node of the graph (normally started by ./tvsim run).

    Example: ./tvsim node engine --scenario cruise_vector_20 --clock realtime
    """
    import importlib

    if name not in NODE_MODULES:
        raise typer.BadParameter(f"must be one of {', '.join(NODE_MODULES)}", param_hint="NAME")
    args = ["tvsim", "--ros-args", "-p", f"scenario:={scenario}", "-p", f"clock:={clock}",
            "-p", f"recording:={'true' if recording else 'false'}"]
    if controller:
        args += ["-p", f"controller:={controller}"]
    raise typer.Exit(importlib.import_module(NODE_MODULES[name]).main(args))


def record_cmd(
    out: Path = typer.Option(..., "--out", help="Bag directory to create."),
    clock: str = typer.Option("lockstep", "--clock", help="lockstep (log time = header stamp) or realtime (receive time)."),
    manifest: Optional[Path] = typer.Option(None, "--manifest", help="JSON file with the run manifest to store in the MCAP."),
) -> None:
    """Record every topic of the bus table to a rosbag2 MCAP bag until Ctrl-C.

    Example: ./tvsim record --out bags/manual --clock realtime
    """
    from tvsim.graph.recorder_node import main

    args = ["tvsim", "--ros-args", "-p", f"out:={out}", "-p", f"clock:={clock}"]
    if manifest is not None:
        args += ["-p", f"manifest:={manifest}"]
    raise typer.Exit(main(args))
