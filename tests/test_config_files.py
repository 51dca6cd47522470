"""Every YAML file under config/ has a schema and passes it; a bad key or value in any of them is
one line naming the file and the key (unknown keys, types and ranges)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from tvsim.configio import load_model
from tvsim.errors import ConfigError
from tvsim.paths import config_dir


def _loader(path: Path):
    """The schema of a config file, by where it lives."""
    from tvsim.bus.topics import load_bus
    from tvsim.graph.rehearsal_spec import load_rehearsal
    from tvsim.loaders import load_actuators, load_controller, load_engine, load_nozzle, load_scenario
    from tvsim.sweep import SweepSpec

    rel = path.relative_to(config_dir()).as_posix()
    by_folder = {"actuator": load_actuators, "controller": load_controller, "engine": load_engine, "nozzle": load_nozzle,
                 "scenarios": load_scenario, "sweeps": lambda p: load_model(p, SweepSpec)}
    by_name = {"bus.yaml": load_bus, "rehearsal.yaml": load_rehearsal}
    return by_name.get(rel) or by_folder.get(rel.split("/")[0])


FILES = sorted(config_dir().rglob("*.yaml"))


@pytest.mark.parametrize("path", FILES, ids=[p.relative_to(config_dir()).as_posix() for p in FILES])
def test_every_config_file_has_a_schema_and_passes_it(path):
    load = _loader(path)
    assert load is not None, f"{path}: no schema knows this file (add its loader here and in tvsim)"
    load(path)


@pytest.mark.parametrize("path", FILES, ids=[p.relative_to(config_dir()).as_posix() for p in FILES])
def test_an_unknown_key_in_any_config_file_is_named(path, tmp_path):
    data = yaml.safe_load(path.read_text())
    data["colour_of_the_flaps"] = "blue"
    bad = tmp_path / path.parent.name / path.name
    bad.parent.mkdir(parents=True)
    bad.write_text(yaml.safe_dump(data, sort_keys=False))
    if path.parent.name == "engine":  # its maps are found beside it
        for other in path.parent.iterdir():
            if other.is_dir():
                (bad.parent / other.name).symlink_to(other)
    with pytest.raises(ConfigError, match=rf"{re.escape(path.name)}: colour_of_the_flaps: .*(not permitted|Extra inputs)"):
        _loader(path)(bad)


@pytest.mark.parametrize("path", FILES, ids=[p.relative_to(config_dir()).as_posix() for p in FILES])
def test_a_wrong_type_in_any_config_file_is_named(path, tmp_path):
    data = yaml.safe_load(path.read_text())
    key = next(k for k, v in data.items() if isinstance(v, (int, float, str, dict, list)) and not isinstance(v, bool)
               and k != "version")
    data[key] = {"a": [1, 2]} if not isinstance(data[key], dict) else 42
    bad = tmp_path / path.parent.name / path.name
    bad.parent.mkdir(parents=True)
    bad.write_text(yaml.safe_dump(data, sort_keys=False))
    with pytest.raises(ConfigError, match=rf"{re.escape(path.name)}: {re.escape(key)}"):
        _loader(path)(bad)
