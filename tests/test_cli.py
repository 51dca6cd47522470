"""The command line and the bootstrap: doctor, help, errors, and no rebuild on a second call."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_doctor_reports_current_build(run_cli):
    proc = run_cli("doctor", "--json", check_rc=0)
    report = json.loads(proc.stdout)
    assert report["problems"] == []
    facts = report["facts"]
    assert facts["tvsim_msgs build"].startswith("current")
    assert facts["RMW_IMPLEMENTATION"] == "rmw_fastrtps_cpp"
    assert facts["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert facts["python"].startswith("CPython 3.11")


def test_help_has_examples(run_cli):
    top = run_cli("--help", check_rc=0).stdout
    assert "Examples" in top and "doctor" in top and "icd" in top
    assert "./tvsim icd --out" in run_cli("icd", "--help", check_rc=0).stdout


def test_help_shows_the_units_in_brackets(run_cli):
    """rich would take [m], [deg], [s] for markup and drop them; every command's help is escaped at registration."""
    loads = run_cli("loads", "--help", check_rc=0, env={**os.environ, "COLUMNS": "200"}).stdout
    assert "Altitude [m]." in loads and "Power-lever angle [deg]." in loads
    euler = run_cli("euler", "--help", check_rc=0, env={**os.environ, "COLUMNS": "200"}).stdout
    assert "Altitude [m]." in euler  # an option object shared with loads, escaped once
    step = run_cli("actuator", "step", "--help", check_rc=0, env={**os.environ, "COLUMNS": "200"}).stdout
    assert "Hold time of each step [s]." in step


def test_bad_cli_argument_is_a_usage_error(run_cli):
    proc = run_cli("bus-probe", "--timeout", "-3")
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and "timeout" in proc.stderr.lower()
    proc = run_cli("no-such-command")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr


@pytest.mark.parametrize("args, words", [
    (("actuator", "step", "--load-n", "1e12"), ("./tvsim actuator step:", "--load-n", "[-327849, 260105] N", "(got 1e+12)")),
    (("actuator", "step", "--start-m", "0.5"), ("--start-m", "[-0.075, 0.075] m", "(got 0.5)")),
    (("steady", "--alt", "0", "--mach", "0", "--wf", "1e6"), ("./tvsim steady:", "--wf", "within [0, 5] kg/s", "(got 1e6)")),
    (("steady", "--alt", "0", "--mach", "0", "--nh", "1e9"), ("--nh", "within [0, 20000] rpm", "(got 1e9)")),
    (("steady", "--alt", "0", "--mach", "0", "--t41", "1e5"), ("--t41", "within [500, 2400] K", "(got 1e5)")),
    (("steady", "--alt", "0", "--mach", "0", "--pla", "70", "--a8", "50"), ("--a8", "within [0.01, 1] m^2", "(got 50)")),
    (("engine-transient", "--fuel-ramp", "0:1e6,1:2"), ("./tvsim engine-transient:", "--fuel-ramp", "[0, 5] kg/s", "0:1e6,1:2")),
    (("loads", "--alt", "0", "--mach=5", "--pla", "70"), ("./tvsim loads:", "--mach", "within [0, 2.5]", "(got 5)")),
    (("run", "cruise_vector_20", "--duration", "1e9"), ("./tvsim run:", "--duration", "(got 1e9)")),
])
def test_an_option_outside_its_physical_range_is_one_line_naming_it(run_cli, args, words):
    """Outside its range: exit 2, one line naming the command as typed, the option, its range and the value."""
    proc = run_cli(*args)
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])


def test_a_load_beyond_stall_gives_a_bounded_physical_answer(run_cli):
    """The issue's case, inside the range: 250 kN of tension (beyond the 205 kN retracting stall) drives the
    piston onto its stop; the chamber pressures stay near the relief valves' setting, not 1e14 Pa."""
    proc = run_cli("actuator", "step", "--load-n", "250000", "--json", check_rc=0)
    d = json.loads(proc.stdout)
    assert d["max_chamber_pressure_pa"] < 1.25 * 34.5e6 and d["steady_error_m"] == pytest.approx(0.075, abs=1e-6)


def test_second_bootstrap_call_rebuilds_nothing():
    proc = subprocess.run(["bash", str(ROOT / "tvsim"), "exec", "true"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "[tvsim] step" not in proc.stderr, proc.stderr
