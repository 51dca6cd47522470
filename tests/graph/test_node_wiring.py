"""Every node's inputs and outputs are the topics the bus table gives it (the table is the truth)."""

from __future__ import annotations

import importlib

import pytest

from tvsim.bus.topics import load_bus
from tvsim.graph.registry import NODE_MODULES

pytestmark = pytest.mark.ros


@pytest.mark.parametrize("name", sorted(NODE_MODULES))
def test_node_topics_match_the_table(name):
    mod = importlib.import_module(NODE_MODULES[name])
    cls = next(getattr(mod, a) for a in mod.__all__ if a.endswith("Node"))
    bus = load_bus()
    subs = {t.name for t in bus.subscribed_by(name)} - {"/clock", "/tvsim/tick"}
    pubs = {t.name for t in bus.published_by(name) if t.publisher == name}
    assert set(cls.inputs.values()) == subs
    assert set(cls.outputs.values()) == pubs
