"""Bus timing of a bag, from the raw records: counts, rates, period jitter, sequence gaps, latency.

The rate is the inverse least-squares period of the header stamps.

Every tvsim message starts with ``std_msgs/Header header`` and ``uint64 seq``, so stamp and
sequence number are read straight from the CDR bytes (no deserialisation). Period jitter is
|interval between header stamps - configured period|; latency is log (receive) time minus
publish time (the header stamp in realtime; zero by construction in a lockstep bag, whose log and
publish times are both the run's epoch plus the stamp).
"""

from __future__ import annotations

import struct
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from tvsim.bag.reader import iter_raw

__all__ = ["TopicTiming", "StepTiming", "header_fields", "header_stamp_ns", "topic_timing", "chain_latency",
           "step_lateness_ns", "step_rows", "step_timing", "JITTER_BINS_MS"]

JITTER_BINS_MS = [0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 1e9]


def header_fields(cdr: bytes) -> tuple[int, int | None]:
    """(header stamp [ns], seq or None) from CDR bytes of a message starting with Header, seq."""
    (n,) = struct.unpack_from("<I", cdr, 12)
    pos = 16 + n
    pos = 4 + -(-(pos - 4) // 8) * 8  # uint64 aligned to 8 from the end of the encapsulation header
    seq = struct.unpack_from("<Q", cdr, pos)[0] if pos + 8 <= len(cdr) else None
    return header_stamp_ns(cdr), seq


SEQUENCE_OF_STAMPED = ("tf2_msgs/msg/TFMessage", "visualization_msgs/msg/MarkerArray")  # no header; their elements have one


def message_stamp_ns(type_name: str, cdr: bytes) -> int | None:
    """The stamp of a message: its leading Header's (or Clock's), or for a sequence of stamped elements
    (TFMessage, MarkerArray) the first element's; None for an empty sequence."""
    if type_name in SEQUENCE_OF_STAMPED:
        (n,) = struct.unpack_from("<I", cdr, 4)
        if n == 0:
            return None
        sec, nsec = struct.unpack_from("<iI", cdr, 8)
        return sec * 1_000_000_000 + nsec
    return header_stamp_ns(cdr)


def header_stamp_ns(cdr: bytes) -> int:
    """Stamp of the leading std_msgs/Header (or Clock) in CDR bytes: int32 sec, uint32 nanosec."""
    sec, nsec = struct.unpack_from("<iI", cdr, 4)
    return sec * 1_000_000_000 + nsec


@dataclass
class TopicTiming:
    """Timing figures of one topic."""

    count: int
    rate_hz: float
    configured_hz: float | None
    jitter_p50_ms: float
    jitter_p99_ms: float
    jitter_max_ms: float
    gaps: int  # messages missing by sequence number
    latency_p50_ms: float
    latency_p99_ms: float
    latency_max_ms: float
    stamps_monotonic: bool
    jitter_hist: list[int]  # counts of period jitter in JITTER_BINS_MS

    def to_dict(self) -> dict:
        return asdict(self)


def _rate(stamps_ns: np.ndarray) -> float:
    """Mean rate: the least-squares slope of stamp against index (one late first or last
    sample does not bias it, as (n - 1) / span would over a short run)."""
    if stamps_ns.size < 2:
        return 0.0
    t = (stamps_ns - stamps_ns[0]) * 1e-9
    i = np.arange(t.size, dtype=float)
    slope = float(np.sum((i - i.mean()) * (t - t.mean())) / np.sum((i - i.mean()) ** 2))
    return 1.0 / slope if slope > 0 else 0.0


def _pct(x: np.ndarray, q: float) -> float:
    return float(np.percentile(x, q)) if x.size else 0.0


def topic_timing(bag: Path, configured_hz: dict[str, float | None] | None = None, settle_s: float = 0.0) -> dict[str, TopicTiming]:
    """Figures per topic; the configured rate (bus table) is the reference period where given.

    ``settle_s`` leaves out each topic's first seconds (the start of a realtime run, where the
    middleware still completes reader/writer matching and repairs the first samples late).
    """
    stamps: dict[str, list[int]] = {}
    seqs: dict[str, list[int]] = {}
    logs: dict[str, list[int]] = {}
    for topic, typ, log_t, pub_t, data in iter_raw(bag):
        try:
            st, seq = header_fields(data) if typ.startswith("tvsim_msgs/") else (message_stamp_ns(typ, data), None)  # others: no seq
            if st is None:
                continue
        except struct.error:
            continue
        stamps.setdefault(topic, []).append(st)
        logs.setdefault(topic, []).append(log_t - pub_t + st)  # latency = log - publish time, on the stamps' axis
        if seq is not None:
            seqs.setdefault(topic, []).append(seq)
    out = {}
    conf = configured_hz or {}
    for topic, st_list in stamps.items():
        st = np.array(st_list, dtype=np.int64)
        lg = np.array(logs[topic], dtype=np.int64)
        if settle_s > 0 and st.size:
            keep = st >= st.min() + int(settle_s * 1e9)
            st, lg = st[keep], lg[keep]
            seqs[topic] = [q for q, k in zip(seqs.get(topic, []), keep) if k]
            if st.size == 0:
                continue
        order = np.argsort(st, kind="stable")
        s_sorted = st[order]
        dt = np.diff(s_sorted) * 1e-9
        rate = _rate(s_sorted)
        hz = conf.get(topic)
        period = 1.0 / hz if hz else (float(np.median(dt)) if dt.size else 0.0)
        jit = np.abs(dt - period) * 1e3 if dt.size and period > 0 else np.zeros(0)
        sq = np.array(sorted(seqs.get(topic, [])), dtype=np.int64)
        gaps = int(np.sum(np.maximum(np.diff(sq) - 1, 0))) if sq.size > 1 else 0
        lat = (lg - st) * 1e-6
        out[topic] = TopicTiming(int(st.size), float(rate), hz, _pct(jit, 50), _pct(jit, 99), float(jit.max()) if jit.size else 0.0,
                                 gaps, _pct(lat, 50), _pct(lat, 99), float(lat.max()) if lat.size else 0.0,
                                 bool(np.all(np.diff(st) > 0)) if st.size > 1 else True,
                                 [int(c) for c in np.histogram(jit, bins=JITTER_BINS_MS)[0]])
    return out


def step_lateness_ns(stamps_ns: np.ndarray, seqs: np.ndarray, period_ns: float) -> tuple[np.ndarray, np.ndarray]:
    """(due time, lateness) of each step of a realtime stream [ns], from its header stamps (the
    wall time a step starts) and sequence numbers (the step's index on the node's grid of
    absolute deadlines). A node waits for each deadline and is never early, so the grid is the
    lower envelope of stamp - seq x period; the lateness is the stamp's distance above it, and
    a step later than one period is a deadline miss, as the node counts it. A sequence number
    that falls (a restarted process counts from 0 again) starts a new grid."""
    st = stamps_ns.astype(np.float64)
    offset = st - seqs.astype(np.float64) * period_ns
    seg = np.concatenate(([0], np.cumsum(np.diff(seqs) < 0)))
    base = np.array([offset[seg == i].min() for i in range(int(seg[-1]) + 1)]) if st.size else np.zeros(0)
    due = st - offset + base[seg] if st.size else st
    return due, st - due


@dataclass
class StepTiming:
    """A stepped node's deadlines, from one topic it publishes once per step (a realtime bag)."""

    topic: str
    period_ms: float
    steps: int
    late_steps: int  # started more than one period after their deadline (the node's overruns)
    lateness_p50_ms: float
    lateness_p99_ms: float
    lateness_max_ms: float
    late_due_ns: list[int]  # the late steps' deadlines
    late_start_ns: list[int]  # and their starts

    def to_dict(self) -> dict:
        return {k: v for k, v in asdict(self).items() if k not in ("late_due_ns", "late_start_ns")}


NO_SEQ = -1  # step_rows' seq of a message that carries none


def step_rows(bag: Path, topics: list[str]) -> dict[str, list[tuple[int, int]]]:
    """(header stamp [ns], seq, or ``NO_SEQ``) of every message of ``topics``."""
    rows: dict[str, list[tuple[int, int]]] = {t: [] for t in topics}
    for topic, _typ, _log, _pub, data in iter_raw(bag, topics):
        try:
            st, seq = header_fields(data)
        except struct.error:
            continue
        rows[topic].append((st, NO_SEQ if seq is None else seq))
    return rows


def step_timing(bag: Path, stepped: dict[str, tuple[str, float]], settle_s: float = 0.0,
                rows: dict[str, list[tuple[int, int]]] | None = None) -> dict[str, StepTiming]:
    """Per node, ``stepped`` node -> (a topic it publishes once per step, its rate [Hz]): the wake-up
    lateness of every step behind the node's grid of absolute deadlines (:func:`step_lateness_ns`)
    and the steps more than a period late. Messages without a sequence number are left out.
    ``rows`` (of :func:`step_rows`, covering those topics) when the caller has read the bag already."""
    by_topic = {topic: node for node, (topic, _hz) in stepped.items()}
    rows = step_rows(bag, list(by_topic)) if rows is None else rows
    out = {}
    for topic, node in by_topic.items():
        r = [x for x in rows.get(topic, ()) if x[1] != NO_SEQ]
        if not r:
            continue
        hz = stepped[node][1]
        arr = np.array(sorted(r), dtype=np.int64)
        arr = arr[arr[:, 0] >= arr[0, 0] + int(settle_s * 1e9)]
        if not arr.size:
            continue
        period_ns = 1e9 / hz
        due, late = step_lateness_ns(arr[:, 0], arr[:, 1], period_ns)
        miss = late > period_ns
        out[node] = StepTiming(topic, period_ns / 1e6, int(arr.shape[0]), int(miss.sum()), _pct(late, 50) / 1e6,
                               _pct(late, 99) / 1e6, float(late.max()) / 1e6, [int(x) for x in due[miss]],
                               [int(x) for x in arr[miss, 0]])
    return out


def chain_latency(bag: Path, chain: tuple[str, ...], settle_s: float = 0.0) -> dict:
    """End-to-end latency along a chain of topics, each hop one node's step on the previous topic.

    For every sample of ``chain[0]`` the chain follows, topic by topic, the first sample stamped
    at or after the previous one (the next step of the node that reads it), and adds up the
    hops' latencies (log time - publish time). Returns p50, p99 and max of these sums [ms], the
    number of chains, and ``hop_p99_sum_ms``, the sum of each hop's own p99 (a bound that takes
    every hop's tail at once). Chains starting in the first ``settle_s`` or running past the end
    of the bag are left out.
    """
    per: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    raw: dict[str, list[tuple[int, int]]] = {t: [] for t in chain}
    for topic, _typ, log_t, pub_t, data in iter_raw(bag, list(chain)):
        try:
            raw[topic].append((header_stamp_ns(data), log_t - pub_t + header_stamp_ns(data)))
        except struct.error:
            continue
    for topic, rows in raw.items():
        a = np.array(sorted(rows), dtype=np.int64).reshape(-1, 2)
        per[topic] = (a[:, 0], (a[:, 1] - a[:, 0]) * 1e-6)
    first, _ = per[chain[0]]
    if first.size == 0:
        return {"count": 0, "p50_ms": 0.0, "p99_ms": 0.0, "max_ms": 0.0, "hop_p99_sum_ms": 0.0}
    at = first[first >= first.min() + int(settle_s * 1e9)]
    total = np.zeros(at.size)
    ok = np.ones(at.size, dtype=bool)
    for topic in chain:
        st, lat = per[topic]
        idx = np.searchsorted(st, at, side="left")
        ok &= idx < st.size
        idx = np.minimum(idx, max(st.size - 1, 0))
        total += np.where(ok, lat[idx] if st.size else 0.0, 0.0)
        at = np.where(ok, st[idx] if st.size else at, at)
    sums = total[ok]
    hop = sum(_pct(per[t][1][per[t][0] >= per[t][0].min() + int(settle_s * 1e9)], 99) for t in chain if per[t][0].size)
    return {"count": int(sums.size), "p50_ms": _pct(sums, 50), "p99_ms": _pct(sums, 99),
            "max_ms": float(sums.max()) if sums.size else 0.0, "hop_p99_sum_ms": float(hop)}
