"""Reading tvsim bags back: raw records (no ROS) and, with rclpy, exact message objects."""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

from mcap.reader import make_reader
from mcap.stream_reader import StreamReader

__all__ = ["mcap_file", "records", "iter_raw", "read_messages", "read_manifest", "topic_counts"]


def mcap_file(bag: Path) -> Path:
    """The .mcap of a bag directory (or the file itself)."""
    bag = Path(bag)
    if bag.is_file():
        return bag
    files = sorted(bag.glob("*.mcap"))
    if not files:
        raise FileNotFoundError(f"{bag}: no .mcap file in the bag directory")
    return files[0]


def records(bag: Path) -> Iterator:
    """The MCAP records of a bag in file order (chunks opened), up to its last whole one: a cut file's
    truncated tail ends them."""
    with open(mcap_file(bag), "rb") as fh:
        try:
            yield from StreamReader(fh, skip_magic=False).records
        except Exception:  # noqa: BLE001 - whatever the reader raises on a truncated record ends the readable part
            return


def iter_raw(bag: Path, topics: list[str] | None = None, start_ns: int | None = None,
             end_ns: int | None = None) -> Iterator[tuple[str, str, int, int, bytes]]:
    """(topic, type, log_time_ns, publish_time_ns, cdr bytes) in log-time order, of ``topics`` (None: all)
    with log times in [``start_ns``, ``end_ns``] (None: open).

    A complete file is read through its chunk index; one without a summary (writer killed) record by record.
    """
    path = mcap_file(bag)
    with open(path, "rb") as fh:
        try:
            reader = make_reader(fh)
            for schema, channel, message in reader.iter_messages(topics=topics, start_time=start_ns,
                                                                 end_time=None if end_ns is None else end_ns + 1,
                                                                 log_time_order=True):
                yield channel.topic, schema.name, message.log_time, message.publish_time, message.data
            return
        except Exception:  # noqa: BLE001 - an unfinished file has no summary/footer: stream it
            pass
    from mcap.records import Channel, Message, Schema

    schemas, channels = {}, {}
    for rec in records(path):
        if isinstance(rec, Schema):
            schemas[rec.id] = rec
        elif isinstance(rec, Channel):
            channels[rec.id] = rec
        elif isinstance(rec, Message) and (start_ns is None or rec.log_time >= start_ns) and (end_ns is None or rec.log_time <= end_ns):
            ch = channels[rec.channel_id]
            if topics is None or ch.topic in topics:
                yield ch.topic, schemas[ch.schema_id].name, rec.log_time, rec.publish_time, rec.data


def topic_counts(bag: Path) -> dict[str, int]:
    """Messages per topic: from the file's statistics record, or counted where it has none (cut)."""
    with open(mcap_file(bag), "rb") as fh:
        try:
            summary = make_reader(fh).get_summary()
        except Exception:  # noqa: BLE001 - an unfinished file has no summary: count below
            summary = None
    if summary is not None and summary.statistics is not None:
        counts = {summary.channels[cid].topic: 0 for cid in summary.channels}
        for cid, n in summary.statistics.channel_message_counts.items():
            counts[summary.channels[cid].topic] = n
        return counts
    counts: dict[str, int] = {}
    for topic, *_ in iter_raw(bag):
        counts[topic] = counts.get(topic, 0) + 1
    return counts


def read_messages(bag: Path, topics: list[str] | None = None):
    """{topic: [(log_time_ns, message), ...]} decoded with rclpy (exact values)."""
    from rclpy.serialization import deserialize_message

    from tvsim.bus.ros import message_class

    out: dict[str, list] = {}
    for topic, typ, log_t, _pub_t, data in iter_raw(bag, topics):
        out.setdefault(topic, []).append((log_t, deserialize_message(data, message_class(typ))))
    return out


def read_manifest(bag: Path) -> dict:
    """The run manifest (``tvsim_manifest`` metadata record) or {} when the bag has none."""
    from mcap.records import Metadata

    for rec in records(bag):  # a cut file: whatever was read before the cut
        if isinstance(rec, Metadata) and rec.name == "tvsim_manifest":
            return dict(rec.metadata)
    return {}
