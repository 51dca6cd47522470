"""Compressor and turbine maps: published tables, scaled at the design point.

The tables are pyCycle's NPSS-style maps (``config/maps/*.json``, Apache-2.0, provenance in
``config/maps/README.md``), read by tvsim/loaders.py and made a :class:`MapTable` by :func:`map_from_dict`. One alpha
slice is used (compressors alpha = 0, turbines alpha = 1, the maps' design slices).

Coordinates: a compressor is addressed by (corrected speed on the map's axis, Z); Z in [0, 1]
spans the R-line axis (Z = 0 the lowest R-line = the stall line side, 1 the choke side),
so Z is the paper's "pressure-ratio coefficient". A turbine is addressed by (corrected speed
in map percent, Z) with Z spanning the map's pressure-ratio axis.

Interpolation is bilinear (linear in both axes, continuous, as pyCycle's default
``slinear``). Off the map: the coordinates are clamped to the grid edge, the lookup is
flagged (``off_map`` True) and a counter on the map instance is raised; never NaN.

Scaling (design point): PR = s_pr (PR_map - 1) + 1, W = s_w W_map, eff = s_eff eff_map,
speed_map = s_n * N_rel / sqrt(Tt/Tt_des), so the design point sits on the map's design
coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

__all__ = ["MapTable", "CompressorMap", "TurbineMap", "map_from_dict", "MapLookup", "k_compressor_lookup",
           "k_turbine_lookup", "k_surge_margin"]


@dataclass(frozen=True)
class MapTable:
    """One map slice: tables indexed [speed][third axis]."""

    name: str
    kind: str  # "compressor" | "turbine"
    speed: tuple[float, ...]
    third: tuple[float, ...]  # R-line (compressor) or PR (turbine)
    flow: tuple[tuple[float, ...], ...]  # Wc (compressor) or Wp (turbine), map units
    eff: tuple[tuple[float, ...], ...]
    pr: tuple[tuple[float, ...], ...] | None  # compressors only
    design_speed: float
    design_third: float
    source: str


def map_from_dict(d: dict) -> MapTable:
    """The design alpha slice of one map in the format of ``config/maps/*.json`` (config/maps/README.md;
    tvsim/loaders.py reads the files).

    Parameters
    ----------
    d : dict
        One map file's content (parsed JSON).

    Returns
    -------
    MapTable
    """
    axes = d["axes"]
    k = 0  # design alpha slice: compressors alpha=0 (index 0), turbines alpha=1 (index 0)
    speed, third = tuple(axes[1]["values"]), tuple(axes[2]["values"])
    t = d["tables"]
    flow_key = "Wc" if d["kind"] == "compressor" else "Wp"
    defaults = d["defaults"]
    speed_key, third_key = axes[1]["name"], axes[2]["name"]
    src = d["source"]
    return MapTable(
        name=d["name"],
        kind=d["kind"],
        speed=speed,
        third=third,
        flow=tuple(tuple(r) for r in t[flow_key][k]),
        eff=tuple(tuple(r) for r in t["eff"][k]),
        pr=tuple(tuple(r) for r in t["PR"][k]) if "PR" in t else None,
        design_speed=float(defaults[speed_key]),
        design_third=float(defaults[third_key]),
        source=f"{src['repository']} {src['path']} @ {src['commit'][:10]} ({src['license']})",
    )


@njit("Tuple((int64, float64, boolean))(float64[::1], float64)", cache=True)
def _k_locate(axis, x: float):
    """Cell index and fraction of x on an axis, clamped; third item True if clamped."""
    lo, hi = axis[0], axis[-1]
    clamped = x < lo or x > hi
    x = min(max(x, lo), hi)
    i = min(max(np.searchsorted(axis, x, side="right") - 1, 0), axis.size - 2)
    return i, (x - axis[i]) / (axis[i + 1] - axis[i]), clamped


@njit("Tuple((float64, float64, float64, boolean))(float64[::1], float64[::1], float64[:, :, ::1], float64, float64)",
      cache=True)
def _k_lookup(speed, third, tabs, x_speed: float, x_third: float):
    """Bilinear values of the three tables ``tabs`` at (speed, third-axis value), clamped; and whether it was.

    The per-evaluation hot path of the engine (four or five lookups per cycle evaluation),
    compiled (numba); the design-point scaling uses it too.
    """
    i, fi, c1 = _k_locate(speed, x_speed)
    j, fj, c2 = _k_locate(third, x_third)
    out = np.empty(3)
    for k in range(3):
        t = tabs[k]
        a = t[i, j] + fj * (t[i, j + 1] - t[i, j])
        b = t[i + 1, j] + fj * (t[i + 1, j + 1] - t[i + 1, j])
        out[k] = a + fi * (b - a)
    return out[0], out[1], out[2], c1 or c2


def _table_arrays(t: MapTable) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(speed axis, third axis, (flow, pr or eff, eff) tables) of a map slice, as the kernel takes them."""
    tabs = (t.flow, t.pr, t.eff) if t.pr is not None else (t.flow, t.eff, t.eff)
    return (np.ascontiguousarray(t.speed, dtype=float), np.ascontiguousarray(t.third, dtype=float),
            np.ascontiguousarray(tabs, dtype=float))


def _at_design(t: MapTable) -> tuple[float, float, float]:
    """The unscaled (flow, pr or eff, eff) at the map's design coordinates."""
    v0, v1, v2, _ = _k_lookup(*_table_arrays(t), float(t.design_speed), float(t.design_third))
    return v0, v1, v2


@njit(cache=True)
def k_compressor_lookup(m, n_corr_rel: float, z: float):
    """(corrected flow, PR, eff, clamped) of a scaled compressor map ``m`` (``_ScaledMap.kernel_args``).

    Parameters
    ----------
    m : tuple
        The scaled map's kernel arguments.
    n_corr_rel : float
        Relative corrected speed [-].
    z : float
        The map's third-axis coefficient (R-line), 0 at the stall line [-].

    Returns
    -------
    tuple
        (corrected flow [kg/s], PR [-], efficiency [-], clamped).
    """
    speed, third, tabs, s_flow, s_pr, s_eff, s_n = m
    flow, pr, eff, off = _k_lookup(speed, third, tabs, n_corr_rel * s_n, third[0] + z * (third[-1] - third[0]))
    return s_flow * flow, 1.0 + s_pr * (pr - 1.0), s_eff * eff, off


@njit(cache=True)
def k_turbine_lookup(m, n_corr_rel: float, z: float):
    """(flow parameter, PR, eff, clamped) of a scaled turbine map ``m`` (``_ScaledMap.kernel_args``).

    Parameters
    ----------
    m : tuple
        The scaled map's kernel arguments.
    n_corr_rel : float
        Relative corrected speed [-].
    z : float
        The map's third-axis coefficient [-].

    Returns
    -------
    tuple
        (flow parameter, PR [-], efficiency [-], clamped).
    """
    speed, third, tabs, s_flow, s_pr, s_eff, s_n = m
    pr_map = third[0] + z * (third[-1] - third[0])
    flow, eff, _, off = _k_lookup(speed, third, tabs, n_corr_rel * s_n, pr_map)
    return s_flow * flow, 1.0 + s_pr * (min(max(pr_map, third[0]), third[-1]) - 1.0), s_eff * eff, off


@njit(cache=True)
def k_surge_margin(m, n_corr_rel: float, wc: float, pr: float):
    """(((PR_s/Wc_s)/(PR/Wc) - 1) * 100 at constant corrected speed (stall line = Z 0), clamped).

    Parameters
    ----------
    m : tuple
        The scaled map's kernel arguments.
    n_corr_rel : float
        Relative corrected speed [-].
    wc : float
        Corrected flow of the operating point [kg/s].
    pr : float
        Pressure ratio of the operating point [-].

    Returns
    -------
    tuple
        (surge margin [%], clamped).
    """
    wc_s, pr_s, _, off = k_compressor_lookup(m, n_corr_rel, 0.0)
    return ((pr_s / wc_s) / (pr / wc) - 1.0) * 100.0, off


@dataclass(frozen=True)
class MapLookup:
    """Scaled map values at one point."""

    flow: float  # compressor: corrected flow [kg/s]; turbine: W sqrt(Tt)/Pt [kg K^0.5/(s Pa)]
    pr: float  # pressure ratio (compressor out/in, turbine in/out) [-]
    eff: float  # isentropic efficiency [-]
    off_map: bool


@dataclass
class _OffMapCounter:
    count: int = 0


@dataclass(frozen=True)
class _ScaledMap:
    """What compressor and turbine maps share: the table, four scalars, an off-map counter."""

    table: MapTable
    s_flow: float
    s_pr: float
    s_eff: float
    s_n: float
    off_map: _OffMapCounter = field(default_factory=_OffMapCounter, compare=False, repr=False)
    kernel_args: tuple = field(init=False, compare=False, repr=False)  # what the k_*_lookup kernels take

    def __post_init__(self) -> None:
        object.__setattr__(self, "kernel_args", _table_arrays(self.table) + (
            float(self.s_flow), float(self.s_pr), float(self.s_eff), float(self.s_n)))

    def count(self, clamped: int | bool) -> None:
        """Count clamped lookups (done in compiled code) on this map: one per True, or a number of them."""
        self.off_map.count += int(clamped)

    @property
    def z_design(self) -> float:
        """Z of the map's design third-axis value (R-line or PR)."""
        t = self.table.third
        return (self.table.design_third - t[0]) / (t[-1] - t[0])


@dataclass(frozen=True)
class CompressorMap(_ScaledMap):
    """A compressor map scaled to an engine: lookup by (N_rel corrected, Z)."""

    @classmethod
    def scaled(cls, table: MapTable, wc_des: float, pr_des: float, eff_des: float) -> "CompressorMap":
        """Scale so (N_rel=1, Z_des) gives the design corrected flow, PR and efficiency.

        Parameters
        ----------
        table : MapTable
            The unscaled map.
        wc_des : float
            Design corrected flow [kg/s].
        pr_des : float
            Design pressure ratio [-].
        eff_des : float
            Design isentropic efficiency [-].

        Returns
        -------
        CompressorMap
        """
        wc, pr, eff = _at_design(table)
        return cls(table, wc_des / wc, (pr_des - 1.0) / (pr - 1.0), eff_des / eff, table.design_speed)

    def lookup(self, n_corr_rel: float, z: float) -> MapLookup:
        """Scaled values at relative corrected speed and Z.

        Parameters
        ----------
        n_corr_rel : float
            Relative corrected speed [-].
        z : float
            The map's third-axis coefficient (R-line), 0 at the stall line [-].

        Returns
        -------
        MapLookup
        """
        flow, pr, eff, off = k_compressor_lookup(self.kernel_args, float(n_corr_rel), float(z))
        self.count(off)
        return MapLookup(flow=flow, pr=pr, eff=eff, off_map=off)

    def surge_margin_pct(self, n_corr_rel: float, wc: float, pr: float) -> float:
        """((PR_s/Wc_s)/(PR/Wc) - 1) * 100 at constant corrected speed (stall line = Z 0).

        Parameters
        ----------
        n_corr_rel : float
            Relative corrected speed [-].
        wc : float
            Corrected flow of the operating point [kg/s].
        pr : float
            Pressure ratio of the operating point [-].

        Returns
        -------
        float
            Surge margin [%].
        """
        sm, off = k_surge_margin(self.kernel_args, float(n_corr_rel), float(wc), float(pr))
        self.count(off)
        return sm


@dataclass(frozen=True)
class TurbineMap(_ScaledMap):
    """A turbine map scaled to an engine: lookup by (N_rel corrected, Z)."""

    @classmethod
    def scaled(cls, table: MapTable, wp_des: float, pr_des: float, eff_des: float) -> "TurbineMap":
        """Scale so (N_rel=1, Z_des) gives the design flow parameter, PR and efficiency.

        Parameters
        ----------
        table : MapTable
            The unscaled map.
        wp_des : float
            Design flow parameter.
        pr_des : float
            Design expansion ratio [-].
        eff_des : float
            Design isentropic efficiency [-].

        Returns
        -------
        TurbineMap
        """
        wp, eff, _ = _at_design(table)
        return cls(table, wp_des / wp, (pr_des - 1.0) / (table.design_third - 1.0), eff_des / eff, table.design_speed)

    def lookup(self, n_corr_rel: float, z: float) -> MapLookup:
        """Scaled values at relative corrected speed and Z.

        Parameters
        ----------
        n_corr_rel : float
            Relative corrected speed [-].
        z : float
            The map's third-axis coefficient [-].

        Returns
        -------
        MapLookup
        """
        flow, pr, eff, off = k_turbine_lookup(self.kernel_args, float(n_corr_rel), float(z))
        self.count(off)
        return MapLookup(flow=flow, pr=pr, eff=eff, off_map=off)
