"""All four actuators stepped together: a compiled fixed-step RK3 kernel with substeps.

``ActuatorBank.step(state, dt, commands, loads, faults)`` advances ``dt`` (the bus period,
e.g. 5 ms) in substeps of the configured size (100 us by default; see :func:`stiffness` for
why); ``run`` does n periods, one row of inputs each, in one compiled call. Per substep:
sensor reading -> PID (zero-order hold over the substep) -> RK3 (Kutta's) of [x, v, Pa, Pb, spool,
spool rate, sensor filter] -> end stops and spool limits. Deterministic: the only randomness is the sensor noise, drawn from a generator
seeded by the config and advanced once per period.

Command-rate feed-forward (optional, per channel): the valve current of the commanded
velocity under the present load (:func:`feedforward_current`) is added to the PID output.

Faults (per channel, inputs): supply loss (supply falls to return pressure), stuck spool
(spool frozen where it is), sensor bias [m], sensor freeze (reading held), open feedback wire
(reading at the electrical zero). Each gives its physical behaviour and the FAULT status.
"""

from __future__ import annotations

import math
from dataclasses import field

import numpy as np
from numba import njit

from tvsim.errors import DomainError
from tvsim.models.hydraulics.controller import pid
from tvsim.models.hydraulics.cylinder import chamber_rates, end_stop, piston_accel, relief_flow, stop_reaction
from tvsim.models.hydraulics.params import (
    AA, AB, BETA, CHANNELS, COUL, IBAND, IR, KD, KI, KOR, KP, KREL, LEAK, MASS, PR, PRC, PS, PTR, PVAP, SHI, SLO, UNDER, V0, VISC,
    WD, WS, WV, XMAX, XMIN, ZV, ActuatorConfig, pack,
)
from tvsim.models.hydraulics.sensor import reading, sensor_rate
from tvsim.models.hydraulics.valve import spool_accel, spool_flows
from tvsim.models.record import record

__all__ = ["Faults", "BankState", "ActuatorBank", "STATUS", "stiffness", "whole_substeps"]

STATUS = {"ok": 0, "end_stop": 1, "saturated": 2, "stale_input": 3, "fault": 4}  # = ActuatorChannel.STATUS_*
NX = 7  # x, v, pa, pb, s, sdot, sensor filter


@record
class Faults:
    """Fault inputs per channel (arrays of 4)."""

    supply_loss: tuple[bool, bool, bool, bool] = (False, False, False, False)
    stuck_spool: tuple[bool, bool, bool, bool] = (False, False, False, False)
    sensor_bias_m: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    sensor_freeze: tuple[bool, bool, bool, bool] = (False, False, False, False)
    open_wire: tuple[bool, bool, bool, bool] = (False, False, False, False)

    def any(self) -> np.ndarray:
        """Per channel: any fault active.

        Returns
        -------
        ndarray of bool
            Per channel.
        """
        return np.array([a or b or (c != 0.0) or d or e for a, b, c, d, e in zip(
            self.supply_loss, self.stuck_spool, self.sensor_bias_m, self.sensor_freeze, self.open_wire)])


NO_FAULTS = Faults()


@record
class BankState:
    """State of the four channels (arrays of shape (4,) or (4, NX))."""

    t_s: float
    y: np.ndarray  # (4, NX): x, v, pa, pb, spool, spool rate, sensor filter
    integ: np.ndarray
    dfilt: np.ndarray
    held: np.ndarray  # frozen sensor values
    current_a: np.ndarray
    sensor_m: np.ndarray
    status: np.ndarray  # int per channel
    max_pressure_pa: np.ndarray = field(default_factory=lambda: np.zeros(4))
    stop_substeps: np.ndarray = field(default_factory=lambda: np.zeros(4, dtype=np.int64))  # substeps spent on a stop
    steps: int = 0

    @property
    def position_m(self) -> np.ndarray:
        """Piston positions [m]."""
        return self.y[:, 0]

    @property
    def velocity_m_s(self) -> np.ndarray:
        """Piston velocities [m/s]."""
        return self.y[:, 1]


@njit(cache=True, error_model="numpy")
def _rates(y, i, f_load, prm, ps, stuck, out):
    x, v, pa, pb, s, sdot, sf = y[0], y[1], y[2], y[3], y[4], y[5], y[6]
    qa, qb = spool_flows(s, pa, pb, ps, prm[PR], prm[KOR], prm[UNDER], prm[PTR])
    qa -= relief_flow(pa, prm[PRC], prm[KREL])
    qb -= relief_flow(pb, prm[PRC], prm[KREL])
    dpa, dpb = chamber_rates(x, v, pa, pb, qa, qb, prm[AA], prm[AB], prm[XMIN], prm[XMAX],
                             prm[V0], prm[LEAK], prm[BETA])
    out[0] = v
    # on a stop, a net force into it is taken by the stop (in every RK stage, not only after the step)
    out[1] = stop_reaction(x, v, piston_accel(v, pa, pb, f_load, prm[AA], prm[AB], prm[MASS], prm[VISC], prm[COUL]),
                           prm[SLO], prm[SHI])
    out[2] = dpa
    out[3] = dpb
    if stuck:
        out[4] = 0.0
        out[5] = 0.0
    else:
        out[4] = sdot
        out[5] = spool_accel(s, sdot, i, prm[IR], prm[WV], prm[ZV])
    out[6] = sensor_rate(sf, x, prm[WS])


@njit(cache=True, error_model="numpy")
def feedforward_current(v, f_load, aa, ab, ps, pr, k_or, i_rated):
    """Valve current [A] that gives velocity ``v`` under the load ``f_load`` (module docstring).

    Steady motion: each metering land passes the chamber flow, Aa |v| = K_or s sqrt(drop_A) and
    Ab |v| = K_or s sqrt(drop_B), and the chamber pressures hold the load, pa Aa - pb Ab = -F.
    With u = |v| / (K_or |s|): u^2 (Aa^3 + Ab^3) = ps Aa - pr Ab + F extending (supply -> A),
    ps Ab - pr Aa - F retracting (supply -> B). Past the stall load (u^2 <= 0) it is held at 1 %
    of the no-load value (full opening, the valve saturates anyway).

    Parameters
    ----------
    v : float
        Piston velocity asked for [m/s].
    f_load : float
        Load on the piston [N].
    aa : float
        Cap-side piston area [m^2].
    ab : float
        Rod-side piston area [m^2].
    ps : float
        Supply pressure [Pa].
    pr : float
        Return pressure [Pa].
    k_or : float
        Orifice coefficient of the metering lands [m^3/(s Pa^0.5)] at full opening.
    i_rated : float
        Rated valve current [A].

    Returns
    -------
    float
        Valve current [A].
    """
    den = aa ** 3 + ab ** 3
    if v > 0.0:
        free, load = ps * aa - pr * ab, f_load
    else:
        free, load = ps * ab - pr * aa, -f_load
    u2 = max(free + load, 0.01 * free) / den
    return i_rated * v / (k_or * math.sqrt(u2))


@njit(cache=True, error_model="numpy")
def _kernel(y, integ, dfilt, held, cur, sens, status, pmax, stops, params, cmd, load, n_sub, h,
            supply_loss, stuck, bias, freeze, open_wire, noise, rate):
    k1 = np.empty(NX)
    k2 = np.empty(NX)
    k3 = np.empty(NX)
    tmp = np.empty(NX)
    for ch in range(y.shape[0]):
        prm = params[ch]
        ps = prm[PR] if supply_loss[ch] else prm[PS]
        yc = y[ch]
        sat_any = False
        stop_any = False
        i_ff = 0.0
        if rate[ch] != 0.0:
            i_ff = feedforward_current(rate[ch], load[ch], prm[AA], prm[AB], ps, prm[PR], prm[KOR], prm[IR])
        for k in range(n_sub):
            meas = reading(yc[6], noise[k, ch], bias[ch], freeze[ch], held[ch], open_wire[ch])
            i, integ[ch], dfilt[ch], sat = pid(cmd[ch], meas, integ[ch], dfilt[ch], h, prm[KP], prm[KI],
                                               prm[KD], prm[WD], prm[IBAND], prm[IR], i_ff)
            sat_any = sat_any or sat
            # Kutta's third-order rule: the PID's hold over the substep is first order, so a fourth stage buys
            # no accuracy (docs/ACTUATORS.md: the same error against a 10 us reference as RK4's)
            _rates(yc, i, load[ch], prm, ps, stuck[ch], k1)
            for j in range(NX):
                tmp[j] = yc[j] + 0.5 * h * k1[j]
            _rates(tmp, i, load[ch], prm, ps, stuck[ch], k2)
            for j in range(NX):
                tmp[j] = yc[j] - h * k1[j] + 2.0 * h * k2[j]
            _rates(tmp, i, load[ch], prm, ps, stuck[ch], k3)
            for j in range(NX):
                yc[j] += h / 6.0 * (k1[j] + 4.0 * k2[j] + k3[j])
            yc[0], yc[1], at_stop = end_stop(yc[0], yc[1], prm[SLO], prm[SHI])
            stop_any = stop_any or at_stop
            if at_stop:
                stops[ch] += 1
            yc[2] = max(yc[2], prm[PVAP])  # cavitation floor
            yc[3] = max(yc[3], prm[PVAP])
            if yc[4] > 1.0:  # spool at its stop
                yc[4], yc[5] = 1.0, min(yc[5], 0.0)
            elif yc[4] < -1.0:
                yc[4], yc[5] = -1.0, max(yc[5], 0.0)
            pmax[ch] = max(pmax[ch], yc[2], yc[3])
            cur[ch] = i
            sens[ch] = meas
        if not freeze[ch]:
            held[ch] = sens[ch]
        if supply_loss[ch] or stuck[ch] or bias[ch] != 0.0 or freeze[ch] or open_wire[ch]:
            status[ch] = 4
        elif stop_any:
            status[ch] = 1
        elif sat_any:
            status[ch] = 2
        else:
            status[ch] = 0


@njit(cache=True, error_model="numpy")
def _kernel_run(y, integ, dfilt, held, cur, sens, status, pmax, stops, params, cmds, loads, n_sub, h,
                supply_loss, stuck, bias, freeze, open_wire, noise, rates, x_out):
    """:func:`_kernel` over consecutive bus periods, one row of inputs each; positions after each into ``x_out``."""
    for j in range(cmds.shape[0]):
        _kernel(y, integ, dfilt, held, cur, sens, status, pmax, stops, params, cmds[j], loads[j], n_sub, h,
                supply_loss[j], stuck[j], bias[j], freeze[j], open_wire[j], noise[j], rates[j])
        for ch in range(y.shape[0]):
            x_out[j, ch] = y[ch, 0]


@njit(cache=True)
def _inputs_within(cmd, load, lo, hi) -> bool:
    """Every command and load finite and every load inside [lo, hi] of its channel (one row)."""
    for c in range(cmd.shape[0]):
        if not (math.isfinite(cmd[c]) and lo[c] <= load[c] <= hi[c]):
            return False
    return True


@njit(cache=True)
def _all_finite(a, b) -> bool:
    """Every element of both arrays finite (cheaper than two numpy reductions for a few values)."""
    for x in a.flat:
        if not math.isfinite(x):
            return False
    for x in b.flat:
        if not math.isfinite(x):
            return False
    return True


def whole_substeps(dt_s: float, substep_s: float) -> int | None:
    """How many substeps make ``dt_s``, or None when ``dt_s`` is not a finite, positive whole number of them.

    Parameters
    ----------
    dt_s : float
        The step asked for [s].
    substep_s : float
        The integration substep [s].

    Returns
    -------
    int or None
        The number of substeps (at least 1), or None.
    """
    if not (math.isfinite(dt_s) and dt_s > 0.0):
        return None
    n = round(dt_s / substep_s)
    return n if n >= 1 and abs(n * substep_s - dt_s) <= 1e-9 * dt_s else None


def _working_copy(state: BankState) -> tuple[np.ndarray, ...]:
    """Copies of the state's arrays the kernel advances in place, in its argument order (and BankState's)."""
    return (state.y.copy(), state.integ.copy(), state.dfilt.copy(), state.held.copy(), state.current_a.copy(),
            state.sensor_m.copy(), state.status.copy(), state.max_pressure_pa.copy(), state.stop_substeps.copy())


def stiffness(cfg: ActuatorConfig) -> dict[str, float]:
    """Eigenvalue magnitudes that bound the explicit step [rad/s], and the RK3 margins.

    Oscillatory: the hydraulic resonance at the stiffest position (smallest chamber at the stop),
    w_h = sqrt(beta (Aa^2/Va + Ab^2/Vb) / m), and the valve's poles |w_v|. Real: the orifice
    pressure-flow pole beta K_c / V at full opening near the laminar transition (its largest
    slope), the open relief valve's, the sensor's. A three-stage third-order Runge-Kutta rule is
    stable for |lambda h| < 2.51 on the negative real axis and < sqrt(3) on the imaginary axis.

    Parameters
    ----------
    cfg : ActuatorConfig
        The actuator file.

    Returns
    -------
    dict of str to float
        Eigenvalue magnitudes [rad/s], the largest |lambda h| of each kind and RK3's limits [-].
    """
    h = cfg.integration.substep_s
    out: dict[str, float] = {"substep_s": h}
    worst = osc = real = 0.0
    ws = 2 * math.pi * cfg.sensor.bandwidth_hz
    for ch, name in ((0, "a8"), (2, "a9")):
        t = cfg.of(ch)
        aa, ab = cfg.areas_m2(ch)
        beta = cfg.fluid.bulk_modulus_pa
        stroke = t.end_stops_m[1] - t.end_stops_m[0]
        wh = max(math.sqrt(beta * (aa ** 2 / (t.dead_volume_m3 + aa * s) + ab ** 2 / (t.dead_volume_m3 + ab * (stroke - s)))
                           / t.moving_mass_kg)
                 for s in np.linspace(0.0, stroke, 41))
        k_or = t.valve.rated_flow_m3_s / math.sqrt(0.5 * t.valve.rated_drop_pa)
        kc = k_or * (1.0 + t.valve.underlap) / math.sqrt(cfg.fluid.laminar_transition_pa)
        wp = beta * kc / t.dead_volume_m3
        wv = 2 * math.pi * t.valve.natural_frequency_hz
        wr = beta * cfg.relief.gain_m3_s_pa / t.dead_volume_m3  # open relief valve
        out[f"{name}_hydraulic_rad_s"] = wh
        out[f"{name}_orifice_pole_rad_s"] = wp
        out[f"{name}_valve_rad_s"] = wv
        out[f"{name}_relief_pole_rad_s"] = wr
        worst, osc, real = max(worst, wh, wp, wv, wr, ws), max(osc, wh, wv), max(real, wp, wr, ws)
    out["sensor_pole_rad_s"] = ws
    out["max_abs_eigenvalue_rad_s"] = worst
    out["lambda_h"] = worst * h
    out["lambda_h_oscillatory"] = osc * h
    out["lambda_h_real"] = real * h
    out["rk3_real_limit"] = 2.51
    out["rk3_imaginary_limit"] = math.sqrt(3.0)
    return out


class ActuatorBank:
    """The four nozzle actuators.

    Parameters
    ----------
    cfg : ActuatorConfig
        The validated actuator file.
    channels : sequence of int, optional
        Channels to run (0-3: A8 upper, A8 lower, A9 upper, A9 lower); default all four.
    """

    def __init__(self, cfg: ActuatorConfig, channels: tuple[int, ...] = (0, 1, 2, 3)) -> None:
        self.cfg = cfg
        self.channels = tuple(channels)
        self.names = tuple(CHANNELS[c] for c in self.channels)
        self.params = pack(cfg)[list(self.channels)]
        self.load_range_n = np.array([cfg.load_range_n(c) for c in self.channels])  # (channels, 2): compression, tension
        self._load_lo, self._load_hi = self.load_range_n[:, 0].copy(), self.load_range_n[:, 1].copy()
        self.h = cfg.integration.substep_s
        self._rng = np.random.default_rng(cfg.sensor.seed)
        self._noise_std = cfg.sensor.noise_std_m
        self._no_fault_arrays = None
        self._zero_noise: np.ndarray | None = None
        self._no_fault_rows: dict[int, tuple] = {}
        self._zero_rates = np.zeros((0, 0))  # command-rate feed-forward off (the kernel only reads it)
        self._zero_rate_row = np.zeros(len(self.channels))  # the same for step()'s one row

    def initial_state(self, positions_m=None, loads_n=None) -> BankState:
        """At rest at ``positions_m`` with chamber pressures holding ``loads_n``.

        Parameters
        ----------
        positions_m : array_like, optional
            Piston positions [m] (default: mid-stroke).
        loads_n : array_like, optional
            Loads [N] (default: none).

        Returns
        -------
        BankState
        """
        n = len(self.channels)
        x = np.zeros(n) if positions_m is None else np.asarray(positions_m, dtype=float)
        f = np.zeros(n) if loads_n is None else np.asarray(loads_n, dtype=float)
        prm = self.params
        self._check_loads(f[None], "actuator bank: start load")
        for c in range(n):
            if not prm[c, SLO] <= x[c] <= prm[c, SHI]:
                raise DomainError(f"actuator bank: start position {x[c]:.6g} m of {self.names[c]} is outside its stops "
                                  f"[{prm[c, SLO]:g}, {prm[c, SHI]:g}] m")
        y = np.zeros((n, NX))
        y[:, 0] = x
        # pressures: mid pressure split to balance the load, Pa Aa - Pb Ab = -F
        pm = 0.5 * (prm[:, PS] + prm[:, PR])
        pb = (pm * prm[:, AA] + f) / (prm[:, AA] + prm[:, AB])
        pa = (pb * prm[:, AB] - f) / prm[:, AA]
        y[:, 2] = np.clip(pa, prm[:, PVAP], prm[:, PS])
        y[:, 3] = np.clip(pb, prm[:, PVAP], prm[:, PS])
        y[:, 6] = x
        z = np.zeros(n)
        return BankState(0.0, y, z.copy(), x.copy(), x.copy(), z.copy(), x.copy(), np.zeros(n, dtype=np.int64), np.zeros(n),
                         np.zeros(n, dtype=np.int64), 0)

    def _check_loads(self, loads: np.ndarray, what: str) -> None:
        """Raise a DomainError naming the first load (rows of ``loads``, one per step) outside what its actuator takes."""
        beyond = (loads < self.load_range_n[:, 0]) | (loads > self.load_range_n[:, 1])
        if beyond.any():
            j, c = np.argwhere(beyond)[0]
            lo, hi = self.load_range_n[c]
            raise DomainError(f"{what} {loads[j, c]:.6g} N on {self.names[c]} is outside the range the actuator takes "
                              f"[{lo:.6g}, {hi:.6g}] N (relief full-flow pressure on each chamber)")

    def _fault_arrays(self, faults: Faults):
        if faults is NO_FAULTS and self._no_fault_arrays is not None:
            return self._no_fault_arrays
        sel = list(self.channels)
        arrays = (np.array(faults.supply_loss)[sel], np.array(faults.stuck_spool)[sel],
                  np.array(faults.sensor_bias_m, dtype=float)[sel], np.array(faults.sensor_freeze)[sel],
                  np.array(faults.open_wire)[sel])
        if faults is NO_FAULTS:
            self._no_fault_arrays = arrays
        return arrays

    def _faults_per_step(self, faults, n: int) -> tuple[np.ndarray, ...]:
        """The five fault arrays, one row per step: ``faults`` is one :class:`Faults` for all, or one per step."""
        if not isinstance(faults, Faults) and all(f is NO_FAULTS for f in faults):
            faults = NO_FAULTS
        if faults is NO_FAULTS and n in self._no_fault_rows:
            return self._no_fault_rows[n]
        if isinstance(faults, Faults):
            rows = tuple(np.repeat(a[None], n, axis=0) for a in self._fault_arrays(faults))
            if faults is NO_FAULTS:
                self._no_fault_rows = {n: rows}  # the last run length (1 for a node's steps)
            return rows
        if len(faults) != n:  # a sequence, one per step
            raise DomainError(f"actuator bank run: {len(faults)} fault sets for {n} steps")
        rows = [self._fault_arrays(f) for f in faults]
        return tuple(np.array([r[k] for r in rows]) for k in range(5))

    def run(self, state: BankState, dt_s: float, commands_m, loads_n, faults=NO_FAULTS,
            command_rates_m_s=None) -> tuple[BankState, np.ndarray]:
        """Advance ``n`` bus periods of ``dt_s`` with one row of inputs each, in one compiled call.

        ``commands_m`` and ``loads_n`` have shape (n, channels); ``faults`` is one
        :class:`Faults` or a sequence of n; ``command_rates_m_s`` (n, channels) switches on the
        command-rate feed-forward. Returns the final state and the piston positions [m] after
        each period, shape (n, channels). The same bits as n calls of :meth:`step`.

        Parameters
        ----------
        state : BankState
            The state at the start.
        dt_s : float
            Bus period [s].
        commands_m : array_like
            Commands [m], shape (n, channels).
        loads_n : array_like
            Loads [N], shape (n, channels).
        faults : Faults or sequence of Faults, optional
            Fault inputs (one for all steps, or one per step for :meth:`run`).
        command_rates_m_s : array_like, optional
            Command rates [m/s] for the feed-forward (None: off).

        Returns
        -------
        tuple
            (final state, positions [m] after each period).
        """
        cmd, load = np.atleast_2d(np.asarray(commands_m, dtype=float)), np.atleast_2d(np.asarray(loads_n, dtype=float))
        n_steps, n = cmd.shape[0], len(self.channels)
        if not (math.isfinite(dt_s) and dt_s > 0.0 and _all_finite(cmd, load)):
            raise DomainError(f"actuator bank step: dt {dt_s!r} s, commands {cmd.tolist()} m and loads {load.tolist()} N "
                              "must be finite (dt > 0)")
        if cmd.shape != (n_steps, n) or load.shape != (n_steps, n):
            raise DomainError(f"actuator bank run: commands {cmd.shape} and loads {load.shape} must both be ({n_steps}, {n})")
        self._check_loads(load, "actuator bank step: load")
        n_sub = whole_substeps(dt_s, self.h)
        if n_sub is None:  # else the state would advance another time than asked
            raise DomainError(f"actuator bank step: dt {dt_s!r} s is not a whole number of substeps of {self.h!r} s "
                              "(integration.substep_s)")
        work = _working_copy(state)
        if self._noise_std > 0:
            noise = self._rng.normal(0.0, self._noise_std, (n_steps, n_sub, n))  # the stream n steps draw in turn
        else:
            if self._zero_noise is None or self._zero_noise.shape != (n_steps, n_sub, n):
                self._zero_noise = np.zeros((n_steps, n_sub, n))
            noise = self._zero_noise
        if command_rates_m_s is None:
            if self._zero_rates.shape != (n_steps, n):
                self._zero_rates = np.zeros((n_steps, n))
            rates = self._zero_rates
        else:
            rates = np.asarray(command_rates_m_s, dtype=float).reshape(n_steps, n)
        x_out = np.empty((n_steps, n))
        _kernel_run(*work, self.params, cmd, load, n_sub, self.h, *self._faults_per_step(faults, n_steps), noise, rates, x_out)
        return BankState(state.t_s + n_steps * n_sub * self.h, *work, state.steps + n_steps), x_out

    def step(self, state: BankState, dt_s: float, commands_m, loads_n, faults: Faults = NO_FAULTS,
             command_rates_m_s=None) -> BankState:
        """Advance ``dt_s`` (a whole number of substeps, at least one) and return the new state.

        ``command_rates_m_s`` (per channel, optional) switches on the command-rate feed-forward.

        Parameters
        ----------
        state : BankState
            The state at the start.
        dt_s : float
            Step [s].
        commands_m : array_like
            Stroke commands [m], one per running channel (rows of them for :meth:`run`).
        loads_n : array_like
            Loads on the pistons [N], as the commands.
        faults : Faults, optional
            Fault inputs (one for all steps, or one per step for :meth:`run`).
        command_rates_m_s : array_like, optional
            Command rates [m/s] for the feed-forward (None: off).

        Returns
        -------
        BankState
        """
        cmd, load = np.asarray(commands_m, dtype=float), np.asarray(loads_n, dtype=float)
        n = len(self.channels)
        n_sub = whole_substeps(dt_s, self.h)
        if (n_sub is None or cmd.shape != (n,) or load.shape != (n,) or self._noise_std > 0 or not isinstance(faults, Faults)
                or not _inputs_within(cmd, load, self._load_lo, self._load_hi)):
            rates = None if command_rates_m_s is None else np.asarray(command_rates_m_s, dtype=float)[None]
            return self.run(state, dt_s, cmd[None], load[None], faults, rates)[0]  # run() names what is wrong
        # one period, valid inputs, no noise: the kernel of one row directly (the same bits as run())
        work = _working_copy(state)
        if self._zero_noise is None or self._zero_noise.shape != (1, n_sub, n):
            self._zero_noise = np.zeros((1, n_sub, n))
        rate = self._zero_rate_row if command_rates_m_s is None else np.asarray(command_rates_m_s, dtype=float)
        _kernel(*work, self.params, cmd, load, n_sub, self.h, *self._fault_arrays(faults), self._zero_noise[0], rate)
        return BankState(state.t_s + n_sub * self.h, *work, state.steps + 1)
