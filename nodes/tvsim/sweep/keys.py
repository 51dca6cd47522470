"""What a run's result depends on, as one key: ``--resume`` reuses a summary only under the same key.

The key hashes the run's scenario (the base file with its overrides), the study and hardware
configuration, every file of ``config/`` (maps, rates and gains included) and the code revision:
the content of every Python source of the tvsim package (not a git commit, so that an
uncommitted edit counts and a worker without git can say which code it runs).
"""

from __future__ import annotations

import hashlib
import json
from functools import lru_cache
from pathlib import Path

__all__ = ["code_revision", "config_digest", "run_key"]


def _tree_digest(root: Path, patterns: tuple[str, ...]) -> str:
    h = hashlib.sha256()
    files = sorted({p for pat in patterns for p in root.rglob(pat) if p.is_file() and "__pycache__" not in p.parts})
    for p in files:
        h.update(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()[:16]


@lru_cache(maxsize=1)
def code_revision() -> str:
    """Digest of the tvsim package's Python sources (16 hex digits)."""
    return _tree_digest(Path(__file__).resolve().parents[1], ("*.py",))


@lru_cache(maxsize=1)
def config_digest() -> str:
    """Digest of every file under ``config/`` (16 hex digits)."""
    from tvsim.paths import config_dir

    return _tree_digest(config_dir(), ("*",))


def run_key(spec, ov: dict, base_scenario: dict) -> str:
    """The key of one run of ``spec`` with the overrides ``ov`` on the scenario ``base_scenario`` (its dump)."""
    doc = {"study": spec.study, "configuration": spec.configuration, "scenario": base_scenario, "overrides": ov,
           "config": config_digest(), "code": code_revision()}
    return hashlib.sha256(json.dumps(doc, sort_keys=True, default=str).encode()).hexdigest()[:24]
