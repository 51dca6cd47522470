"""Where the runs of a sweep go: the local process pool, or a Dask distributed cluster.

Both take the same function (:func:`tvsim.sweep.run_one.run_one`) and give its results, so a sweep
gives the same table on either. A run whose worker fails (a process that dies, a worker the
scheduler gives up on) is reported and retried once (:func:`execute`); a run that raises inside
the model is a row with its error, not a worker failure.
"""

from __future__ import annotations

import concurrent.futures as cf
from typing import Callable, Iterable, Iterator, Protocol

from tvsim.errors import TvsimError
from tvsim.sweep.keys import code_revision
from tvsim.sweep.run_one import run_one

__all__ = ["Backend", "LocalPool", "DaskCluster", "SweepError", "execute"]

Report = Callable[[str], None]


class SweepError(TvsimError, RuntimeError):
    """A sweep cannot start: no scheduler at the address, no worker, workers running other code."""

    exit_code = 2


class Backend(Protocol):
    """Runs a function on workers."""

    def submit(self, fn: Callable, *args, name: str) -> object:
        """Start ``fn(*args)``; a future with ``result()``."""

    def completed(self, futures: list) -> Iterator:
        """The futures as they finish."""

    def recover(self) -> None:
        """Make the backend usable again after workers failed (before the retry)."""

    def close(self) -> None:
        """Release the workers."""

    def describe(self) -> str:
        """One line: where the runs went."""


class LocalPool:
    """``jobs`` worker processes on this machine (concurrent.futures)."""

    def __init__(self, jobs: int) -> None:
        self.jobs = jobs
        self._pool = cf.ProcessPoolExecutor(max_workers=jobs)

    def submit(self, fn: Callable, *args, name: str) -> cf.Future:
        return self._pool.submit(fn, *args)

    def completed(self, futures: list) -> Iterator[cf.Future]:
        return cf.as_completed(futures)

    def recover(self) -> None:
        """A pool whose worker died is broken for good: a new one."""
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = cf.ProcessPoolExecutor(max_workers=self.jobs)

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)

    def describe(self) -> str:
        return f"{self.jobs} local worker process{'es' if self.jobs > 1 else ''}"


class DaskCluster:
    """The workers of a Dask distributed scheduler at ``address`` (``tcp://HOST:PORT``).

    At connection (within ``connect_s``): at least one worker within ``wait_s``, and every worker running this code
    revision (:func:`tvsim.sweep.keys.code_revision`), or a :class:`SweepError` that says which.
    A worker that leaves with runs in hand is reported; the scheduler gives them to another.
    """

    def __init__(self, address: str, report: Report, connect_s: float = 10.0, wait_s: float = 30.0) -> None:
        from distributed import Client

        self.address = address
        self._report = report
        try:
            self.client = Client(address, timeout=f"{connect_s:g}s", set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            raise SweepError(f"--scheduler {address}: no Dask scheduler answers there ({type(exc).__name__}: {exc}); "
                             "start one with ./tvsim exec dask scheduler (docs/SWEEPS.md)") from None
        try:
            self._check_workers(wait_s)
        except SweepError:
            self.client.close()
            raise
        self.client.subscribe_topic("all", self._on_event)

    def _check_workers(self, wait_s: float) -> None:
        try:
            self.client.wait_for_workers(1, timeout=wait_s)
        except TimeoutError:
            raise SweepError(f"--scheduler {self.address}: no worker joined within {wait_s:g} s; start them with "
                             f"./tvsim exec dask worker {self.address}") from None
        try:
            revs = self.client.run(code_revision)
        except Exception as exc:  # noqa: BLE001 - a worker that cannot import tvsim raises whatever its import raised
            raise SweepError(f"--scheduler {self.address}: the workers cannot run tvsim ({type(exc).__name__}: {exc}); "
                             f"start them from a tvsim checkout with ./tvsim exec dask worker {self.address}") from None
        mine = code_revision()
        other = {w: r for w, r in revs.items() if r != mine}
        if other:
            w, r = next(iter(other.items()))
            raise SweepError(f"--scheduler {self.address}: worker {w} runs tvsim code {r}, this checkout {mine} "
                             f"({len(other)} of {len(revs)} workers differ); start them from this checkout")

    def _on_event(self, event) -> None:
        msg = event[1] if isinstance(event, tuple) and len(event) == 2 else {}
        if isinstance(msg, dict) and msg.get("action") == "remove-worker" and not msg.get("expected"):
            runs = sorted(str(k) for k in msg.get("processing-tasks", ()))
            self._report(f"sweep: Dask worker {msg.get('worker')} left the cluster"
                         + (f" with {', '.join(runs)} in hand; the scheduler gives them to another worker" if runs else ""))

    def submit(self, fn: Callable, *args, name: str):
        return self.client.submit(fn, *args, key=name, pure=False)

    def completed(self, futures: list) -> Iterator:
        from distributed import as_completed

        return iter(as_completed(futures, loop=self.client.loop))

    def recover(self) -> None:
        pass  # the scheduler replaces lost workers' tasks itself

    def close(self) -> None:
        self.client.close()

    def describe(self) -> str:
        n = len(self.client.scheduler_info().get("workers", {}))
        return f"Dask scheduler {self.address} ({n} worker{'s' if n != 1 else ''})"


def execute(backend: Backend, spec, runs: Iterable[tuple[int, dict]], report: Report,
            progress: Callable[[], None] = lambda: None, names: dict[int, str] | None = None) -> dict[int, tuple[dict, dict]]:
    """Run ``runs`` (index, overrides) on ``backend``; index -> (overrides, summary).

    ``names`` gives each run its task name (a Dask key: the same name is the same result, so it
    carries the run's key, :func:`tvsim.sweep.keys.run_key`). A run whose worker failed is reported
    and retried once; failing again, it is a row with the error.
    """
    names = names or {}
    results: dict[int, tuple[dict, dict]] = {}
    todo = list(runs)
    for attempt in (0, 1):
        tag = "" if attempt == 0 else "-retry"
        futs = {backend.submit(run_one, spec, ov, name=names.get(i, f"run-{i:03d}") + tag): (i, ov) for i, ov in todo}
        failed: list[tuple[int, dict, BaseException]] = []
        for fut in backend.completed(list(futs)):
            i, ov = futs[fut]
            try:
                results[i] = fut.result()
            except Exception as exc:  # noqa: BLE001 - the worker failed, not the model (run_one keeps those)
                failed.append((i, ov, exc))
                continue
            progress()
        if not failed:
            break
        first = failed[0][2]
        which = ", ".join(f"run {i}" for i, _, _ in sorted(failed, key=lambda f: f[0]))
        if attempt == 0:
            report(f"sweep: {which} lost with a worker ({type(first).__name__}: {first}); retrying once")
            backend.recover()
            todo = [(i, ov) for i, ov, _ in failed]
        else:
            report(f"sweep: {which} failed again on retry ({type(first).__name__}: {first}); each is a row with the error")
            for i, ov, exc in failed:
                results[i] = (ov, {"error": f"worker failed twice: {type(exc).__name__}: {exc}"})
                progress()
    return results
