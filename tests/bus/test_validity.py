"""Range checks of received messages (config/bus.yaml valid:) and the rehearsal's field paths."""

from __future__ import annotations

import math
from types import SimpleNamespace as NS

import pytest

from tvsim.bus.topics import load_bus
from tvsim.bus.validity import range_problem, values_at
from tvsim.errors import ConfigError
from tvsim.graph.rehearsal_spec import get_path, load_rehearsal, set_path


def test_values_expand_arrays_and_nested_messages():
    msg = NS(a=1.0, pt=[1.0, 2.0], channels=[NS(x=0.1), NS(x=0.2)])
    assert values_at(msg, "pt") == [1.0, 2.0]
    assert values_at(msg, "channels.x") == [0.1, 0.2]
    valid = {"a": (0.0, 2.0), "channels.x": (-0.3, 0.3)}
    assert range_problem(msg, valid) is None
    msg.channels[1].x = 0.5
    assert range_problem(msg, valid) == "channels.x = 0.5 outside [-0.3, 0.3]"
    msg.channels[1].x = math.nan
    assert "nan outside" in range_problem(msg, valid)


def test_the_shipped_table_has_ranges_that_hold_at_every_trimmed_start():
    from tvsim.bus.convert import to_msg
    from tvsim.graph.rehearsal import _initial_messages

    bus = load_bus()
    for name, obj in _initial_messages(bus, "cruise_vector_20").items():
        assert range_problem(to_msg(obj, 0, 0), bus.topic(name).valid) is None, name


def test_a_range_on_a_field_the_message_lacks_is_named(tmp_path):
    from tvsim.paths import config_dir

    text = (config_dir() / "bus.yaml").read_text().replace("valid: {a8_m2: [0.05, 1.0], a9_m2", "valid: {a8_mm2: [0.05, 1.0], a9_m2", 1)
    bad = tmp_path / "bus.yaml"
    bad.write_text(text)
    with pytest.raises(ConfigError, match=r"valid\.a8_mm2: must be a numeric field of tvsim_msgs/msg/NozzleCommand"):
        load_bus(bad)
    bad.write_text((config_dir() / "bus.yaml").read_text().replace("mach: [0, 2.5]", "mach: [2.5, 0]", 1))
    with pytest.raises(ConfigError, match=r"mach: must be \[low, high\] with low < high"):
        load_bus(bad)


def test_rehearsal_paths_get_and_set_one_element():
    msg = NS(a=1.0, pt=[1.0, 2.0], channels=[NS(x=0.1), NS(x=0.2)])
    set_path(msg, "pt[1]", 5.0)
    set_path(msg, "channels[0].x", -0.1)
    assert get_path(msg, "pt[1]") == 5.0 and get_path(msg, "channels[0].x") == -0.1 and msg.pt[0] == 1.0
    cfg = load_rehearsal()
    assert set(cfg.stimuli) == {"controller", "nozzle_kinematics", "actuators", "load_estimator", "engine"}


def test_a_bad_rehearsal_file_is_named(tmp_path):
    from tvsim.paths import config_dir

    bad = tmp_path / "rehearsal.yaml"
    bad.write_text((config_dir() / "rehearsal.yaml").read_text().replace("field: pla_deg", "field: 'pla deg'"))
    with pytest.raises(ConfigError, match=r"rehearsal\.yaml: stimuli\.controller\.field: .*field path"):
        load_rehearsal(bad)
