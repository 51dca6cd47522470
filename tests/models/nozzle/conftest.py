"""Shared fixtures of the nozzle tests: the default nozzle and engine, built once per module."""

from __future__ import annotations

import pytest

from tvsim.loaders import load_engine, load_nozzle
from tvsim.models.engine.cycle import CycleModel


@pytest.fixture(scope="module")
def nozzle():
    return load_nozzle()


@pytest.fixture(scope="module")
def engine():
    return CycleModel(*load_engine())
