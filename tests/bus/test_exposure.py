"""Asking to listen wider (issue 28): --rerun-bind exposes the live stream with a warning and the real URLs;
--secure is refused with one line where Fast DDS has no DDS-Security plugins."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from listening import bound_sockets

from tvsim.bus.security import AUTH_PLUGIN, has_security_plugins

ROOT = Path(__file__).resolve().parents[2]
HANG_S = 120.0


def test_rerun_bind_serves_on_the_address_asked_for_with_a_warning(ros_env):
    proc = subprocess.Popen([sys.executable, "-m", "tvsim", "record", "--rerun-bind", "0.0.0.0"], cwd=ROOT, env=ros_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines: list[str] = []
    try:
        end = time.monotonic() + HANG_S
        while time.monotonic() < end and not any("web viewer at" in ln for ln in lines):
            line = proc.stdout.readline()
            if not line:
                break
            lines.append(line)
        socks = bound_sockets(proc.pid)
    finally:
        proc.send_signal(signal.SIGINT)
        rest = proc.communicate(timeout=HANG_S)[0]
    out = "".join(lines) + rest
    grpc = re.search(r"rerun --connect rerun\+http://[^:/]+:(\d+)/proxy", out)
    web = re.search(r"web viewer at http://[^:/]+:(\d+)/", out)
    assert grpc and web, out[-2000:]
    assert "WARNING: serving on 0.0.0.0" in out and "anyone who reaches this host there can watch the run" in out
    listening = {(s.ip, s.port) for s in socks if s.proto == "tcp"}
    assert {("0.0.0.0", int(grpc.group(1))), ("0.0.0.0", int(web.group(1)))} <= listening, (listening, out[-2000:])


@pytest.mark.parametrize("args, words", [
    (["run", "cruise_vector_20", "--secure", "."], "is built without the DDS-Security plugins (no DDS:Auth:PKI-DH)"),
    (["node", "engine", "--secure", "."], "is built without the DDS-Security plugins (no DDS:Auth:PKI-DH)"),
    (["run", "cruise_vector_20", "--rerun-bind", "rig-net"], "expected an IP address of this host"),
])
def test_what_cannot_be_exposed_is_one_line(run_cli, args, words):
    proc = run_cli(*args)
    assert proc.returncode in (2, 3) and words in proc.stderr and "Traceback" not in proc.stderr, proc.stderr[-2000:]


def test_the_security_check_reads_the_library_it_names(tmp_path):
    """The plugin check finds the plugin's class id anywhere in the file, across the reader's 1 MiB blocks."""
    lib = tmp_path / "libfastrtps.so.2.14"
    lib.write_bytes(b"\0" * ((1 << 20) - 5) + AUTH_PLUGIN + b"\0" * 100)
    assert has_security_plugins(lib)
    lib.write_bytes(b"\0" * (1 << 21) + b"DDS:Auth:")
    assert not has_security_plugins(lib)
    assert not has_security_plugins(Path(sys.prefix) / "lib" / "libfastrtps.so.2.14")  # the wheels' own, as issue 28 found
