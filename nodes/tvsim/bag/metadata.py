"""rosbag2's ``metadata.yaml`` (version 9) of a one-file MCAP bag: what the recorder writes at its
start and refreshes as it goes, and what ``./tvsim reindex`` rebuilds from the file.

The layout is rosbag2_storage's (Jazzy): ``rosbag2_bagfile_information`` with the storage
identifier ``mcap``, the start time and duration in ns since the epoch, the message count, one
``topics_with_message_count`` entry per topic (name, type, ``cdr``, the offered QoS profiles as a
list and the RIHS01 ``type_description_hash``) and the one relative file.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import yaml

__all__ = ["TopicRecord", "bag_info", "write_metadata", "info_yaml"]


@dataclass
class TopicRecord:
    """One topic of the bag, as metadata.yaml lists it."""

    name: str
    type: str
    qos: list[dict]
    type_hash: str
    count: int = 0


def bag_info(mcap_name: str, topics: list[TopicRecord], t0_ns: int | None, t1_ns: int) -> dict:
    """The ``rosbag2_bagfile_information`` mapping (``t0_ns`` None: no message yet)."""
    start = t0_ns if t0_ns is not None else 0
    duration = max(t1_ns - start, 0) if t0_ns is not None else 0
    total = sum(t.count for t in topics)
    return {
        "version": 9, "storage_identifier": "mcap", "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start}, "message_count": total,
        "topics_with_message_count": [
            {"topic_metadata": {"name": t.name, "type": t.type, "serialization_format": "cdr",
                                "offered_qos_profiles": t.qos, "type_description_hash": t.type_hash},
             "message_count": t.count} for t in topics],
        "compression_format": "", "compression_mode": "", "relative_file_paths": [mcap_name],
        "files": [{"path": mcap_name, "starting_time": {"nanoseconds_since_epoch": start},
                   "duration": {"nanoseconds": duration}, "message_count": total}],
        "custom_data": {}, "ros_distro": "jazzy",
    }


def info_yaml(info: dict) -> str:
    """The text of metadata.yaml for ``info``."""
    return yaml.safe_dump({"rosbag2_bagfile_information": info}, sort_keys=False)


def write_metadata(directory: Path, info: dict) -> None:
    """Write ``directory/metadata.yaml`` atomically (a reader never sees half a file)."""
    tmp = directory / ".metadata.yaml.tmp"
    tmp.write_text(info_yaml(info))
    os.replace(tmp, directory / "metadata.yaml")
