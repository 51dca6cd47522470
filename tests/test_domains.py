"""ROS domains never collide between parallel runs: a run holds its domain, a second is refused."""

from __future__ import annotations

import os

from tvsim.domains import HELD_ENV, DomainInUse, claim, claim_free


def test_a_held_domain_is_refused_to_a_second_run_with_a_free_one_named(run_cli):
    c = claim_free(1 + (os.getpid() + 37) % 100)
    try:
        env = {k: v for k, v in os.environ.items() if k != HELD_ENV}
        env["ROS_DOMAIN_ID"] = str(c.domain)
        proc = run_cli("run", "cruise_vector_20", "--no-record", "--quiet", env=env)
        assert proc.returncode == 2, proc.stderr[-2000:]
        assert f"ROS domain {c.domain} is in use by another tvsim run" in proc.stderr and "--domain auto" in proc.stderr
        assert "Traceback" not in proc.stderr
        other = claim_free(c.domain)
        try:
            assert other.domain != c.domain
        finally:
            other.release()
    finally:
        c.release()


def test_a_released_domain_is_free_again_and_a_parent_claim_is_honoured(monkeypatch):
    c = claim_free(1 + (os.getpid() + 61) % 100)
    d = c.domain
    try:
        try:
            claim(d)
            raise AssertionError("claimed a held domain")
        except DomainInUse as exc:
            assert f"ROS domain {d} is in use" in str(exc)
        monkeypatch.setenv(HELD_ENV, str(d))
        assert claim(d).fh is None  # under the parent's claim: nothing to take
    finally:
        c.release()
    monkeypatch.delenv(HELD_ENV)
    again = claim(d)
    assert again.fh is not None
    again.release()
