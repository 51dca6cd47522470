"""Bag timing on a real bag file written by the recorder's writer: the end-to-end chain latency."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from tvsim.bag.timing import chain_latency
from tvsim.bag.writer import BagWriter, TopicInfo

MS = 1_000_000


def _cdr(stamp_ns: int) -> bytes:
    """CDR of a message that starts with std_msgs/Header (empty frame id)."""
    return b"\x00\x01\x00\x00" + struct.pack("<iII", stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000, 1) + b"\x00"


def test_chain_latency_follows_each_sample_through_the_hops(tmp_path):
    topics = [TopicInfo(n, "tvsim_msgs/msg/NozzleCommand", [], "") for n in ("/a", "/b", "/c")]
    n = 100
    with BagWriter(tmp_path / "bag", topics) as bag:
        for k in range(n):
            t = 1_000 * MS + k * 10 * MS  # /a every 10 ms, 1 ms latency
            rows = [("/a", t, 1.0), ("/b", t + 2 * MS, 12.0 if k == 40 else 2.0)]  # one late /b
            if k < n - 1:
                rows.append(("/c", t + 4 * MS, 0.5))  # the last /b has no /c after it: that chain is open
            for topic, stamp, lat_ms in rows:
                bag.write(topic, _cdr(stamp), stamp + int(lat_ms * MS), stamp)
    res = chain_latency(tmp_path / "bag", ("/a", "/b", "/c"))
    assert res["count"] == n - 1
    assert res["p50_ms"] == pytest.approx(3.5)
    assert res["max_ms"] == pytest.approx(13.5)
    # the bound adds each hop's own p99 (the one late /b is in the tail of its 100 samples)
    assert res["hop_p99_sum_ms"] == pytest.approx(1.0 + float(np.percentile([2.0] * 99 + [12.0], 99)) + 0.5)
    settled = chain_latency(tmp_path / "bag", ("/a", "/b", "/c"), settle_s=0.5)
    assert settled["count"] == n - 1 - 50 and settled["max_ms"] == pytest.approx(3.5)


def test_missed_periods_are_attributed_to_machine_stalls_the_bare_loop_saw(tmp_path):
    from tvsim.bench_graph import stall_attribution

    topics = [TopicInfo("/engine/state", "tvsim_msgs/msg/EngineState", [], "")]  # 100 Hz in the bus table
    t0, stamps, t = 1_000 * MS, [], 0
    for k in range(400):
        t += 10 * MS + (25 * MS if k == 200 else 0) + (22 * MS if k == 300 else 0)  # two steps a full period late
        stamps.append(t0 + t)
    with BagWriter(tmp_path / "bag", topics) as bag:
        for st in stamps:
            bag.write("/engine/state", _cdr(st), st + MS, st)
    wake = np.arange(t0, t0 + t + 100 * MS, 5 * MS, dtype=float)
    late = np.full(wake.size, 0.1)
    stall = int(np.searchsorted(wake, stamps[199] + 10 * MS))  # the bare loop late too, inside the first gap only
    late[stall] = 24.0
    res = stall_attribution(tmp_path / "bag", np.column_stack([wake, late]), settle_s=0.5)
    assert res["bus_missed_periods"] == 2 and res["bus_missed_periods_in_machine_stalls"] == 1, res
    assert res["floor_during_max_ms"] == 24.0 and res["floor_during_p50_ms"] == pytest.approx(0.1)
