"""A rosbag2 bag directory: ``metadata.yaml`` (version 9) and one chunked, indexed ``.mcap``.

MCAP conventions of rosbag2_storage_mcap (Jazzy): profile ``ros2``; one schema per type,
encoding ``ros2msg`` with the full dependency text; one channel per topic with message
encoding ``cdr`` and metadata ``offered_qos_profiles`` (a YAML string) and ``topic_type_hash``
(RIHS01); log and publish times in int ns since the epoch.

Order: messages pass a short reorder buffer (``reorder_window_ns`` of publish time), so each
topic's publish times rise within the file; a message later than the window is logged with the
last time of its topic (counted in ``clamped``), so its log times rise too. Crash safety: small
zstd chunks, and metadata.yaml written at the start and refreshed every ``refresh_s`` with the
counts so far (the file flushed with it), so a killed recorder loses at most the last chunk
and a second, and leaves a folder rosbag2 tools recognise; ``./tvsim reindex`` completes the
file and makes the counts exact. ``finish()`` writes the summary and the final metadata.yaml; it is idempotent.
"""

from __future__ import annotations

import heapq
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from mcap.writer import CompressionType, Writer

from tvsim.bag.metadata import MetadataText, TopicRecord, bag_info, info_yaml, write_metadata, write_metadata_text

__all__ = ["TopicInfo", "BagWriter", "qos_yaml"]

INFINITE = {"sec": 9223372036, "nsec": 854775807}


def _dur(ms: float | None) -> dict:
    if ms is None:
        return dict(INFINITE)
    ns = int(round(ms * 1e6))
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def qos_yaml(q) -> list[dict]:
    """rosbag2 v9 offered_qos_profiles entries of a QosSpec (strings for the enums)."""
    return [{
        "history": q.history, "depth": q.depth, "reliability": q.reliability, "durability": q.durability,
        "deadline": _dur(q.deadline_ms), "lifespan": _dur(q.lifespan_ms), "liveliness": q.liveliness,
        "liveliness_lease_duration": _dur(q.liveliness_lease_ms), "avoid_ros_namespace_conventions": False,
    }]


@dataclass
class TopicInfo:
    """One topic to record."""

    name: str
    type: str
    qos: list[dict]
    schema: str
    type_hash: str = ""  # RIHS01 (tvsim.bag.schema.type_hash)
    count: int = 0
    channel_id: int = -1

    def record(self) -> TopicRecord:
        """Its metadata.yaml entry."""
        return TopicRecord(self.name, self.type, self.qos, self.type_hash, self.count)


@dataclass
class BagWriter:
    """Context manager: ``with BagWriter(dir, topics) as bag: bag.write(...)``."""

    directory: Path
    topics: list[TopicInfo]
    chunk_size: int = 32 * 1024  # uncompressed: a fraction of a second of a realtime run
    reorder_window_ns: int = 200_000_000
    refresh_s: float = 1.0
    clamped: int = field(default=0, init=False)  # messages later than the reorder window
    _writer: Writer | None = field(default=None, init=False)
    _fh: object = field(default=None, init=False)
    _by_name: dict = field(default_factory=dict, init=False)
    _t0: int | None = field(default=None, init=False)
    _t1: int = field(default=0, init=False)
    _finished: bool = field(default=False, init=False)
    _heap: list = field(default_factory=list, init=False)  # (publish, arrival, topic, log, data)
    _arrivals: int = field(default=0, init=False)
    _newest_pub: int = field(default=0, init=False)
    _last: dict = field(default_factory=dict, init=False)  # topic -> (log, publish) last written
    _next_refresh: float = field(default=0.0, init=False)
    _meta_text: MetadataText | None = field(default=None, init=False)  # metadata.yaml's text, re-rendered at each refresh

    @property
    def mcap_path(self) -> Path:
        """The bag's one .mcap file."""
        return self.directory / f"{self.directory.name}_0.mcap"

    def start(self) -> "BagWriter":
        """Open the file, register schemas and channels, write the first metadata.yaml."""
        self.directory.mkdir(parents=True, exist_ok=True)
        self._fh = open(self.mcap_path, "wb")
        w = Writer(self._fh, chunk_size=self.chunk_size, compression=CompressionType.ZSTD)
        w.start(profile="ros2", library="tvsim-recorder")
        schemas: dict[str, int] = {}
        for t in self.topics:
            if t.type not in schemas:
                schemas[t.type] = w.register_schema(name=t.type, encoding="ros2msg", data=t.schema.encode())
            t.channel_id = w.register_channel(topic=t.name, message_encoding="cdr", schema_id=schemas[t.type],
                                              metadata={"offered_qos_profiles": yaml.safe_dump(t.qos, sort_keys=False),
                                                        "topic_type_hash": t.type_hash})
            self._by_name[t.name] = t
        self._writer = w
        self.refresh()
        return self

    def __enter__(self) -> "BagWriter":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.finish()

    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int) -> None:
        """One serialized (CDR) message, through the reorder buffer."""
        heapq.heappush(self._heap, (publish_time_ns, self._arrivals, topic, log_time_ns, data))
        self._arrivals += 1
        self._newest_pub = max(self._newest_pub, publish_time_ns)
        while self._heap and self._heap[0][0] < self._newest_pub - self.reorder_window_ns:
            self._emit(*heapq.heappop(self._heap))
        if time.monotonic() >= self._next_refresh:
            self.refresh()

    def _emit(self, publish: int, _arrival: int, topic: str, log: int, data: bytes) -> None:
        t = self._by_name[topic]
        last_log, last_pub = self._last.get(topic, (0, 0))
        if log < last_log or publish < last_pub:
            self.clamped += 1
            log, publish = max(log, last_log), max(publish, last_pub)
        self._last[topic] = (log, publish)
        self._writer.add_message(channel_id=t.channel_id, log_time=log, data=data, publish_time=publish, sequence=t.count)
        t.count += 1
        self._t0 = log if self._t0 is None else min(self._t0, log)
        self._t1 = max(self._t1, log)

    def info(self) -> dict:
        """The metadata.yaml mapping of what was written so far."""
        return bag_info(self.mcap_path.name, [t.record() for t in self.topics], self._t0, self._t1)

    def refresh(self) -> None:
        """Hand the finished chunks to the OS and rewrite metadata.yaml with the counts so far: a killed
        recorder leaves what it wrote until the last refresh, and a folder other tools recognise."""
        self._fh.flush()
        if self._meta_text is None:
            self._meta_text = MetadataText(self.mcap_path.name, [t.record() for t in self.topics])
        write_metadata_text(self.directory, self._meta_text.render(self._t0, self._t1, [t.count for t in self.topics]))
        self._next_refresh = time.monotonic() + self.refresh_s

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """An MCAP Metadata record (e.g. the run manifest)."""
        self._writer.add_metadata(name, {k: str(v) for k, v in data.items()})

    def finish(self) -> None:
        """Write what the reorder buffer holds, close the MCAP (summary, footer), write metadata.yaml;
        safe to call twice."""
        if self._finished or self._writer is None:
            return
        self._finished = True
        while self._heap:
            self._emit(*heapq.heappop(self._heap))
        info = self.info()
        self._writer.add_metadata("rosbag2", {"serialized_metadata": info_yaml(info)})
        self._writer.finish()
        self._fh.close()
        write_metadata(self.directory, info)
