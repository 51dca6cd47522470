"""rosbag2's ``metadata.yaml`` (version 9) of a one-file MCAP bag: what the recorder writes at its
start and refreshes as it goes, and what ``./tvsim reindex`` rebuilds from the file.

The layout is rosbag2_storage's (Jazzy): ``rosbag2_bagfile_information`` with the storage
identifier ``mcap``, the start time and duration in ns since the epoch, the message count, one
``topics_with_message_count`` entry per topic (name, type, ``cdr``, the offered QoS profiles as a
list and the RIHS01 ``type_description_hash``) and the one relative file.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, replace
from pathlib import Path

import yaml

__all__ = ["TopicRecord", "bag_info", "write_metadata", "write_metadata_text", "info_yaml", "MetadataText"]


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
    write_metadata_text(directory, info_yaml(info))


def write_metadata_text(directory: Path, text: str) -> None:
    """Write the text of metadata.yaml into ``directory`` atomically."""
    tmp = directory / ".metadata.yaml.tmp"
    tmp.write_text(text)
    os.replace(tmp, directory / "metadata.yaml")


class MetadataText:
    """metadata.yaml's text for a fixed list of topics, rendered in microseconds for the recorder's refresh.

    Dumping the mapping takes tens of milliseconds (the QoS profiles are most of it), and the
    recorder does it every second in its callbacks' thread: a stall each time. Only the times and
    counts change, so the YAML is dumped once with a placeholder number for each, and a render
    puts the values in. The same text as :func:`info_yaml` of :func:`bag_info`.
    """

    _BASE = 10 ** 30  # placeholders: numbers no bag holds

    def __init__(self, mcap_name: str, topics: list[TopicRecord]) -> None:
        b = self._BASE
        probe = [replace(t, count=b + 10 + i) for i, t in enumerate(topics)]
        text = info_yaml(bag_info(mcap_name, probe, b + 1, (b + 1) + (b + 2)))
        self._slot = {str(b + 1): "start", str(b + 2): "duration", str(sum(t.count for t in probe)): "total",
                      **{str(t.count): i for i, t in enumerate(probe)}}
        self._parts = re.split("(" + "|".join(sorted(self._slot, key=len, reverse=True)) + ")", text)

    def render(self, t0_ns: int | None, t1_ns: int, counts: list[int]) -> str:
        """The text for these times (as :func:`bag_info` takes them) and per-topic counts."""
        start = t0_ns if t0_ns is not None else 0
        values = {"start": start, "duration": max(t1_ns - start, 0) if t0_ns is not None else 0, "total": sum(counts)}
        return "".join(str(counts[slot] if isinstance(slot, int) else values[slot]) if (slot := self._slot.get(p)) is not None
                       else p for p in self._parts)
