"""Frozen dataclasses that are quick to build, for the values made at every step.

``@record`` is ``@dataclass(frozen=True)`` (the same fields, equality, hash, repr, ``replace``,
``fields``, pickling; setting an attribute still raises ``FrozenInstanceError``) whose ``__init__``
fills the instance dictionary in one step. The stock frozen ``__init__`` sets each field through
``object.__setattr__``, a Python-level call per field: a 25-field message took 1.9 us to build
against 0.3 us, and the in-process runner builds some twenty such values per tick (the bus
messages, the model states and results), about a tenth of its time (docs/REALTIME.md).

A class with ``__post_init__``, ``init=False`` or keyword-only fields keeps the stock ``__init__``.
"""

from __future__ import annotations

import dataclasses
from typing import TypeVar

__all__ = ["record"]

T = TypeVar("T")


class _Factory:
    """The default of a parameter whose field has a ``default_factory``."""

    def __repr__(self) -> str:
        return "<factory>"


_FACTORY = _Factory()


def record(cls: type[T]) -> type[T]:
    """Make ``cls`` a frozen dataclass with a one-step ``__init__`` (module docstring).

    Parameters
    ----------
    cls : type
        The class body, as for ``@dataclass(frozen=True)``.

    Returns
    -------
    type
        The dataclass.
    """
    cls = dataclasses.dataclass(frozen=True)(cls)
    fields = dataclasses.fields(cls)
    if hasattr(cls, "__post_init__") or any(not f.init or f.kw_only for f in fields):
        return cls
    env: dict = {"_FACTORY": _FACTORY}
    params, items = [], []
    for f in fields:
        value = f.name
        if f.default is not dataclasses.MISSING:
            env[f"_default_{f.name}"] = f.default
            params.append(f"{f.name}=_default_{f.name}")
        elif f.default_factory is not dataclasses.MISSING:
            env[f"_factory_{f.name}"] = f.default_factory
            params.append(f"{f.name}=_FACTORY")
            value = f"_factory_{f.name}() if {f.name} is _FACTORY else {f.name}"
        else:
            params.append(f.name)
        items.append(f"{f.name!r}: {value}")
    exec(f"def __init__(self, {', '.join(params)}):\n    self.__dict__.update({{{', '.join(items)}}})\n", env)  # noqa: S102
    init = env["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    init.__module__ = cls.__module__
    init.__annotations__ = dict(cls.__init__.__annotations__)
    cls.__init__ = init
    return cls
