"""A flow station: mass flow, total temperature and pressure, fuel-air ratio, enthalpy.

The engine's element functions are compiled (numba) and take and return :class:`FlowStation`
tuples, so the whole off-design cycle runs as one compiled call (:mod:`cycle`). Compiled code
cannot call the methods of a tuple class: it uses :func:`split`, :func:`at_pt` and
:func:`air_flow`, which the methods ``with_w``, ``with_pt`` and ``w_air`` call in turn.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from typing import NamedTuple

from numba import njit

from tvsim.models.gas.thermo import k_h, k_t_from_h

__all__ = ["FlowStation", "Stations", "station", "mix", "corrected_flow", "split", "at_pt", "air_flow", "P_STD", "T_STD"]

P_STD = 101325.0  # Pa, corrected-flow reference
T_STD = 288.15  # K


class FlowStation(NamedTuple):
    """Total state of a stream. ``far`` is the fuel-air ratio of its products [-]."""

    w: float  # mass flow [kg/s]
    tt: float  # total temperature [K]
    pt: float  # total pressure [Pa]
    far: float  # fuel-air ratio [-]
    h: float  # total specific enthalpy [J/kg]

    def with_w(self, w: float) -> "FlowStation":
        """The same stream state at mass flow ``w`` (a split or a bleed) [kg/s].

        Parameters
        ----------
        w : float
            Mass flow [kg/s].

        Returns
        -------
        FlowStation
        """
        return split(self, float(w))

    def with_pt(self, pt: float) -> "FlowStation":
        """The same stream at total pressure ``pt`` (after a loss) [Pa].

        Parameters
        ----------
        pt : float
            Total pressure [Pa].

        Returns
        -------
        FlowStation
        """
        return at_pt(self, float(pt))

    @property
    def w_air(self) -> float:
        """Air part of the mass flow [kg/s]."""
        return air_flow(self)


@njit(cache=True)
def split(fs: FlowStation, w: float) -> FlowStation:
    """The same stream state at mass flow ``w``: ``fs.with_w(w)``, callable from compiled code.

    Parameters
    ----------
    fs : FlowStation
        The stream.
    w : float
        Mass flow [kg/s].

    Returns
    -------
    FlowStation
    """
    return FlowStation(w, fs.tt, fs.pt, fs.far, fs.h)


@njit(cache=True)
def at_pt(fs: FlowStation, pt: float) -> FlowStation:
    """The same stream at total pressure ``pt``: ``fs.with_pt(pt)``, callable from compiled code.

    Parameters
    ----------
    fs : FlowStation
        The stream.
    pt : float
        Total pressure [Pa].

    Returns
    -------
    FlowStation
    """
    return FlowStation(fs.w, fs.tt, pt, fs.far, fs.h)


@njit(cache=True)
def air_flow(fs: FlowStation) -> float:
    """Air part of the mass flow, ``fs.w_air``, callable from compiled code [kg/s].

    Parameters
    ----------
    fs : FlowStation
        The stream.

    Returns
    -------
    float
        Air mass flow [kg/s].
    """
    return fs.w / (1.0 + fs.far)


@njit(cache=True)
def station(w: float, tt: float, pt: float, far: float = 0.0) -> FlowStation:
    """A station from W, Tt, Pt and far (enthalpy from the gas model).

    Parameters
    ----------
    w : float
        Mass flow [kg/s].
    tt : float
        Total temperature [K].
    pt : float
        Total pressure [Pa].
    far : float, optional
        Fuel-air ratio [-].

    Returns
    -------
    FlowStation
    """
    return FlowStation(w, tt, pt, far, k_h(tt, far))


@njit(cache=True)
def mix(a: FlowStation, b: FlowStation) -> FlowStation:
    """Adiabatic mixing of two streams (energy and species balance); Pt is a's.

    Parameters
    ----------
    a : FlowStation
        The first stream (its total pressure is kept).
    b : FlowStation
        The second stream.

    Returns
    -------
    FlowStation
        The mixed stream.
    """
    w = a.w + b.w
    wa = air_flow(a) + air_flow(b)
    far = (w - wa) / wa
    h = (a.w * a.h + b.w * b.h) / w
    tt = k_t_from_h(h, far, (a.w * a.tt + b.w * b.tt) / w)
    return FlowStation(w, tt, a.pt, far, h)


@njit(cache=True)
def corrected_flow(fs: FlowStation) -> float:
    """W sqrt(Tt/288.15 K) / (Pt/101325 Pa) [kg/s].

    Parameters
    ----------
    fs : FlowStation
        The stream.

    Returns
    -------
    float
        Corrected mass flow [kg/s].
    """
    return fs.w * math.sqrt(fs.tt / T_STD) / (fs.pt / P_STD)


class Stations(Mapping):
    """Flow stations by name, kept as rows of numbers and made into :class:`FlowStation` when one is asked
    for: a transient step reads its stations as columns (:meth:`columns`), only a few by name.

    Parameters
    ----------
    names : tuple[str, ...]
        The station names, in row order.
    rows : list of list of float
        One row per station, FlowStation's fields in order.
    """

    __slots__ = ("_names", "_rows", "_made")

    def __init__(self, names: tuple[str, ...], rows: list) -> None:
        self._names, self._rows, self._made = names, rows, {}

    def __getitem__(self, name: str) -> FlowStation:
        fs = self._made.get(name)
        if fs is None:
            try:
                i = self._names.index(name)
            except ValueError:
                raise KeyError(name) from None
            fs = self._made[name] = FlowStation._make(self._rows[i])
        return fs

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)

    def __repr__(self) -> str:
        return f"Stations({dict(self)!r})"

    def columns(self, names: tuple[str, ...]) -> tuple[tuple[float, ...], ...]:
        """The stations ``names`` as columns.

        Parameters
        ----------
        names : tuple[str, ...]
            Station names, in the order wanted.

        Returns
        -------
        tuple of tuple of float
            One tuple per FlowStation field (w, tt, pt, far, h), the stations in ``names`` order.
        """
        rows = self._rows if names == self._names else [self._rows[self._names.index(n)] for n in names]
        return tuple(zip(*rows))
