"""Test signals and response metrics for the actuators: step sequence, load disturbance, Bode."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tvsim.models.hydraulics.bank import ActuatorBank, BankState

__all__ = ["StepMetrics", "run_profile", "step_metrics", "frequency_response"]


@dataclass(frozen=True)
class StepMetrics:
    """Metrics of the first step of a step sequence (channel of interest)."""

    rise_time_s: float
    settling_time_s: float
    overshoot_pct: float
    steady_error_m: float
    max_chamber_pressure_pa: float
    max_velocity_m_s: float


def run_profile(bank: ActuatorBank, t_end_s: float, dt_s: float, command_fn, load_fn, state: BankState | None = None):
    """Simulate with command_fn(t) -> (4,) and load_fn(t) -> (4,); returns a dict of arrays.

    Parameters
    ----------
    bank : ActuatorBank
        The actuators.
    t_end_s : float
        Duration [s].
    dt_s : float
        Step [s].
    command_fn : callable
        t -> commands [m], shape (4,).
    load_fn : callable
        t -> loads [N], shape (4,).
    state : BankState | None, optional
        Start (default: at rest at the first command and load).

    Returns
    -------
    dict of str to ndarray
        Time histories by name (t_s, cmd_m, x_m, ...).
    """
    n = int(round(t_end_s / dt_s))
    st = state or bank.initial_state(command_fn(0.0), load_fn(0.0))
    keys = ("t_s", "cmd_m", "x_m", "v_m_s", "pa_pa", "pb_pa", "spool", "current_a", "sensor_m", "load_n", "status")
    rec = {k: [] for k in keys}
    for k in range(n):
        t = k * dt_s
        c, f = np.asarray(command_fn(t), dtype=float), np.asarray(load_fn(t), dtype=float)
        st = bank.step(st, dt_s, c, f)
        for key, val in zip(keys, (st.t_s, c, st.y[:, 0], st.y[:, 1], st.y[:, 2], st.y[:, 3], st.y[:, 4],
                                   st.current_a, st.sensor_m, f, st.status)):
            rec[key].append(np.copy(val))
    out = {k: np.array(v) for k, v in rec.items()}
    out["max_pressure_pa"] = st.max_pressure_pa
    return out


def step_metrics(rec: dict, ch: int, t0: float, t1: float, x0: float, x1: float) -> StepMetrics:
    """Metrics of the step from x0 to x1 commanded at t0 and held until t1.

    Parameters
    ----------
    rec : dict
        What :func:`run_profile` returned.
    ch : int
        Channel 0-3 (A8 upper, A8 lower, A9 upper, A9 lower).
    t0 : float
        Time of the step [s].
    t1 : float
        End of the hold [s].
    x0 : float
        Position before [m].
    x1 : float
        Position commanded [m].

    Returns
    -------
    StepMetrics
    """
    t, x = rec["t_s"], rec["x_m"][:, ch]
    win = (t > t0) & (t <= t1)
    tw, xw = t[win], x[win]
    span = x1 - x0
    frac = (xw - x0) / span
    t10 = tw[np.argmax(frac >= 0.1)]
    t90 = tw[np.argmax(frac >= 0.9)]
    outside = np.nonzero(np.abs(xw - x1) > 0.02 * abs(span))[0]
    settle = (tw[outside[-1]] if outside.size else t0) - t0
    over = max(0.0, float(np.max(frac) - 1.0)) * 100.0
    return StepMetrics(float(t90 - t10), float(settle), over, float(abs(xw[-1] - x1)),
                       float(np.max(rec["max_pressure_pa"][ch])), float(np.max(np.abs(rec["v_m_s"][win, ch]))))


def frequency_response(bank: ActuatorBank, ch: int, freqs_hz, amplitude_m: float = 0.001, dt_s: float = 0.001):
    """Closed-loop position response x/x_cmd at each frequency: (gain [-], phase [deg]).

    Parameters
    ----------
    bank : ActuatorBank
        The actuators.
    ch : int
        Channel 0-3 (A8 upper, A8 lower, A9 upper, A9 lower).
    freqs_hz : array_like
        Frequencies [Hz].
    amplitude_m : float, optional
        Amplitude of the sine command [m].
    dt_s : float, optional
        Step [s].

    Returns
    -------
    tuple of ndarray
        (gain [-], phase [deg]) at each frequency.
    """
    gains, phases = [], []
    for f in freqs_hz:
        periods_settle, periods_meas = 2, 4
        t_end = (periods_settle + periods_meas) / f
        cmd = lambda t, f=f: np.full(len(bank.channels), amplitude_m * math.sin(2 * math.pi * f * t))  # noqa: E731
        step = max(1, math.floor(min(dt_s, 1.0 / (40 * f)) / bank.h + 1e-9)) * bank.h  # whole substeps, >= 40 a period
        rec = run_profile(bank, t_end, step, cmd, lambda t: np.zeros(len(bank.channels)))
        t = rec["t_s"]
        m = t > periods_settle / f
        ref = np.exp(-2j * math.pi * f * t[m])
        xc = np.sum(rec["cmd_m"][m, ch] * ref)
        xr = np.sum(rec["x_m"][m, ch] * ref)
        h = xr / xc
        gains.append(abs(h))
        phases.append(math.degrees(math.atan2(h.imag, h.real)))
    return np.array(gains), np.array(phases)
