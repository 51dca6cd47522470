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

__all__ = ["range_problem", "field_paths", "float_paths", "values_at", "MessageCheck"]


def _values(msg: Any, parts: tuple[str, ...]) -> list:
    objs: list[Any] = [msg]
    for part in parts:
        nxt: list[Any] = []
        for o in objs:
            v = getattr(o, part)
            if isinstance(v, (float, int)):
                nxt.append(v)
            elif not isinstance(v, (str, bytes)):
                nxt.extend(v)  # an array, or a sequence of nested messages
        objs = nxt
    return objs


def values_at(msg: Any, path: str) -> list[float]:
    """Every numeric value at ``path`` (dotted; arrays and sequences of nested messages expand)."""
    return [float(v) for v in _values(msg, tuple(path.split(".")))]


class MessageCheck:
    """The checks of one topic, prepared once (a consumer runs them on every sample it receives)."""

    def __init__(self, float_fields: Iterable[str], valid: Mapping[str, tuple[float, float]]) -> None:
        self.floats = [tuple(p.split(".")) for p in float_fields]
        self.valid = [(p, tuple(p.split(".")), lo, hi) for p, (lo, hi) in valid.items()]

    def nonfinite(self, msg: Any) -> str | None:
        """The first float field holding a NaN or an infinity, or None."""
        isfinite = math.isfinite
        for parts in self.floats:
            v = getattr(msg, parts[0]) if len(parts) == 1 else _values(msg, parts)
            if isinstance(v, float):
                if not isfinite(v):
                    return f"{parts[0]} = {v}"
                continue
            for x in v:  # small arrays: a Python loop is cheaper than numpy's call overhead
                if not isfinite(x):
                    return f"{'.'.join(parts)} = {x}"
        return None

    def out_of_range(self, msg: Any) -> str | None:
        """The first field outside its valid range, as ``field = value outside [lo, hi]``, or None."""
        for path, parts, lo, hi in self.valid:
            v = getattr(msg, parts[0]) if len(parts) == 1 else _values(msg, parts)
            for x in ((v,) if isinstance(v, float) else v):
                if not lo <= x <= hi:
                    return f"{path} = {x:.6g} outside [{lo:g}, {hi:g}]"
        return None


def range_problem(msg: Any, valid: Mapping[str, tuple[float, float]]) -> str | None:
    """The first field outside its range (or not finite), as ``field = value outside [lo, hi]``; None if all pass.

    The same check the consumers run (:class:`MessageCheck`), for a one-off message.
    """
    return MessageCheck((), valid).out_of_range(msg)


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

