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


def _cdr_seq(stamp_ns: int, seq: int) -> bytes:
    """CDR of a message that starts with std_msgs/Header (empty frame id) and a uint64 seq."""
    return _cdr(stamp_ns) + b"\x00\x00\x00" + struct.pack("<Q", seq)


def test_late_steps_are_counted_on_the_deadline_grid_and_told_apart_from_machine_stalls(tmp_path):
    from tvsim.bag.timing import header_fields
    from tvsim.bench_graph import stall_attribution

    assert header_fields(_cdr_seq(5 * MS, 7)) == (5 * MS, 7)
    t0, period = 1_000 * MS, 10 * MS  # /engine/state: 100 Hz in the bus table
    start = {k: t0 + k * period + MS // 10 for k in range(400)}  # 0.1 ms after each deadline
    for k in range(200, 204):  # the machine stalls 30 ms: steps 200-203 start together, at 203's deadline
        start[k] = t0 + 203 * period + MS // 2
    for k in (300, 301, 302):  # the node alone starts step 300 25 ms late, then catches up
        start[k] = t0 + 300 * period + 25 * MS + (k - 300) * MS // 5
    with BagWriter(tmp_path / "bag", [TopicInfo("/engine/state", "tvsim_msgs/msg/EngineState", [], "")]) as bag:
        for k, st in start.items():
            bag.write("/engine/state", _cdr_seq(st, k), st + MS, st)
    wake = np.arange(t0, t0 + 4_100 * MS, 5 * MS, dtype=float)
    late = np.full(wake.size, 0.1)
    late[int(np.searchsorted(wake, start[200]))] = 31.0  # the bare loop woke 31 ms late as the stall ended
    res = stall_attribution(tmp_path / "bag", np.column_stack([wake, late]), settle_s=0.5)
    # steps 50-399 after the settling; more than a period late: 200-202 (30.5, 20.5, 10.5 ms) in the machine's
    # stall, 300 and 301 (25, 15.2) the node's own
    assert res["steps"] == 350 and res["late_steps"] == 5 and res["late_steps_in_machine_stalls"] == 3, res
    assert res["deadline_miss_pct_bag"] == pytest.approx(100 * 5 / 350)
    assert res["deadline_miss_pct_beyond_floor"] == pytest.approx(100 * 2 / 350)
    assert res["bus_missed_periods"] == 2 and res["bus_missed_periods_in_machine_stalls"] == 1
    assert res["wakeup_lateness_ms"]["engine"]["max"] == pytest.approx(30.4)  # 0.1 ms above the grid's earliest step
    assert res["wakeup_lateness_ms"]["engine"]["p50"] == pytest.approx(0.0) and res["wakeup_lateness_p99_ms"] > 0


def test_a_restarted_node_starts_a_new_deadline_grid():
    from tvsim.bag.timing import step_lateness_ns

    period = 10 * MS
    first = [1_000 * MS + k * period + MS // 10 for k in range(50)]  # seq 0-49, 0.1 ms late each
    second = [1_700 * MS + 3 * MS + k * period for k in range(30)]  # restarted: seq from 0 again, on its own grid
    stamps = np.array(first + second, dtype=np.int64)
    seqs = np.array(list(range(50)) + list(range(30)), dtype=np.int64)
    due, late = step_lateness_ns(stamps, seqs, period)
    assert np.allclose(late, 0.0) and due[50] == stamps[50]  # not 700 ms late against the first grid
    stamps[10] += 15 * MS  # one step 15 ms late: a miss, the others not
    _, late = step_lateness_ns(stamps, seqs, period)
    assert np.flatnonzero(late > period).tolist() == [10]
