"""Real-time host settings of a node process: CPU affinity and SCHED_FIFO (docs/REALTIME.md).

From the node's entry in ``config/bus.yaml`` (``cpu_affinity``, ``sched_fifo_priority``; both off
by default), applied at start-up in the realtime clock only. ``TVSIM_SCHED_FIFO=PRIO`` and
``TVSIM_CPU_AFFINITY=0,1`` override them for every node (for measuring their effect). A setting
the host refuses (no CAP_SYS_NICE, a CPU that does not exist) is reported and the node runs on.
Linux only; no ROS import.
"""

from __future__ import annotations

import os

__all__ = ["apply_rt_settings"]


def _env_cpus() -> tuple[int, ...] | None:
    text = os.environ.get("TVSIM_CPU_AFFINITY", "").strip()
    return tuple(int(c) for c in text.split(",") if c.strip()) if text else None


def apply_rt_settings(spec) -> list[str]:
    """Apply the node's affinity and scheduling; one line per setting, applied or refused."""
    done = []
    cpus = _env_cpus() or spec.cpu_affinity
    prio = int(os.environ["TVSIM_SCHED_FIFO"]) if os.environ.get("TVSIM_SCHED_FIFO") else spec.sched_fifo_priority
    if cpus:
        try:
            os.sched_setaffinity(0, set(cpus))
            done.append(f"cpu affinity {sorted(cpus)}")
        except (OSError, ValueError) as exc:
            done.append(f"cpu affinity {sorted(cpus)} refused ({exc})")
    if prio:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(prio))
            done.append(f"SCHED_FIFO priority {prio}")
        except (OSError, ValueError, AttributeError) as exc:
            done.append(f"SCHED_FIFO priority {prio} refused ({exc})")
    return done
