"""``./tvsim sim`` (one scenario in process) and ``./tvsim paper`` (the paper's figures beside ours)."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Optional

import typer

from tvsim.jsonio import dumps
from tvsim.sim.assemble import build_runner
from tvsim.viz.fig17 import plot_fig17

__all__ = ["sim", "paper", "sweep"]


def _run(runner, quiet: bool):
    from rich.progress import Progress

    with Progress(transient=True, disable=quiet) as prog:
        task = prog.add_task(f"sim {runner.sc.name} ({runner.mode})", total=1.0)
        res = runner.run(lambda f: prog.update(task, completed=f))
    return res


def _write(res, out: Path, name: str) -> None:
    out.mkdir(parents=True, exist_ok=True)
    keys = list(res.signals)
    with (out / "signals.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(keys)
        cols = [res.signals[k] for k in keys]
        for i in range(cols[0].size):
            w.writerow([c[i] if isinstance(c[i], str) else f"{c[i]:.9g}" for c in cols])
    (out / "summary.json").write_text(dumps(res.summary))
    plot_fig17(res.signals, out / "fig17.png", name)


def sim(
    scenario: str = typer.Argument(..., help="Scenario name under config/scenarios/ or a path."),
    controller: Optional[str] = typer.Option(None, "--controller", help="baseline (the paper's PID) or compensated."),
    out: Optional[Path] = typer.Option(None, "--out", help="Folder for signals.csv, summary.json, fig17.png."),
    as_json: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
) -> None:
    """Run one scenario through the comprehensive model in one process (the reference).

    Examples: ./tvsim sim cruise_vector_20  |  ./tvsim sim cruise_vector_20 --controller compensated --out out/cvc
    """
    if controller not in (None, "baseline", "compensated"):
        raise typer.BadParameter("must be baseline or compensated", param_hint="--controller")
    runner = build_runner(scenario, controller)
    res = _run(runner, as_json)
    if out is not None:
        _write(res, out, f"{runner.sc.name}, {runner.mode}")
    if as_json:
        typer.echo(dumps(res.summary))
    else:
        for k, v in res.summary.items():
            typer.echo(f"{k:<28} {v:.6g}" if isinstance(v, float) else f"{k:<28} {v}")


def paper_config_block(name: str, default_signals: dict | None = None) -> dict:
    """Section V figure by figure (tvsim.sim.paper_figures) for the configuration ``name`` (``default``:
    the Fig 17 run ``default_signals`` when given, the paper_table's own)."""
    from tvsim.loaders import load_configuration
    from tvsim.sim.paper_figures import paper_config

    return paper_config(load_configuration(name), default_signals if name == "default" else None)


def paper_envelope(name: str, jobs: int, progress=None) -> dict:
    """The envelope of the three disturbance figures around the configuration ``name``
    (config/sweeps/paper_envelope.yaml, one parameter at a time)."""
    import tempfile

    from tvsim.configio import load_model
    from tvsim.loaders import named_path
    from tvsim.sim.envelope import envelope
    from tvsim.sim.paper_figures import PAPER_NUMBERS
    from tvsim.sweep import SweepSpec, run_sweep

    spec = load_model(named_path("sweeps", "paper_envelope"), SweepSpec).model_copy(update={"configuration": name})
    with tempfile.TemporaryDirectory(prefix="tvsim-envelope-") as tmp:
        res = run_sweep(spec, Path(tmp), jobs, progress)
    failed = [r for r in res["rows"] if "error" in r]
    if failed:
        raise typer.BadParameter(f"envelope: {len(failed)} run(s) failed, first: {failed[0]}", param_hint="--config")
    return envelope([(r["overrides"], r) for r in res["rows"]], PAPER_NUMBERS)


def identification_rows(name: str, progress=None) -> list[dict]:
    """The calibrated law x trend rows around the configuration's throat tilt (0.2 to 0.4)."""
    from tvsim.loaders import load_configuration
    from tvsim.models.engine.cycle import CycleModel
    from tvsim.sim.identification import identify

    conf = load_configuration(name)
    return identify(CycleModel(*conf.engine), conf.nozzle, (0.2, 0.3, 0.35, 0.4), progress, calibrate=True)


def paper(
    config: str = typer.Option("paper", "--config", help="Configuration: paper (config/paper/, the identified set) "
                               "or default."),
    with_envelope: bool = typer.Option(True, "--envelope/--no-envelope", help="Also sweep the unstated parameters "
                                       "(config/sweeps/paper_envelope.yaml; some 15 s on 2 cores)."),
    identify: bool = typer.Option(False, "--identify", help="Also run the deflection-law identification around the "
                                  "configuration's tilt (some minutes)."),
    jobs: int = typer.Option(2, "--jobs", min=1, max=64, help="Worker processes of the envelope."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
    out: Optional[Path] = typer.Option(None, "--out", help="Also write the tables as Markdown to this file."),
) -> None:
    """The paper's figures beside ours: the paper configuration, the defaults, the envelope.

    Examples: ./tvsim paper  |  ./tvsim paper --identify --out docs/PAPER_COMPARISON.md  |  ./tvsim paper --json
    --no-envelope  |  ./tvsim paper --config default
    """
    from rich.progress import Progress

    from tvsim.errors import ConfigError
    from tvsim.sim.paper_figures import envelope_markdown, markdown

    try:
        from tvsim.loaders import load_configuration

        load_configuration(config)
    except ConfigError as exc:
        raise typer.BadParameter(str(exc), param_hint="--config") from None
    from tvsim.sim.paper_figures import run_table

    table, results = run_table()
    default_block = paper_config_block("default", results["baseline"].signals)
    block = default_block if config == "default" else paper_config_block(config)
    if config != "default":
        block["default_config"] = {k: v for k, v in default_block.items() if k != "coupled_spectrum"}
    laws = None
    with Progress(transient=True, disable=as_json) as prog:
        if with_envelope:
            task = prog.add_task("envelope", total=None)
            block["envelope"] = paper_envelope(config, jobs, lambda d, n: prog.update(task, completed=d, total=n))
        if identify:
            task = prog.add_task("identification", total=8)
            laws = identification_rows(config, lambda: prog.advance(task))
    lines = ["| quantity | paper | baseline | compensated | definition |", "|---|---|---|---|---|"]

    def fmt(x) -> str:
        return x if isinstance(x, str) else f"{x:.3g}"

    for k, v in table.items():
        definition = v["definition"].replace("|", "\\|")
        lines.append(f"| `{k}` | {fmt(v['paper'])} | {fmt(v['baseline'])} | {fmt(v['compensated'])} | {definition} |")
    files = ", ".join(f"{k} {f}" for k, f in block["files"].items())
    md = (f"## Section V figure by figure: the `{config}` configuration\n\n{files}. Each figure as the paper defines "
          "it (tvsim/sim/paper_figures.py); spectrum figures are the mean over its five flight states; (**yes**): within "
          "+-30 % of the paper's number.\n\n" + markdown(block, default_block if config != "default" else None))
    if "envelope" in block:
        md += (f"\n## Envelope of the disturbance figures around `{config}`\n\nOne unstated parameter at a time over "
               "its range (config/sweeps/paper_envelope.yaml; ranges and reasons: tvsim/sim/envelope.py).\n\n"
               + envelope_markdown(block["envelope"]))
    if laws is not None:
        from tvsim.sim.identification import markdown as laws_markdown

        md += ("\n## Identification: deflection law x section V trend (turning loss calibrated to -6.5 %)\n\n"
               + laws_markdown(laws))
    md += "\n## Default configuration: baseline PID and deflection-compensated FADEC (Fig 17 run)\n\n" + "\n".join(lines) + "\n"
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        cmd = "./tvsim paper" + (f" --config {config}" if config != "paper" else "") + (" --identify" if identify else "")
        out.write_text(f"# The paper's figures beside tvsim's\n\nGenerated by `{cmd} --out {out}`; "
                       "docs/PAPER_COMPARISON_NOTES.md reads it.\n\n" + md)
    typer.echo(dumps({**table, "paper_config": block, **({"laws": laws} if laws else {})}) if as_json else md)


def identify_laws(
    tilt: list[float] = typer.Option([], "--tilt", min=-1.0, max=1.0, help="Throat tilt per degree of vector to try "
                                     "(repeatable; default -0.4 -0.2 0 0.2 0.4 0.6)."),
    calibrate: bool = typer.Option(False, "--calibrate", help="First fit each law's throat turning loss to the paper's "
                                   "mean flow capacity change (-6.5 % at 20 deg); the other trends are then predictions."),
    out: Optional[Path] = typer.Option(None, "--out", help="Also write the law x trend table as Markdown to this file."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """Each deflection law (throat tilt x A8 held or trimmed) against every section V trend at once.

    Examples: ./tvsim identify-laws  |  ./tvsim identify-laws --tilt -0.1 --tilt 0.1 --json  |  ./tvsim identify-laws --calibrate
    --out docs/nozzle-laws-calibrated.md
    """
    from rich.progress import Progress

    from tvsim.loaders import load_engine, load_nozzle
    from tvsim.models.engine.cycle import CycleModel
    from tvsim.sim.identification import TILTS, identify, markdown

    tilts = tuple(tilt) or TILTS
    with Progress(transient=True, disable=as_json) as prog:
        task = prog.add_task("deflection laws", total=2 * len(tilts))
        rows = identify(CycleModel(*load_engine()), load_nozzle(), tilts, lambda: prog.advance(task), calibrate)
    md = markdown(rows)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        cmd = "./tvsim identify-laws" + (" --calibrate" if calibrate else "") + "".join(f" --tilt {t:g}" for t in tilt)
        out.write_text(f"# Deflection laws against the section V trends\n\nGenerated by `{cmd} --out {out}` "
                       "(tvsim/sim/identification.py; docs/NOZZLE.md says what it shows).\n\n" + md)
    typer.echo(dumps({"laws": rows}) if as_json else md)


def sweep(
    spec: str = typer.Argument(..., help="Sweep name under config/sweeps/ or a path."),
    jobs: int = typer.Option(2, "--jobs", min=1, max=64, help="Local worker processes (without --scheduler)."),
    out: Optional[Path] = typer.Option(None, "--out", help="Output folder (default runs/sweep-NAME-DATE)."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", metavar="ADDRESS",
                                            help="A Dask distributed scheduler (tcp://HOST:PORT) whose workers run the sweep "
                                                 "(docs/SWEEPS.md); without it, the local process pool."),
    resume: bool = typer.Option(False, "--resume", help="Skip the runs whose summary is in --out under the same key "
                                                        "(scenario, configuration, config files, code)."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON."),
) -> None:
    """Run a matrix of scenarios (conditions x deflection angles x controller modes), or a Monte Carlo study, in parallel.

    The same sweep gives the same summary.csv on the local pool and on a Dask cluster. A run whose
    worker dies is reported and retried once.

    Examples: ./tvsim sweep control_comparison  |  ./tvsim sweep flight_envelope --jobs 2 --out out/env  |
    ./tvsim sweep paper_monte_carlo --scheduler tcp://10.0.0.5:8786 --out out/mc --resume
    """
    import time as _time

    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from tvsim.configio import load_model
    from tvsim.loaders import named_path
    from tvsim.paths import repo_root
    from tvsim.sweep import SweepSpec, expand, run_sweep

    sp = load_model(named_path("sweeps", spec), SweepSpec)
    if resume and out is None:
        raise typer.BadParameter("--resume needs --out: the folder of the earlier run", param_hint="--resume")
    dest = out or repo_root() / "runs" / f"sweep-{sp.name}-{_time.strftime('%Y%m%d-%H%M%S')}"
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
    with Progress(*columns, console=Console(stderr=True), disable=as_json) as prog:
        task = prog.add_task(f"sweep {sp.name}", total=len(expand(sp)))
        res = run_sweep(sp, dest, jobs, lambda done, total: prog.update(task, completed=done), scheduler=scheduler,
                        resume=resume, report=lambda line: prog.console.print(line, style="yellow", highlight=False))
    typer.echo(dumps(res) if as_json else (dest / "summary.md").read_text())
    if res["failed"]:
        raise typer.Exit(1)
