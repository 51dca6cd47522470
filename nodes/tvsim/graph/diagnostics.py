"""A node's health as ROS diagnostics: one ``diagnostic_msgs/DiagnosticStatus`` per node on
``/diagnostics`` at 1 Hz (the bus table), as ``diagnostic_updater`` nodes publish, so
``rqt_runtime_monitor``, Foxglove's diagnostics panel or a diagnostic aggregator show the graph.

The level over the last period: ERROR if an input is or went into safe mode or a step met a
model domain error; WARN on overruns, rejected inputs or an input that is or went stale; OK
otherwise (so an episode shorter than the period still shows). The values
are the NodeHealth counters. No ROS here: :func:`assess` gives the level, the message and the
values; the node builds the message.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Counters", "Assessment", "assess", "OK", "WARN", "ERROR", "DIAGNOSTICS_PERIOD_S"]

OK, WARN, ERROR = 0, 1, 2  # DiagnosticStatus levels
DIAGNOSTICS_PERIOD_S = 1.0


@dataclass(frozen=True)
class Counters:
    """A node's counters at one instant."""

    steps: int
    overruns: int
    rejected_inputs: int
    domain_errors: int
    max_step_s: float
    safe: tuple[str, ...]  # inputs in safe mode
    stale: bool
    safe_entries: int = 0  # times an input went to safe mode
    stale_entries: int = 0  # times an input went stale


@dataclass(frozen=True)
class Assessment:
    """One DiagnosticStatus's level, message and key-value pairs."""

    level: int
    message: str
    values: tuple[tuple[str, str], ...]


def assess(now: Counters, before: Counters | None) -> Assessment:
    """The status of the period from ``before`` (None: the start) to ``now``.

    Parameters
    ----------
    now : Counters
        The counters now.
    before : Counters or None
        The counters at the last diagnostics message.

    Returns
    -------
    Assessment
    """
    b = before or Counters(0, 0, 0, 0, 0.0, (), False)
    new_over, new_rej, new_dom = now.overruns - b.overruns, now.rejected_inputs - b.rejected_inputs, now.domain_errors - b.domain_errors
    errors = ([f"safe mode on {', '.join(now.safe)}"] if now.safe else ["safe mode (recovered)"] if now.safe_entries > b.safe_entries
              else []) + ([f"{new_dom} steps outside the model's domain"] if new_dom else [])
    warnings = ([f"{new_over} overruns"] if new_over else []) + ([f"{new_rej - new_dom} inputs rejected"] if new_rej > new_dom else []) + (
        ["an input is stale"] if now.stale else ["an input was stale"] if now.stale_entries > b.stale_entries else [])
    level = ERROR if errors else WARN if warnings else OK
    message = "; ".join(errors + warnings) or "running"
    values = (("step_count", str(now.steps)), ("overruns", str(now.overruns)), ("rejected_inputs", str(now.rejected_inputs)),
              ("domain_errors", str(now.domain_errors)), ("max_step_s", f"{now.max_step_s:.6f}"),
              ("safe_inputs", ",".join(now.safe)), ("stale", str(now.stale).lower()))
    return Assessment(level, message, values)
