"""The property tests' one check of "no NaN out": every float in a wire object, tuple or number."""

from __future__ import annotations

import math
from dataclasses import fields, is_dataclass

import numpy as np


def all_finite(obj) -> bool:
    if isinstance(obj, (float, np.floating)):
        return math.isfinite(obj)
    if isinstance(obj, (tuple, list)):
        return all(all_finite(v) for v in obj)
    if is_dataclass(obj):
        return all(all_finite(getattr(obj, f.name)) for f in fields(obj))
    return True
