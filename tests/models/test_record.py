"""@record: a frozen dataclass whose one-step __init__ behaves as the stock one."""

from __future__ import annotations

import dataclasses
import pickle

import numpy as np
import pytest

from tvsim.models.record import record


@record
class Fast:
    a: float
    b: tuple = (1, 2)
    c: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(2))


@dataclasses.dataclass(frozen=True)
class Stock:
    a: float
    b: tuple = (1, 2)
    c: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(2))


def _same(x, y) -> bool:
    return x.a == y.a and x.b == y.b and np.array_equal(x.c, y.c)


@pytest.mark.parametrize("args, kwargs", [((1.0,), {}), ((1.0, (3,)), {}), ((), {"a": 2.0, "c": np.ones(2)}),
                                          ((5.0,), {"b": ()})])
def test_it_builds_what_the_stock_frozen_dataclass_builds(args, kwargs):
    assert _same(Fast(*args, **kwargs), Stock(*args, **kwargs))


def test_each_default_factory_call_gives_a_new_value():
    assert Fast(1.0).c is not Fast(1.0).c


def test_it_stays_a_frozen_dataclass():
    f = Fast(1.0)
    assert dataclasses.is_dataclass(f) and [x.name for x in dataclasses.fields(f)] == ["a", "b", "c"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        f.a = 2.0
    g = dataclasses.replace(f, a=3.0)
    assert g.a == 3.0 and g.b == f.b and g.c is f.c
    assert Fast(1.0, (2,), f.c) == Fast(1.0, (2,), f.c) and hash(Fast(1.0, (2,), None)) == hash(Fast(1.0, (2,), None))
    assert _same(pickle.loads(pickle.dumps(f)), f)
    assert repr(Fast(1.0, (), None)) == "Fast(a=1.0, b=(), c=None)"


@pytest.mark.parametrize("args, kwargs", [((), {}), ((1.0,), {"d": 1}), ((1.0, 2, 3, 4), {}), ((1.0,), {"a": 2.0})])
def test_wrong_arguments_raise_as_the_stock_one_does(args, kwargs):
    with pytest.raises(TypeError):
        Stock(*args, **kwargs)
    with pytest.raises(TypeError):
        Fast(*args, **kwargs)


def test_a_class_it_does_not_cover_keeps_the_stock_init():
    @record
    class Checked:
        a: float

        def __post_init__(self) -> None:
            if self.a < 0:
                raise ValueError("negative")

    with pytest.raises(ValueError):
        Checked(-1.0)
    assert Checked(1.0).a == 1.0
