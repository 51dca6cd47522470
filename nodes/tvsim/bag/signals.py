"""A bag back into the runner's signals: one row per engine-state message.

Each row holds, for every data topic, its latest message stamped at or before the engine
state's stamp: the same rows :meth:`tvsim.sim.runner.Runner.run` records, so a lockstep bag
gives the in-process run's signals exactly and any bag gives the same figures (summary).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from tvsim.bag.reader import read_manifest, read_messages
from tvsim.bus.convert import from_msg, stamp_of
from tvsim.sim.runner import TOPIC_OF as _KEYS  # bus key -> topic, the runner's own table

__all__ = ["BagRun", "bag_signals", "bag_summary"]



@dataclass
class BagRun:
    """Signals rebuilt from a bag and what the manifest says of the run."""

    signals: dict[str, np.ndarray]
    manifest: dict
    t0_ns: int
    rows_skipped: int


def bag_signals(bag: Path) -> BagRun:
    """Rows at the engine rate, time from the first complete row [s]."""
    from tvsim.sim.runner import _Bus, record

    msgs = read_messages(bag, list(_KEYS.values()))
    series = {}
    for key, topic in _KEYS.items():
        got = sorted(((stamp_of(m), i, m) for i, (_, m) in enumerate(msgs.get(topic, []))), key=lambda x: (x[0], x[1]))
        if not got:
            raise ValueError(f"{bag}: no messages on {topic}: not a tvsim run bag, or cut before the run started")
        series[key] = got
    ptr = {k: -1 for k in _KEYS}
    log: dict[str, list] = {}
    t0, skipped = None, 0
    cache: dict[tuple[str, int], object] = {}
    for st, _, _ in series["engine"]:
        for k, s in series.items():
            while ptr[k] + 1 < len(s) and s[ptr[k] + 1][0] <= st:
                ptr[k] += 1
        if any(p < 0 for p in ptr.values()):
            skipped += 1
            continue
        objs = {}
        for k, p in ptr.items():
            if (k, p) not in cache:
                cache[(k, p)] = from_msg(series[k][p][2])
            objs[k] = cache[(k, p)]
        t0 = st if t0 is None else t0
        record(log, (st - t0) * 1e-9, _Bus(**objs))
    if t0 is None:
        raise ValueError(f"{bag}: no engine state after every other topic had started")
    return BagRun({k: np.array(v) for k, v in log.items()}, read_manifest(bag), t0, skipped)


def bag_summary(bag: Path) -> tuple[dict, BagRun]:
    """The runner's summary figures computed from a bag (scenario and controller from its manifest)."""
    from tvsim.bus.topics import load_bus
    from tvsim.loaders import load_actuators, load_nozzle
    from tvsim.sim.runner import Rates, summarise
    from tvsim.sim.scenario import Scenario

    run = bag_signals(bag)
    man = run.manifest
    if "scenario_file" not in man:
        raise ValueError(f"{bag}: no run manifest in the MCAP (not recorded by ./tvsim run)")
    sc = Scenario.model_validate(yaml.safe_load(man["scenario_file"]))
    t = run.signals["t_s"]
    dur = float(man["duration_s"]) if "duration_s" in man else float(t[-1] + (t[1] - t[0] if t.size > 1 else 0.0))
    sc = sc.model_copy(update={"duration_s": dur})
    summary = summarise(run.signals, sc, man.get("controller") or sc.controller, load_nozzle(), float("nan"),
                        load_actuators(), Rates.from_bus(load_bus()))
    summary.pop("wall_s", None)
    summary.pop("real_time_factor", None)
    summary["clock_mode"] = man.get("clock_mode", "")
    summary["config"] = sorted(json.loads(man["config"])) if "config" in man else []
    return summary, run
