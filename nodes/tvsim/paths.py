"""Where the repository's folders are. The root comes from TVSIM_ROOT (set by ./tvsim)."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["repo_root", "config_dir", "msgs_dir", "docs_dir"]


def repo_root() -> Path:
    """Repository root: ``$TVSIM_ROOT`` if set, else two levels above this package."""
    env = os.environ.get("TVSIM_ROOT")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2]


def config_dir() -> Path:
    """The ``config/`` folder."""
    return repo_root() / "config"


def msgs_dir() -> Path:
    """The ROS 2 interface package ``msgs/`` (tvsim_msgs)."""
    return repo_root() / "msgs"


def docs_dir() -> Path:
    """The ``docs/`` folder."""
    return repo_root() / "docs"
