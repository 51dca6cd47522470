"""``./tvsim reindex BAG``, as ``ros2 bag reindex``: rebuild metadata.yaml from the .mcap, and the
MCAP summary (index, statistics, footer) where it is missing, e.g. after the recorder was killed.

A file with a summary is only read. A cut file is read record by record up to its last whole
record and written again, record for record, into a complete file beside it, which then replaces
it (the cut original is kept as ``*.mcap.cut``). Memory stays flat in the bag's size: messages
stream through.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Metadata, Schema
from mcap.writer import CompressionType, Writer

from tvsim.bag.metadata import TopicRecord, bag_info, info_yaml, write_metadata
from tvsim.bag.reader import mcap_file, records
from tvsim.errors import BadBag

__all__ = ["ReindexReport", "reindex"]


@dataclass
class ReindexReport:
    """What ``reindex`` found and did."""

    mcap: Path
    messages: int
    topics: int
    rebuilt_summary: bool  # the file was cut: a complete copy replaced it (the original kept as *.cut)


def _has_summary(path: Path) -> bool:
    with open(path, "rb") as fh:
        try:
            return make_reader(fh).get_summary() is not None
        except (McapError, ValueError, EOFError, OSError, KeyError, IndexError, AssertionError):
            return False


def _topics_of(channels: dict[int, Channel], schemas: dict[int, Schema], counts: dict[int, int]) -> list[TopicRecord]:
    out = []
    for cid, ch in sorted(channels.items()):
        qos = yaml.safe_load(ch.metadata.get("offered_qos_profiles", "") or "[]") or []
        schema = schemas.get(ch.schema_id)
        out.append(TopicRecord(ch.topic, schema.name if schema else "", qos, ch.metadata.get("topic_type_hash", ""),
                               counts.get(cid, 0)))
    return out


def _summarised(path: Path) -> ReindexReport:
    """metadata.yaml from a complete file's summary."""
    with open(path, "rb") as fh:
        summary = make_reader(fh).get_summary()
    stats = summary.statistics
    counts = dict(stats.channel_message_counts) if stats else {}
    topics = _topics_of(summary.channels, summary.schemas, counts)
    t0 = stats.message_start_time if stats and stats.message_count else None
    write_metadata(path.parent, bag_info(path.name, topics, t0, stats.message_end_time if stats else 0))
    return ReindexReport(path, sum(counts.values()), len(topics), False)


def _rewrite(path: Path) -> ReindexReport:
    """A complete copy of a cut file, record for record; it replaces the original (kept as *.cut)."""
    tmp = path.with_suffix(".mcap.tmp")
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    new_id: dict[tuple[str, int], int] = {}  # ("schema" | "channel", id in the cut file) -> id in the copy
    counts: dict[int, int] = {}
    t0, t1 = None, 0
    with open(tmp, "wb") as out:
        w = Writer(out, compression=CompressionType.ZSTD)
        w.start(profile="ros2", library="tvsim-reindex")
        for rec in records(path):
            if isinstance(rec, Schema) and rec.id not in schemas:
                schemas[rec.id] = rec
                new_id["schema", rec.id] = w.register_schema(name=rec.name, encoding=rec.encoding, data=rec.data)
            elif isinstance(rec, Channel) and rec.id not in channels and ("schema", rec.schema_id) in new_id:
                channels[rec.id] = rec
                new_id["channel", rec.id] = w.register_channel(topic=rec.topic, message_encoding=rec.message_encoding,
                                                               schema_id=new_id["schema", rec.schema_id],
                                                               metadata=dict(rec.metadata))
            elif isinstance(rec, Message) and rec.channel_id in channels:
                w.add_message(channel_id=new_id["channel", rec.channel_id], log_time=rec.log_time, data=rec.data,
                              publish_time=rec.publish_time, sequence=rec.sequence)
                counts[rec.channel_id] = counts.get(rec.channel_id, 0) + 1
                t0 = rec.log_time if t0 is None else min(t0, rec.log_time)
                t1 = max(t1, rec.log_time)
            elif isinstance(rec, Metadata) and rec.name != "rosbag2":
                w.add_metadata(rec.name, dict(rec.metadata))
        topics = _topics_of(channels, schemas, counts)
        info = bag_info(path.name, topics, t0, t1)
        w.add_metadata("rosbag2", {"serialized_metadata": info_yaml(info)})
        w.finish()
    os.replace(path, path.with_suffix(".mcap.cut"))
    os.replace(tmp, path)
    write_metadata(path.parent, info)
    return ReindexReport(path, sum(counts.values()), len(topics), True)


def reindex(bag: Path) -> ReindexReport:
    """Rebuild ``bag``'s metadata.yaml (and its MCAP summary if the file was cut).

    Parameters
    ----------
    bag : Path
        The bag directory (or its .mcap file).

    Returns
    -------
    ReindexReport
    """
    try:
        path = mcap_file(Path(bag))
    except FileNotFoundError as exc:
        raise BadBag(str(exc)) from None
    with open(path, "rb") as fh:
        if fh.read(8) != b"\x89MCAP0\r\n":
            raise BadBag(f"{path}: not an MCAP file (no magic)")
    return _summarised(path) if _has_summary(path) else _rewrite(path)
