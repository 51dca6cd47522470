"""A node process beside a probe process (real processes, real DDS): for the tests that talk to one node through
its ROS services."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def probe_a_node(node_args: list[str], probe: str, env: dict, timeout_s: float = 300.0) -> tuple[dict, str]:
    """Start ``python -m tvsim NODE_ARGS``, run the Python ``probe`` (it prints one JSON line last) beside it,
    stop the node with SIGINT. Returns (the probe's JSON, the node's output)."""
    node = subprocess.Popen([sys.executable, "-m", "tvsim", *node_args], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        done = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, env=env, capture_output=True, text=True, timeout=timeout_s)
        assert done.returncode == 0, done.stderr[-2000:]
        out = json.loads(done.stdout.strip().splitlines()[-1])
    finally:
        node.send_signal(signal.SIGINT)
        try:
            log = node.communicate(timeout=60)[0]
        except subprocess.TimeoutExpired:
            node.kill()
            log = node.communicate()[0]
    return out, log
