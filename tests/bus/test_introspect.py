"""Samples and plain views of messages: distinct values, and a change is seen."""

from __future__ import annotations

import pytest

from tvsim.bus.introspect import sample_message, to_plain

pytestmark = pytest.mark.ros


def test_samples_are_deterministic_and_seed_dependent():
    from tvsim_msgs.msg import ActuatorState, EngineState

    a, b = sample_message(EngineState, 3), sample_message(EngineState, 3)
    assert to_plain(a) == to_plain(b)
    assert to_plain(sample_message(EngineState, 4)) != to_plain(a)
    st = to_plain(sample_message(ActuatorState, 1))
    assert len(st["channels"]) == 3 and st["channels"][0]["p_a_pa"] != st["channels"][1]["p_a_pa"]


def test_one_changed_field_is_seen():
    from rclpy.serialization import serialize_message
    from tvsim_msgs.msg import NozzleState

    a = sample_message(NozzleState, 2)
    b = sample_message(NozzleState, 2)
    b.c_a8e += 1e-12
    assert to_plain(a) != to_plain(b)
    assert serialize_message(a) != serialize_message(b)
