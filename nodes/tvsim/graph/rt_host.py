"""Real-time host settings of a node process: CPU affinity and SCHED_FIFO (docs/REALTIME.md).

From the process's entry in ``config/bus.yaml`` (``cpu_affinity``, ``nice``, ``sched_fifo_priority``),
applied at start-up in the realtime clock only. ``TVSIM_SCHED_FIFO=PRIO`` and
``TVSIM_CPU_AFFINITY=0,1`` override them for every node, ``TVSIM_NICE_<NAME>=N`` the nice value of
one process (e.g. ``TVSIM_NICE_RECORDER``), for measuring their effect. A setting
the host refuses (no CAP_SYS_NICE, a CPU that does not exist) is reported and the node runs on.
Linux only; no ROS import.
"""

from __future__ import annotations

import os

__all__ = ["apply_rt_settings"]


def _env_cpus() -> tuple[int, ...] | None:
    text = os.environ.get("TVSIM_CPU_AFFINITY", "").strip()
    return tuple(int(c) for c in text.split(",") if c.strip()) if text else None


def apply_rt_settings(spec, name: str = "") -> list[str]:
    """Apply the process's affinity, nice value and scheduling; one line per setting, applied or refused."""
    done = []
    cpus = _env_cpus() or spec.cpu_affinity
    prio = int(os.environ["TVSIM_SCHED_FIFO"]) if os.environ.get("TVSIM_SCHED_FIFO") else spec.sched_fifo_priority
    if cpus:
        try:
            os.sched_setaffinity(0, set(cpus))
            done.append(f"cpu affinity {sorted(cpus)}")
        except (OSError, ValueError) as exc:
            done.append(f"cpu affinity {sorted(cpus)} refused ({exc})")
    nice = int(os.environ[f"TVSIM_NICE_{name.upper()}"]) if name and os.environ.get(f"TVSIM_NICE_{name.upper()}") else spec.nice
    if nice is not None:
        try:
            os.setpriority(os.PRIO_PROCESS, 0, nice)
            done.append(f"nice {nice}")
        except (OSError, ValueError) as exc:
            done.append(f"nice {nice} refused ({exc})")
    if prio:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(prio))
            done.append(f"SCHED_FIFO priority {prio}")
        except (OSError, ValueError, AttributeError) as exc:
            done.append(f"SCHED_FIFO priority {prio} refused ({exc})")
    return done
