"""DDS-Security (SROS2) for a rig: available only with a Fast DDS built with its security plugins.

The Fast DDS of the pip wheels is built without them (no ``DDS:Auth:PKI-DH`` in libfastrtps), so
``--secure`` is refused with one line here; on a ROS install whose Fast DDS has them, it sets the
rcl security variables for every process the run starts (docs/GRAPH.md, "DDS-Security on a rig").
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from tvsim.errors import BusError

__all__ = ["fastdds_library", "has_security_plugins", "enable_security", "AUTH_PLUGIN"]

AUTH_PLUGIN = b"DDS:Auth:PKI-DH"  # the class id of Fast DDS's authentication plugin, present only when built with it


def fastdds_library() -> Path | None:
    """The libfastrtps this interpreter's ROS loads (the venv's, else the first on LD_LIBRARY_PATH)."""
    dirs = [Path(sys.prefix) / "lib"] + [Path(d) for d in os.environ.get("LD_LIBRARY_PATH", "").split(":") if d]
    for d in dirs:
        libs = sorted(d.glob("libfastrtps.so*"), key=lambda p: len(p.name), reverse=True)
        if libs:
            return libs[0]
    return None


def has_security_plugins(lib: Path | None = None) -> bool:
    """Whether ``lib`` (default: :func:`fastdds_library`) holds the DDS-Security plugins."""
    lib = lib or fastdds_library()
    if lib is None:
        return False
    with lib.open("rb") as fh:
        tail = b""
        while chunk := fh.read(1 << 20):
            if AUTH_PLUGIN in tail + chunk:
                return True
            tail = chunk[-len(AUTH_PLUGIN):]
    return False


def enable_security(keystore: Path) -> None:
    """Set the rcl security variables (enforced, this keystore) for this process and those it starts.

    Raises
    ------
    BusError
        No DDS-Security plugins in this Fast DDS, or no keystore at ``keystore``.
    """
    lib = fastdds_library()
    if not has_security_plugins(lib):
        raise BusError(f"--secure: the Fast DDS here ({lib or 'libfastrtps not found'}) is built without the DDS-Security "
                       "plugins (no DDS:Auth:PKI-DH); run on a ROS install whose Fast DDS has them (docs/GRAPH.md, "
                       "'DDS-Security on a rig')")
    if not (keystore / "enclaves").is_dir():
        raise BusError(f"--secure {keystore}: not an SROS2 keystore (no enclaves/); make one with "
                       "ros2 security create_keystore, and an enclave per node (docs/GRAPH.md)")
    os.environ.update({"ROS_SECURITY_KEYSTORE": str(keystore.resolve()), "ROS_SECURITY_ENABLE": "true",
                       "ROS_SECURITY_STRATEGY": "Enforce"})
