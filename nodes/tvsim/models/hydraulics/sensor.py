"""LVDT position sensor: first-order bandwidth, optional seeded noise, bias/freeze/open-wire faults."""

from __future__ import annotations

from numba import njit

__all__ = ["sensor_rate", "reading"]


@njit(cache=True, error_model="numpy")
def sensor_rate(filtered: float, x: float, ws: float) -> float:
    """d(filtered)/dt of the first-order sensor [m/s].

    Parameters
    ----------
    filtered : float
        The sensor's filtered state [m].
    x : float
        Piston position [m].
    ws : float
        Sensor bandwidth [rad/s].

    Returns
    -------
    float
        [m/s].
    """
    return ws * (x - filtered)


@njit(cache=True, error_model="numpy")
def reading(filtered: float, noise: float, bias: float, frozen: bool, held: float, open_wire: bool) -> float:
    """The value the controller sees [m]: open wire reads the electrical zero (mid-stroke).

    Parameters
    ----------
    filtered : float
        The sensor's filtered state [m].
    noise : float
        Noise sample [m].
    bias : float
        Bias fault [m].
    frozen : bool
        Sensor frozen (a fault).
    held : float
        The value it froze at [m].
    open_wire : bool
        Open-wire fault.

    Returns
    -------
    float
        The reading [m].
    """
    if open_wire:
        return 0.0
    if frozen:
        return held
    return filtered + noise + bias
