"""The command-rate feed-forward's rate, as a servo controller derives it from its setpoint stream.

The stroke commands arrive as samples held between updates (one every ``period_s``). The rate is the last
change of the held command over its period, kept until the next sample is due (1.5 periods) and zero after:
a held command that stops changing gives no rate (docs/CONTROL.md).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["CommandRate"]


class CommandRate:
    """The rate [m/s] of a held command stream of ``n`` channels sampled every ``period_s``."""

    def __init__(self, period_s: float, n: int) -> None:
        self.period_s = period_s
        self._last: list[float] | None = None  # the held command
        self._t_change = -math.inf
        self._rate = np.zeros(n)

    def rate(self, t: float, command: np.ndarray) -> np.ndarray:
        """The rate at time ``t`` [s] of the held ``command`` [m].

        Parameters
        ----------
        t : float
            Time [s].
        command : ndarray
            The held commands [m], one per channel.

        Returns
        -------
        ndarray
            The rate [m/s] per channel.
        """
        held = command.tolist()  # a list compare: cheaper than numpy's on a few channels
        if self._last is None:
            self._last = held
        elif held != self._last:
            self._rate = (command - np.array(self._last)) / self.period_s
            self._last, self._t_change = held, t
        elif t - self._t_change > 1.5 * self.period_s - 1e-9:
            self._rate = np.zeros_like(command)
        return self._rate
