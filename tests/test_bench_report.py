"""The benchmark report's format (no timing is asserted: figures go to ./tvsim bench)."""

from __future__ import annotations

import json

from tvsim.bench import TARGETS, headline, write_results


def _fake() -> dict:
    res = {"when_utc": "2026-12-14T00:00:00+00:00", "python": "3.11", "machine": "x86_64",
           "transient_step_p50_s": 0.0007, "transient_step_p99_s": 0.0017, "nozzle_load_eval_s": 0.00045,
           "actuator_bank_step_s": 0.000075, "runner_cruise_vector_20_baseline_real_time_factor": 5.0,
           "runner_cruise_vector_20_compensated_real_time_factor": 60.0,
           "sweep_scenario_seconds_per_wall_second_1_worker": 20.0, "sweep_scenario_seconds_per_wall_second": 36.0,
           "graph": {"lockstep_rtf": 0.6, "floor_loop": {"p99_ms": 6.0}, "floor_rclpy": {"p99_ms": 4.0},
                     "message_costs": {"bytes": 600, "to_msg_us": 90.0, "publish_msg_us": 200.0, "publish_raw_us": 30.0,
                                       "serialize_us": 150.0, "deserialize_us": 120.0, "from_msg_us": 40.0},
                     "realtime": {"duration_s": 10.0, "jitter_p99_ms": 30.0, "deadline_miss_pct": 20.0,
                                  "deadline_miss_pct_beyond_floor": 0.05,
                                  "e2e_latency_p99_ms": 40.0, "e2e_latency_p50_ms": 20.0, "e2e_latency_max_ms": 60.0,
                                  "e2e_chains": 900, "e2e_hop_p99_sum_ms": 55.0, "cpu_cores_total": 1.6,
                                  "cpu_pct_per_process": {"engine": 33.0},
                                  "topics": {"/engine/state": {"rate_hz": 99.9, "configured_hz": 100.0, "jitter_p50_ms": 1.0,
                                                               "jitter_p99_ms": 30.0, "jitter_max_ms": 50.0,
                                                               "latency_p50_ms": 2.0, "latency_p99_ms": 20.0}}}}}
    res.update(headline(res))
    return res


def test_report_has_the_issue_keys_and_judges_each_target(tmp_path):
    res = _fake()
    js, md = write_results(res, tmp_path)
    data = json.loads(js.read_text())
    for key in ("engine_step_p50_ms", "engine_step_p99_ms", "load_model_ms", "actuator_period_ms", "inprocess_rtf",
                "lockstep_rtf", "jitter_p99_ms", "floor_jitter_p99_ms", "deadline_miss_pct", "e2e_latency_p99_ms",
                "parallel_graphs", "rclpy_floor_latency_p99_ms", "cpu_cores_total"):
        assert key in data, key
    text = md.read_text()
    assert "| engine_step_p50_ms | 0.7 | <= 1 ms | yes |" in text
    assert "| inprocess_rtf | 5 | >= 50x | no |" in text and "| inprocess_rtf_compensated | 60 | >= 50x | yes |" in text
    assert "| sweep_scaling_2_workers | 1.8 | >= 1.5x the one-worker throughput (2 cores) | yes |" in text
    assert "One /engine/state message (600 bytes)" in text and "publish 200.0 (as serialized bytes: 30.0;" in text
    assert "| jitter_p99_ms | 30 | <= 1.5 x floor + 1 ms | no |" in text
    assert "| deadline_miss_pct | 20 | < 0.1 % | no |" in text
    assert "| deadline_miss_pct_beyond_floor | 0.05 | < 0.1 % (misses the bare loop beside did not share) | yes |" in text
    assert "/engine/state" in text and "engine 33" in text
    assert "900 chains: p50 20.00, p99 40.00, max 60.00 ms (sum of the five hops' own p99: 55.00 ms)" in text
    assert set(TARGETS) <= set(data)


def test_report_without_graph_figures_marks_them_unmeasured(tmp_path):
    res = _fake()
    del res["graph"]
    res.update(headline(res))
    _, md = write_results(res, tmp_path)
    assert "| lockstep_rtf | None | >= 6x | - |" in md.read_text()


def test_cpu_work_inflation_is_reported_beside_the_graph_cpu(tmp_path):
    res = _fake()
    res["graph"]["realtime"]["cpu_work_inflation"] = 2.0
    res.update(headline(res))
    _, md = write_results(res, tmp_path)
    assert "| cpu_work_inflation | 2 | (reference) | |" in md.read_text()


def test_the_work_probe_times_its_work_alone_and_beside():
    """A real probe process: samples before a given moment are its time alone, those after (past the
    settling time) beside; each a positive CPU time, and their ratio is the inflation."""
    import time

    from tvsim.bench_graph import _work_probe, _work_probe_result

    p = _work_probe()
    time.sleep(0.5)
    split = time.time_ns()
    time.sleep(0.5)
    r = _work_probe_result(p, split, settle_s=0.0)
    assert p.returncode is not None
    alone, beside = r["work_probe_samples"]
    assert alone >= 2 and beside >= 2
    assert r["work_probe_alone_ms"] > 0.0 and r["work_probe_beside_ms"] > 0.0
    assert r["cpu_work_inflation"] == r["work_probe_beside_ms"] / r["work_probe_alone_ms"]
