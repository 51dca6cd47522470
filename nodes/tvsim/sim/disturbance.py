"""The load-induced displacement of the actuators in a run: the paper's "displacement fluctuation".

The paper (section V-C, conclusion 2) reports how far the A8 actuator's output moves because
its load changes during the deflection, under the displacement command it is given. In a
comprehensive run the command moves too, so max |x - x_cmd| mixes that with the lag of
following a moving command. This module separates the two: it replays the run's actuator
commands through the actuator model twice, once with the recorded loads and once with the
loads held at their first value, and returns the difference of the two positions: the
displacement the load change alone causes (same commands, same controller, same
feed-forward).

Replay timing: the signals are rows at the engine rate; at each actuator step the model is
given the last row published before it (sample and hold, as on the bus). Start: at rest at the
run's start positions when known (the in-process runner's trim), else on the first command within
the actuators' stops (the trim starts there, but for an actuator test, whose first command may lie
beyond a stop: scenario actuator_step_50kn).
"""

from __future__ import annotations

import numpy as np

from tvsim.models.hydraulics.bank import ActuatorBank
from tvsim.models.hydraulics.params import CHANNELS, SHI, SLO, ActuatorConfig, pack
from tvsim.sim.scenario import Scenario

__all__ = ["load_induced_deviation", "replay_positions"]


def replay_positions(signals: dict[str, np.ndarray], cfg: ActuatorConfig, sc: Scenario, dt_act_s: float,
                     cmd_period_s: float | None, channels: tuple[int, ...] = (0,), hold_loads: bool = False,
                     start_m: np.ndarray | None = None) -> np.ndarray:
    """Piston positions [m] (rows x channels) of the run's commands replayed through the actuator model.

    With ``hold_loads`` the loads stay at their first value. ``cmd_period_s`` switches on the
    command-rate feed-forward (compensated mode), as in the run. ``start_m`` (all four channels):
    the run's start positions (module docstring).
    """
    from tvsim.sim.steppers import ActuatorStepper

    t = np.asarray(signals["t_s"], dtype=float)
    cmd = np.column_stack([signals[f"stroke_cmd_{c}_m"] for c in CHANNELS])
    load = np.column_stack([signals[f"load_{c}_n"] for c in CHANNELS])
    stops = pack(cfg)
    start = (np.clip(cmd[0], stops[:, SLO], stops[:, SHI]) if start_m is None
             else np.asarray(start_m, dtype=float))  # at rest on the trimmed strokes: the command before the first row
    sel = list(channels)
    x0 = start[sel]
    if t.size < 2:
        return np.tile(x0, (t.size, 1))
    n_act = int(round((t[-1] - t[0]) / dt_act_s)) + 1
    t_act = t[0] + dt_act_s * np.arange(n_act)
    src = np.searchsorted(t, t_act - 1e-9, side="left") - 1  # the last row published before, -1: none yet
    cmd_held = np.where((src < 0)[:, None], start[None], cmd[np.clip(src, 0, t.size - 1)])
    src = np.clip(src, 0, t.size - 1)
    bank = ActuatorBank(cfg, channels)
    stepper = ActuatorStepper(bank, sc, bank.initial_state(x0, load[0, sel]), dt_act_s, cmd_period_s)
    c, f, faults, rates = stepper.inputs_batch(t_act, cmd_held, np.repeat(load[:1], src.size, axis=0) if hold_loads else load[src])
    _, x = bank.run(stepper.state, dt_act_s, c, f, faults, rates)  # one compiled call: the same bits as stepping
    at_rows = np.clip(np.searchsorted(t_act, t + 1e-9, side="right") - 1, 0, n_act - 1)
    return x[at_rows]


def load_induced_deviation(signals: dict[str, np.ndarray], cfg: ActuatorConfig, sc: Scenario, dt_act_s: float,
                           cmd_period_s: float | None, channels: tuple[int, ...] = (0,),
                           logged_is_run: bool = False, start_m: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """x(recorded loads) - x(loads held at t = 0) [m] per channel name, at the signal rows.

    ``logged_is_run``: the signals are the in-process run's own, so with a noiseless sensor the
    logged positions are the first replay bit for bit (a test) and only the held-loads one runs.
    ``start_m``: the run's start positions of the four channels (:func:`replay_positions`).
    """
    args = (signals, cfg, sc, dt_act_s, cmd_period_s, channels)
    if logged_is_run and cfg.sensor.noise_std_m == 0.0:
        x = np.column_stack([signals[f"stroke_{CHANNELS[c]}_m"] for c in channels])
    else:
        x = replay_positions(*args, start_m=start_m)
    diff = x - replay_positions(*args, hold_loads=True, start_m=start_m)
    return {CHANNELS[c]: diff[:, i] for i, c in enumerate(channels)}
