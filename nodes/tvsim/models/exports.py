"""Lazy package exports: a subpackage of models/ names its public API in its ``__init__`` without importing
every module (and compiling its kernels) when the package itself is imported (PEP 562)."""

from __future__ import annotations

import importlib
from typing import Callable

__all__ = ["lazy_exports"]


def lazy_exports(package: str, by_module: dict[str, tuple[str, ...]]) -> tuple[list[str], Callable[[str], object],
                                                                            Callable[[], list[str]]]:
    """(``__all__``, ``__getattr__``, ``__dir__``) of ``package``: each name of ``by_module[MODULE]`` is imported
    from ``package.MODULE`` on its first use.

    Parameters
    ----------
    package : str
        The package's dotted name.
    by_module : dict[str, tuple[str, ...]]
        Module (relative to the package) -> the names it exports.

    Returns
    -------
    tuple
        The package's ``__all__``, ``__getattr__`` and ``__dir__``.
    """
    table = {name: module for module, names in by_module.items() for name in names}

    def getattr_(name: str):
        module = table.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(f"{package}.{module}"), name)

    def dir_() -> list[str]:
        return sorted(table)

    return list(table), getattr_, dir_
