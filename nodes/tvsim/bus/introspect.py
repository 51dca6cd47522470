"""Generic views of ROS messages: to plain Python values, and deterministic samples.

Works on any generated rclpy message class through ``get_fields_and_field_types()``; no
rosidl_runtime_py needed. Used by the bus self-test and by analysis tools.
"""

from __future__ import annotations

import array
import re
from typing import Any

import numpy as np

__all__ = ["to_plain", "sample_message"]

_SEQ = re.compile(r"^sequence<(?P<inner>[^,>]+)(, (?P<bound>\d+))?>$")
_FIXED = re.compile(r"^(?P<inner>[^\[]+)\[(?P<n>\d+)\]$")
_INT_BITS = {"int8": 7, "uint8": 8, "int16": 15, "uint16": 16, "int32": 31, "uint32": 32, "int64": 63, "uint64": 64}


def to_plain(msg: Any) -> Any:
    """A message as nested dicts, lists and scalars (arrays become lists)."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {name: to_plain(getattr(msg, name)) for name in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple, array.array, np.ndarray)):
        return [to_plain(v) for v in msg]
    if isinstance(msg, np.generic):
        return msg.item()
    return msg


def _import(type_str: str) -> Any:
    import importlib

    pkg, name = type_str.split("/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def _scalar(kind: str, k: int) -> Any:
    if kind in ("double", "float"):
        v = (k + 1) * 1.25 - 0.001 * k * k
        return float(np.float32(v)) if kind == "float" else v
    if kind == "boolean":
        return k % 2 == 1
    if kind in ("string", "wstring"):
        return f"s{k}-\u00b5"
    if kind in ("octet", "char", "byte"):
        return bytes([(k * 7 + 1) % 256]) if kind == "octet" else chr(65 + k % 26)
    if kind in _INT_BITS:
        return (k * 37 + 1) % (2 ** min(_INT_BITS[kind], 16))
    raise TypeError(f"no sample value for field kind {kind!r}")


def sample_message(cls: Any, seed: int = 0) -> Any:
    """A message of ``cls`` with every field set to a distinct, deterministic value.

    Parameters
    ----------
    cls : type
        A generated rclpy message class.
    seed : int
        Shifts every value, so two samples of one type differ.
    """
    msg = cls()
    for i, (name, kind) in enumerate(cls.get_fields_and_field_types().items()):
        k = seed * 101 + i
        setattr(msg, name, _value(kind, k))
    return msg


def _value(kind: str, k: int) -> Any:
    m = _SEQ.match(kind)
    if m:
        n = min(3, int(m.group("bound") or 3))
        return [_value(m.group("inner"), k + j) for j in range(n)]
    m = _FIXED.match(kind)
    if m:
        return [_value(m.group("inner"), k + j) for j in range(int(m.group("n")))]
    if "/" in kind:
        return sample_message(_import(kind), k)
    return _scalar(kind, k)
