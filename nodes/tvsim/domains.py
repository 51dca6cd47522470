"""ROS domain IDs that never collide between parallel runs on one machine.

A run holds an exclusive ``flock`` on ``/tmp/tvsim-ros-domains/<id>.lock`` for as long as it uses
the domain; the lock goes with the process, so a crashed run frees its domain. A process that
inherits ``TVSIM_DOMAIN_HELD=<id>`` (the test suite, a supervisor's children) uses that domain
under its parent's claim. No ROS import.
"""

from __future__ import annotations

import fcntl
import os
from dataclasses import dataclass
from pathlib import Path
from typing import IO

from tvsim.errors import DomainInUse  # re-exported

__all__ = ["DomainClaim", "DomainInUse", "claim", "claim_free", "held_here", "LOCK_DIR"]

LOCK_DIR = Path(os.environ.get("TVSIM_DOMAIN_LOCK_DIR", "/tmp/tvsim-ros-domains"))
HELD_ENV = "TVSIM_DOMAIN_HELD"


@dataclass
class DomainClaim:
    """A held domain; ``release()`` (or the process's exit) frees it."""

    domain: int
    fh: IO | None

    def release(self) -> None:
        if self.fh is not None:
            self.fh.close()
            self.fh = None


def _try(domain: int, ns: str = "") -> IO | None:
    LOCK_DIR.mkdir(parents=True, exist_ok=True)
    fh = open(LOCK_DIR / f"{domain}{'-' + ns if ns else ''}.lock", "w")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        fh.close()
        return None
    fh.write(f"{os.getpid()}\n")
    fh.flush()
    return fh


def held_here(domain: int) -> bool:
    """Whether this process runs under a parent's claim of ``domain``."""
    return os.environ.get(HELD_ENV) == str(domain)


def claim(domain: int, ns: str = "") -> DomainClaim:
    """Hold ``domain`` (in graph namespace ``ns``: two namespaces share a domain apart) for this process (a
    no-op under a parent's claim); DomainInUse if another run has it."""
    if held_here(domain):
        return DomainClaim(domain, None)
    fh = _try(domain, ns)
    if fh is None:
        if ns:
            raise DomainInUse(f"ROS domain {domain} namespace /{ns} is in use by another tvsim run on this machine")
        free = claim_free(domain + 1)
        free.release()
        raise DomainInUse(f"ROS domain {domain} is in use by another tvsim run on this machine "
                          f"({LOCK_DIR / f'{domain}.lock'}); give --domain {free.domain} (free now) or --domain auto")
    return DomainClaim(domain, fh)


def claim_free(start: int = 1, lo: int = 1, hi: int = 101) -> DomainClaim:
    """Hold the first free domain in [lo, hi) from ``start`` on (wrapping round)."""
    n = hi - lo
    for k in range(n):
        d = lo + (start - lo + k) % n
        fh = _try(d)
        if fh is not None:
            return DomainClaim(d, fh)
    raise DomainInUse(f"no free ROS domain in {lo}..{hi - 1} ({LOCK_DIR})")
