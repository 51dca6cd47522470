"""The Fast DDS profile every tvsim process loads: config/bus.yaml's ``dds:`` settings as XML.

rmw_fastrtps takes a participant's and each writer's defaults from the XML profile marked
``is_default_profile`` and lays the ROS QoS of each topic over them, so what the ROS QoS does
not carry (a reliable writer's heartbeat period) is set here. :func:`use_profile` writes the
profile once per content (a file named by its hash in the temp directory) and points
``FASTRTPS_DEFAULT_PROFILES_FILE`` at it, before any DDS participant exists; a profile the user
named in that variable is left as it is.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

__all__ = ["PROFILE_ENV", "profile_xml", "use_profile"]

PROFILE_ENV = "FASTRTPS_DEFAULT_PROFILES_FILE"


def _duration(ms: float) -> str:
    sec, nsec = divmod(int(round(ms * 1e6)), 1_000_000_000)
    return f"<sec>{sec}</sec><nanosec>{nsec}</nanosec>"


def profile_xml(dds) -> str:
    """The profile's XML text for a :class:`~tvsim.bus.topics.DdsSpec`."""
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<!-- Written by tvsim from config/bus.yaml (dds:); loaded through {PROFILE_ENV}. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="tvsim_default_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod>{_duration(dds.heartbeat_period_ms)}</heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
"""


def use_profile(bus=None) -> Path | None:
    """Point ``FASTRTPS_DEFAULT_PROFILES_FILE`` at tvsim's profile (written if missing); the path,
    or None when the variable already names the user's own."""
    if os.environ.get(PROFILE_ENV):
        return None
    if bus is None:
        from tvsim.bus.topics import load_bus

        bus = load_bus()
    text = profile_xml(bus.dds)
    path = Path(tempfile.gettempdir()) / f"tvsim-fastdds-{hashlib.sha256(text.encode()).hexdigest()[:16]}.xml"
    if not path.is_file() or path.read_text() != text:
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(text)
        os.replace(tmp, path)  # atomic: a process starting meanwhile reads the old file or the new
    os.environ[PROFILE_ENV] = str(path)
    return path
