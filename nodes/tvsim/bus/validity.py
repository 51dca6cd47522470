"""Range checks of received messages: the plausibility limits of ``valid:`` in ``config/bus.yaml``.

A FADEC validates every signal it reads (finite, inside a physically plausible range) before a
control law sees it; a sample that fails is rejected, counted and the last valid value held.
``valid`` maps a field path of the message (``a8_m2``, an array ``pt_pa`` (every element), a
field of nested messages ``channels.position_m``) to ``[low, high]`` in the field's unit.
No ROS import: the functions work on any object with those attributes.
"""

from __future__ import annotations

import math
from typing import Any, Iterable, Mapping

__all__ = ["range_problem", "field_paths", "float_paths", "nonfinite_field", "values_at"]


def values_at(msg: Any, path: str) -> list[float]:
    """Every numeric value at ``path`` (dotted; arrays and sequences of nested messages expand)."""
    objs: list[Any] = [msg]
    for part in path.split("."):
        nxt: list[Any] = []
        for o in objs:
            v = getattr(o, part)
            if isinstance(v, (str, bytes)):
                continue
            if isinstance(v, Iterable):
                nxt.extend(v)
            else:
                nxt.append(v)
        objs = nxt
    return [float(v) for v in objs]


def range_problem(msg: Any, valid: Mapping[str, tuple[float, float]]) -> str | None:
    """The first field outside its range (or not finite), as ``field = value outside [lo, hi] unit``; None if all pass."""
    for path, (lo, hi) in valid.items():
        for v in values_at(msg, path):
            if not math.isfinite(v) or v < lo or v > hi:
                return f"{path} = {v:.6g} outside [{lo:g}, {hi:g}]"
    return None


def field_paths(defs: Mapping[str, Any], type_name: str, prefix: str = "") -> dict[str, str]:
    """Every numeric field path of a message type (for checking ``valid:`` keys): path -> type string."""
    out: dict[str, str] = {}
    md = defs.get(type_name)
    if md is None:
        return out
    for f in md.fields:
        path = f"{prefix}{f.name}"
        if f.nested_type:
            out.update(field_paths(defs, f.nested_type, path + "."))
        elif f.is_primitive and not f.type_str.startswith(("string", "wstring")):
            out[path] = f.type_str
    return out


def float_paths(defs: Mapping[str, Any], type_name: str) -> list[str]:
    """The floating-point field paths of a message type (what must be finite)."""
    return [p for p, t in field_paths(defs, type_name).items() if t.startswith("float")]


def nonfinite_field(msg: Any, paths: Iterable[str]) -> str | None:
    """The first float field (of ``paths``) holding a NaN or an infinity; None if every one is finite."""
    for path in paths:
        for v in values_at(msg, path):
            if not math.isfinite(v):
                return f"{path} = {v}"
    return None
