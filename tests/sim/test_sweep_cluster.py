"""./tvsim sweep on a real Dask scheduler with two worker processes on localhost, and a worker that dies.

The same sweep gives the same summary.csv on the local pool and through the scheduler; a worker killed
with runs in hand (Dask: the scheduler gives them to the other; the local pool: the runs are retried
once on a new pool) is reported, and no run is lost.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

ROOT = Path(__file__).resolve().parents[2]

DASK = str(Path(sys.executable).parent / "dask")
SPEC = ("name: mc\nscenario: cruise_vector_20\nsamples: {n}\nseed: 5\nmatrix:\n  controller: [baseline, compensated]\n"
        "  duration_s: [1.0]\n  bulk_modulus_pa: {{uniform: [1.0e+9, 1.6e+9]}}\n")
HANG_S = 120.0  # only to catch a hang


def _wait_for(cond, what: str, timeout: float = HANG_S, every: float = 0.05):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        got = cond()
        if got:
            return got
        time.sleep(every)
    raise AssertionError(f"timed out waiting for {what}")


@pytest.fixture
def cluster(tmp_path):
    """A scheduler on 127.0.0.1 and two single-thread workers (no nanny: a killed one stays dead)."""
    sched_file = tmp_path / "scheduler.json"
    procs = [subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(sched_file)], cwd=ROOT, stdout=subprocess.DEVNULL,
                              stderr=(tmp_path / "scheduler.log").open("w"))]
    try:
        address = _wait_for(lambda: sched_file.is_file() and sched_file.stat().st_size > 0
                            and json.loads(sched_file.read_text()).get("address"), "the scheduler file")
        for w in ("w1", "w2"):
            procs.append(subprocess.Popen([DASK, "worker", address, "--nthreads", "1", "--no-nanny", "--host", "127.0.0.1",
                                           "--no-dashboard", "--name", w], cwd=ROOT, stdout=subprocess.DEVNULL,
                                          stderr=(tmp_path / f"{w}.log").open("w")))
        from distributed import Client

        with Client(address, timeout="60s") as c:
            c.wait_for_workers(2, timeout=HANG_S)
            workers = {info["name"]: addr for addr, info in c.scheduler_info()["workers"].items()}
        yield address, {"w1": procs[1], "w2": procs[2]}, workers
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def _sweep(*args: str, env=None) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "tvsim", "sweep", *args, "--json"], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_a_sweep_on_a_dask_cluster_gives_the_local_table_and_survives_a_lost_worker(tmp_path, cluster):
    address, procs, workers = cluster
    spec = tmp_path / "mc.yaml"
    spec.write_text(SPEC.format(n=4))
    local = _sweep(str(spec), "--jobs", "2", "--out", str(tmp_path / "local"))
    out, err = local.communicate(timeout=HANG_S * 2)
    assert local.returncode == 0, err[-2000:]
    assert json.loads(out)["where"] == "2 local worker processes"

    on_dask = _sweep(str(spec), "--scheduler", address, "--out", str(tmp_path / "dask"))
    from distributed import Client

    with Client(address, timeout="60s") as c:  # kill w1 while it holds a run
        _wait_for(lambda: c.processing(workers=[workers["w1"]]).get(workers["w1"]), "a run on w1")
        procs["w1"].kill()
    out, err = on_dask.communicate(timeout=HANG_S * 2)
    assert on_dask.returncode == 0, err[-2000:]
    res = json.loads(out)
    assert res["runs"] == 8 and res["failed"] == 0 and res["where"].startswith(f"Dask scheduler {address}")
    assert f"Dask worker {workers['w1']} left the cluster" in " ".join(err.split())
    assert (tmp_path / "dask" / "summary.csv").read_bytes() == (tmp_path / "local" / "summary.csv").read_bytes()
    for i in range(8):  # each run's file too, its key included
        name = Path("runs") / f"{i:03d}" / "summary.json"
        assert (tmp_path / "dask" / name).read_bytes() == (tmp_path / "local" / name).read_bytes()


def test_a_local_worker_that_dies_is_reported_and_its_runs_retried_once(tmp_path):
    spec = tmp_path / "mc.yaml"
    spec.write_text(SPEC.format(n=6))
    proc = _sweep(str(spec), "--jobs", "2", "--out", str(tmp_path / "out"))
    children = _wait_for(lambda: psutil.Process(proc.pid).children(), "the pool's workers")
    os.kill(children[0].pid, signal.SIGKILL)
    out, err = proc.communicate(timeout=HANG_S * 2)
    assert proc.returncode == 0, err[-2000:]
    res = json.loads(out)
    assert res["runs"] == 12 and res["failed"] == 0
    assert "lost with a worker (BrokenProcessPool" in " ".join(err.split()) and "retrying once" in err


def test_a_scheduler_that_is_not_there_is_one_line(run_cli, tmp_path):
    spec = tmp_path / "mc.yaml"
    spec.write_text(SPEC.format(n=1))
    proc = run_cli("sweep", str(spec), "--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path / "o"), timeout=120)
    assert proc.returncode == 2 and "no Dask scheduler answers there" in proc.stderr and "Traceback" not in proc.stderr
