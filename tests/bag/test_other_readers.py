"""Our bags in readers tvsim did not write: rosbags (AnyReader, the types from the bag's own
schemas), mcap-ros2-support's decoder and Rerun's own MCAP checker, on a lockstep bag, a realtime
bag and a bag whose recorder was killed (kill -9), reindexed. Every message decodes equal to
rclpy's; the timelines are the run's wall time; the type hashes are filled. docs/BAGS.md carries the
table these tests produce (readers and versions)."""

from __future__ import annotations

import array
import math
import signal
import subprocess
import sys
import time
from importlib.metadata import version
from pathlib import Path

import numpy as np
import pytest
import yaml

from tvsim.bag.reader import iter_raw, mcap_file

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.ros
RUN_TIMEOUT_S = 240.0


def _rerun_problems(bag: Path) -> list[str]:
    """The topic lines ``rerun mcap check`` marks PROBLEM (its exit code checked too)."""
    rerun = Path(sys.executable).parent / "rerun"
    proc = subprocess.run([str(rerun), "mcap", "check", str(mcap_file(bag))], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 or "PROBLEM" in proc.stdout, proc.stdout + proc.stderr
    assert "Status" in proc.stdout, proc.stdout  # it did check the topics
    return [line for line in proc.stdout.splitlines() if line.startswith("PROBLEM")] + ([] if proc.returncode == 0 else ["rc"])


def _same(a, b, path: str = "") -> str | None:
    """Where rclpy's message ``a`` and another reader's ``b`` differ (None: equal, NaN equal to NaN)."""
    if hasattr(a, "get_fields_and_field_types"):
        for f in a.get_fields_and_field_types():
            d = _same(getattr(a, f), getattr(b, f), f"{path}.{f}")
            if d:
                return d
        return None
    if isinstance(a, (list, tuple, array.array, np.ndarray)):
        a, b = list(a), list(b)
        if len(a) != len(b):
            return f"{path}: {len(a)} != {len(b)} elements"
        return next((d for i, (x, y) in enumerate(zip(a, b)) if (d := _same(x, y, f"{path}[{i}]"))), None)
    if isinstance(a, bytes) and len(a) == 1:  # an octet: rclpy gives bytes, other readers an int
        a = a[0]
    if isinstance(b, bytes) and len(b) == 1:
        b = b[0]
    if isinstance(a, float):
        return None if (a == float(b) or (math.isnan(a) and math.isnan(float(b)))) else f"{path}: {a!r} != {b!r}"
    return None if a == b else f"{path}: {a!r} != {b!r}"


def _rclpy_messages(bag: Path) -> list[tuple[str, object]]:
    from rclpy.serialization import deserialize_message

    from tvsim.bus.ros import message_class

    return [(topic, deserialize_message(data, message_class(typ))) for topic, typ, _l, _p, data in iter_raw(bag)]


def _check_rosbags(bag: Path, ours: list[tuple[str, object]]) -> None:
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    by_topic: dict[str, list] = {}
    for topic, msg in ours:
        by_topic.setdefault(topic, []).append(msg)
    with AnyReader([bag], default_typestore=get_typestore(Stores.EMPTY)) as reader:  # types from the bag only
        got: dict[str, list] = {}
        for conn, _t, raw in reader.messages():
            got.setdefault(conn.topic, []).append(reader.deserialize(raw, conn.msgtype))
    assert {t: len(v) for t, v in got.items()} == {t: len(v) for t, v in by_topic.items()}
    for topic, msgs in by_topic.items():
        diffs = [d for a, b in zip(msgs, got[topic]) if (d := _same(a, b))]
        assert not diffs, f"rosbags decodes {topic} otherwise: {diffs[:3]}"


def _check_mcap_ros2(bag: Path, ours: list[tuple[str, object]]) -> None:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with open(mcap_file(bag), "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        theirs = [(ch.topic, msg) for _s, ch, _m, msg in reader.iter_decoded_messages(log_time_order=True)]
    assert len(theirs) == len(ours)
    by_topic: dict[str, list] = {}
    for topic, msg in theirs:
        by_topic.setdefault(topic, []).append(msg)
    mine: dict[str, list] = {}
    for topic, msg in ours:
        mine.setdefault(topic, []).append(msg)
    for topic, msgs in mine.items():
        diffs = [d for a, b in zip(msgs, by_topic[topic]) if (d := _same(a, b))]
        assert not diffs, f"mcap-ros2-support decodes {topic} otherwise: {diffs[:3]}"


def _check_all_readers(bag: Path) -> None:
    assert _rerun_problems(bag) == []
    ours = _rclpy_messages(bag)
    assert len(ours) > 100
    _check_rosbags(bag, ours)
    _check_mcap_ros2(bag, ours)


def _metadata(bag: Path) -> dict:
    return yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]


def test_a_lockstep_bag_opens_in_every_reader_on_the_runs_wall_time(lockstep_bag):
    _check_all_readers(lockstep_bag)
    info = _metadata(lockstep_bag)
    start = info["starting_time"]["nanoseconds_since_epoch"]
    assert time.time_ns() - 3600e9 < start < time.time_ns()  # this session's run, not 1970
    from tvsim.bag.timing import message_stamp_ns

    offsets = {log - message_stamp_ns(ty, d) for _t, ty, log, pub, d in iter_raw(lockstep_bag) if log == pub}
    assert len(offsets) == 1 and abs(offsets.pop() - start) < 60e9  # log = publish = the run's epoch + simulated time


def test_a_realtime_bag_opens_in_every_reader(realtime_bag):
    _check_all_readers(realtime_bag)


@pytest.mark.parametrize("which", ["lockstep", "realtime"])
def test_the_type_hashes_are_filled(which, lockstep_bag, realtime_bag):
    from mcap.reader import make_reader

    bag = lockstep_bag if which == "lockstep" else realtime_bag
    topics = [t["topic_metadata"] for t in _metadata(bag)["topics_with_message_count"]]
    hashes = {t["name"]: t["type_description_hash"] for t in topics}
    assert hashes and all(h.startswith("RIHS01_") and len(h) == 71 for h in hashes.values()), hashes
    with open(mcap_file(bag), "rb") as fh:
        channels = make_reader(fh).get_summary().channels.values()
    assert {c.topic: c.metadata["topic_type_hash"] for c in channels} == hashes


def _recorder_pid(supervisor_pid: int) -> int | None:
    import psutil

    for child in psutil.Process(supervisor_pid).children(recursive=True):
        try:
            if "record" in child.cmdline():
                return child.pid
        except psutil.Error:
            continue
    return None


def test_a_killed_recorder_leaves_a_bag_that_reindex_completes(tmp_path, ros_env, run_cli):
    bag = tmp_path / "cut"
    run = subprocess.Popen([sys.executable, "-m", "tvsim", "run", "cruise_vector_20", "--clock", "realtime", "--duration", "20",
                            "--record", str(bag), "--quiet"], cwd=ROOT, env=ros_env(), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + RUN_TIMEOUT_S
        mcap = bag / "cut_0.mcap"
        while time.monotonic() < deadline and not (mcap.is_file() and mcap.stat().st_size > 150_000):
            assert run.poll() is None, run.stdout.read()
            time.sleep(0.2)
        pid = _recorder_pid(run.pid)
        assert pid is not None and mcap.stat().st_size > 150_000
        import os

        os.kill(pid, signal.SIGKILL)
        out, _ = run.communicate(timeout=RUN_TIMEOUT_S)
    finally:
        if run.poll() is None:
            run.kill()
    assert "recorder" in out
    listed = {t["topic_metadata"]["name"] for t in _metadata(bag)["topics_with_message_count"]}
    assert "/engine/state" in listed  # metadata.yaml was there before the kill: rosbag2 tools recognise the folder
    readable = [(t, d) for t, _ty, _l, _p, d in iter_raw(bag)]  # the cut file, record by record
    assert len(readable) > 300
    proc = run_cli("reindex", str(bag), check_rc=0)
    assert "summary rebuilt" in proc.stdout
    assert sorted(readable) == sorted((t, d) for t, _ty, _l, _p, d in iter_raw(bag))  # nothing lost, nothing added
    assert _metadata(bag)["message_count"] == len(readable)
    _check_all_readers(bag)
    again = run_cli("reindex", str(bag), check_rc=0)  # a complete file: only metadata.yaml again
    assert "summary rebuilt" not in again.stdout and f"{len(readable)} messages" in again.stdout


def _opened_by_table() -> str:
    rerun = subprocess.run([str(Path(sys.executable).parent / "rerun"), "--version"], capture_output=True, text=True,
                           timeout=60).stdout.split()[1]
    rows = [("rosbags", version("rosbags"), "AnyReader, types from the bag's schemas: every message equal to rclpy's"),
            ("mcap-ros2-support", version("mcap-ros2-support"), "read_ros2_messages: every message equal to rclpy's"),
            ("rerun (rerun-sdk)", rerun, "rerun mcap check: no problem")]
    return "\n".join(["| reader | version | lockstep, realtime and reindexed cut bag |", "|---|---|---|"]
                     + [f"| {a} | {b} | {c} |" for a, b, c in rows])


def test_docs_carry_the_table_of_readers():
    table = _opened_by_table()
    assert table in (ROOT / "docs" / "BAGS.md").read_text(), "docs/BAGS.md: put this table under 'Opened by':\n" + table


def test_a_lockstep_bag_records_tf_markers_and_diagnostics(lockstep_bag):
    from tvsim.bag.reader import topic_counts

    n = topic_counts(lockstep_bag)
    assert n["/tf"] == n["/nozzle/state"] > 100  # one per kinematics step
    assert n["/nozzle/markers"] == -(-n["/tf"] // 10)  # every tenth, from the first (its rate in config/bus.yaml)
    assert n["/tf_static"] == 1 and n["/diagnostics"] >= 6  # latched once; each node's status at t = 0 (and every second)


def _rrd_transforms(rrd: Path, entity: str) -> dict[str, list[tuple[str, tuple]]]:
    """child frame -> [(parent frame, quaternion)] of the Transform3D rows Rerun made of ``entity``."""
    from rerun.chunk import RrdReader

    out: dict[str, list] = {}
    for chunk in RrdReader(str(rrd)).stream():
        if chunk.entity_path != entity:
            continue
        rb = chunk.to_record_batch()
        if "Transform3D:child_frame" not in rb.schema.names:
            continue
        rows = zip(rb.column("Transform3D:child_frame").to_pylist(), rb.column("Transform3D:parent_frame").to_pylist(),
                   rb.column("Transform3D:quaternion").to_pylist(), rb.column("message_log_time").cast("int64").to_pylist())
        for child, parent, q, t in rows:
            out.setdefault(child[0], []).append((t, parent[0], tuple(q[0])))
    return {k: [(p, q) for _t, p, q in sorted(v)] for k, v in out.items()}


def test_rerun_shows_the_moving_nozzle_from_the_bag_alone(realtime_bag, tmp_path):
    rrd = tmp_path / "bag.rrd"
    proc = subprocess.run([str(Path(sys.executable).parent / "rerun"), "mcap", "convert", str(mcap_file(realtime_bag)), "-o",
                           str(rrd)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and rrd.is_file(), proc.stderr[-2000:]
    tf = _rrd_transforms(rrd, "/tf")
    assert set(tf) == {"convergent_upper", "divergent_upper", "convergent_lower", "divergent_lower"}
    assert {p for p, _q in tf["divergent_upper"]} == {"convergent_upper"} and {p for p, _q in tf["convergent_upper"]} == {"nozzle"}
    assert _rrd_transforms(rrd, "/tf_static") == {"nozzle": [("engine", (0.0, 0.0, 0.0, 1.0))]}
    ours = [m for topic, m in _rclpy_messages(realtime_bag) if topic == "/tf"]
    assert len(tf["divergent_upper"]) == len(ours)
    mine = [next((t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w)
                 for t in m.transforms if t.child_frame_id == "divergent_upper") for m in ours]
    assert np.allclose(np.array([q for _p, q in tf["divergent_upper"]]), np.array(mine), atol=1e-6)  # float32 in Rerun
    ys = [q[1] for q in mine]
    assert max(ys) - min(ys) > 0.01  # the flap moves: the 20 deg deflection at 1 s
