"""Air and kerosene combustion products as a function of temperature and fuel-air ratio.

Formulation: NASA 7-coefficient polynomials (McBride, Gordon & Reno, *Coefficients for
Calculating Thermodynamic and Transport Properties of Individual Species*, NASA TM-4513,
1993), with the coefficients of N2, O2, Ar, CO2 and H2O as distributed in GRI-Mech 3.0
``thermo30.dat`` (Smith et al., 1999; valid 200/300-3500/5000 K, split at 1000 K).

Assumptions:
- Dry air: mole fractions N2 0.780840, O2 0.209476, Ar 0.009365, CO2 0.000319.
- Fuel: CH_1.9167 (C12H23), burnt completely to CO2 and H2O (lean only, no dissociation:
  fine below about 2200 K); its lower heating value is the engine file's (``fuel:``), by
  default kerosene's 43.124 MJ/kg at 298.15 K (Walsh & Fletcher, *Gas Turbine Performance*,
  2nd ed., ch. 3). The fuel's own enthalpy follows from it (:func:`fuel_enthalpy_j_kg`).
- A stream is air plus the products of ``far`` kg of fuel per kg of air; its mass-specific
  properties are linear in far/(1+far), so each is two polynomials (air, and the change per
  kg of fuel burnt). Enthalpies are absolute (formation included), so burner and mixer
  energy balances are plain enthalpy sums.
- The entropy function phi(T) = s0(T) is the standard-state entropy at fixed composition;
  isentropic steps use phi(T2) - phi(T1) = R ln(p2/p1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

__all__ = ["Gas", "GAS", "R_UNIVERSAL", "T_REF", "LHV_J_KG", "H_FUEL_J_KG", "H_PRODUCTS_J_KG", "LHV_ELEMENTS_J_KG",
           "fuel_enthalpy_j_kg", "FAR_STOICH", "k_h", "k_cp", "k_phi", "k_r",
           "k_gamma", "k_t_from_h", "k_t_from_phi", "k_isentropic_t", "k_compress", "k_expand", "k_work_to_pr"]

R_UNIVERSAL = 8.314462618  # J/(mol K)
T_REF = 298.15  # K

# (low 200/300-1000 K, high 1000-3500/5000 K): a1..a7 of cp/R, H/R, S/R  (GRI-Mech 3.0)
_SPECIES = {
    "N2": (28.0134, (3.298677, 1.4082404e-3, -3.963222e-6, 5.641515e-9, -2.444854e-12, -1020.8999, 3.950372),
           (2.92664, 1.4879768e-3, -5.68476e-7, 1.0097038e-10, -6.753351e-15, -922.7977, 5.980528)),
    "O2": (31.9988, (3.78245636, -2.99673416e-3, 9.84730201e-6, -9.68129509e-9, 3.24372837e-12, -1063.94356, 3.65767573),
           (3.28253784, 1.48308754e-3, -7.57966669e-7, 2.09470555e-10, -2.16717794e-14, -1088.45772, 5.45323129)),
    "AR": (39.948, (2.5, 0.0, 0.0, 0.0, 0.0, -745.375, 4.366),
           (2.5, 0.0, 0.0, 0.0, 0.0, -745.375, 4.366)),
    "CO2": (44.0095, (2.35677352, 8.98459677e-3, -7.12356269e-6, 2.45919022e-9, -1.43699548e-13, -48371.9697, 9.90105222),
            (3.85746029, 4.41437026e-3, -2.21481404e-6, 5.23490188e-10, -4.72084164e-14, -48759.166, 2.27163806)),
    "H2O": (18.01528, (4.19864056, -2.0364341e-3, 6.52040211e-6, -5.48797062e-9, 1.77197817e-12, -30293.7267, -0.849032208),
            (3.03399249, 2.17691804e-3, -1.64072518e-7, -9.70419870e-11, 1.68200992e-14, -30004.2971, 4.9667701)),
}
_AIR_X = {"N2": 0.780840, "O2": 0.209476, "AR": 0.009365, "CO2": 0.000319}
_H_PER_C = 1.9167  # kerosene CH_y
_M_C, _M_H = 12.011, 1.008
_LHV = 43.124e6  # J/kg
_T_MIN, _T_MAX = 150.0, 3500.0  # K: inversions stay inside the polynomials' range


def _combine(moles: dict[str, float]) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Coefficients (J/kg/K scale) of a mixture given mol of each species per kg."""
    low = [0.0] * 7
    high = [0.0] * 7
    for name, n in moles.items():
        _, lo, hi = _SPECIES[name]
        for k in range(7):
            low[k] += n * R_UNIVERSAL * lo[k]
            high[k] += n * R_UNIVERSAL * hi[k]
    return tuple(low), tuple(high)


def _air_moles() -> dict[str, float]:
    m_air = sum(x * _SPECIES[s][0] for s, x in _AIR_X.items())
    return {s: x * 1000.0 / m_air for s, x in _AIR_X.items()}


def _fuel_delta_moles() -> dict[str, float]:
    n_c = 1000.0 / (_M_C + _M_H * _H_PER_C)  # mol of C per kg fuel
    return {"CO2": n_c, "H2O": n_c * _H_PER_C / 2.0, "O2": -n_c * (1.0 + _H_PER_C / 4.0)}


_AIR = _combine(_air_moles())  # (low, high) coefficient sets of dry air [J/kg/K scale]
_DLT = _combine(_fuel_delta_moles())  # their change per kg of fuel burnt
_R_AIR = R_UNIVERSAL * sum(_air_moles().values())
_R_DLT = R_UNIVERSAL * sum(_fuel_delta_moles().values())

# -- compiled kernels (numba): the property arithmetic, one call each from the methods below ----
# The coefficient sets are module constants (numba freezes them at compile time). The k_*
# kernels are public for other compiled code (the engine components), which cannot call GAS.


@njit(cache=True)
def _sets(t: float):
    return (_AIR[0], _DLT[0]) if t < 1000.0 else (_AIR[1], _DLT[1])


@njit(cache=True)
def _h(a, t: float) -> float:
    return t * (a[0] + t * (a[1] / 2 + t * (a[2] / 3 + t * (a[3] / 4 + t * a[4] / 5)))) + a[5]


@njit(cache=True)
def _cp(a, t: float) -> float:
    return a[0] + t * (a[1] + t * (a[2] + t * (a[3] + t * a[4])))


@njit(cache=True)
def _s(a, t: float) -> float:
    return a[0] * math.log(t) + t * (a[1] + t * (a[2] / 2 + t * (a[3] / 3 + t * a[4] / 4))) + a[6]


@njit(cache=True)
def k_h(t: float, far: float) -> float:
    """Compiled :meth:`Gas.h`: specific enthalpy, absolute [J/kg].

    Parameters
    ----------
    t : float
        Temperature [K].
    far : float
        Fuel-air ratio of the stream [-] (0: dry air).

    Returns
    -------
    float
        Specific enthalpy [J/kg].
    """
    a, d = _sets(t)
    return (_h(a, t) + far * _h(d, t)) / (1.0 + far)


@njit(cache=True)
def k_cp(t: float, far: float) -> float:
    """Compiled :meth:`Gas.cp`: specific heat at constant pressure.

    Parameters
    ----------
    t : float
        Temperature [K].
    far : float
        Fuel-air ratio of the stream [-] (0: dry air).

    Returns
    -------
    float
        cp [J/(kg K)].
    """
    a, d = _sets(t)
    return (_cp(a, t) + far * _cp(d, t)) / (1.0 + far)


@njit(cache=True)
def k_phi(t: float, far: float) -> float:
    """Compiled :meth:`Gas.phi`: the entropy function s0(T).

    Parameters
    ----------
    t : float
        Temperature [K].
    far : float
        Fuel-air ratio of the stream [-] (0: dry air).

    Returns
    -------
    float
        phi [J/(kg K)].
    """
    a, d = _sets(t)
    return (_s(a, t) + far * _s(d, t)) / (1.0 + far)


@njit(cache=True)
def k_r(far: float) -> float:
    """Compiled :meth:`Gas.r`: the gas constant of the stream.

    Parameters
    ----------
    far : float
        Fuel-air ratio of the stream [-] (0: dry air).

    Returns
    -------
    float
        R [J/(kg K)].
    """
    return (_R_AIR + far * _R_DLT) / (1.0 + far)


@njit(cache=True)
def k_gamma(t: float, far: float) -> float:
    """Compiled :meth:`Gas.gamma`: the ratio of specific heats.

    Parameters
    ----------
    t : float
        Temperature [K].
    far : float
        Fuel-air ratio of the stream [-] (0: dry air).

    Returns
    -------
    float
        gamma [-].
    """
    cp = k_cp(t, far)
    return cp / (cp - k_r(far))


@njit(cache=True)
def k_t_from_h(h: float, far: float, t_guess: float) -> float:
    """Compiled :meth:`Gas.t_from_h`: the temperature of an enthalpy (Newton on cp).

    Parameters
    ----------
    h : float
        Specific enthalpy, absolute [J/kg].
    far : float
        Fuel-air ratio of the stream [-] (0: dry air).
    t_guess : float
        Start of the Newton iteration [K].

    Returns
    -------
    float
        Temperature [K], held inside 150-3500 K.
    """
    t = min(max(t_guess, _T_MIN), _T_MAX)
    inv = 1.0 / (1.0 + far)
    for _ in range(30):  # Newton on cp
        a, d = _sets(t)
        dt = ((_h(a, t) + far * _h(d, t)) * inv - h) / ((_cp(a, t) + far * _cp(d, t)) * inv)
        t = min(max(t - dt, _T_MIN), _T_MAX)
        if abs(dt) < 1e-9 * t:
            return t
    return t


@njit(cache=True)
def k_t_from_phi(phi: float, far: float, t_guess: float) -> float:
    """Compiled :meth:`Gas.t_from_phi`: the temperature of an entropy function value (Newton on cp/T).

    Parameters
    ----------
    phi : float
        Entropy function [J/(kg K)].
    far : float
        Fuel-air ratio of the stream [-] (0: dry air).
    t_guess : float
        Start of the Newton iteration [K].

    Returns
    -------
    float
        Temperature [K], held inside 150-3500 K.
    """
    t = min(max(t_guess, _T_MIN), _T_MAX)
    for _ in range(30):  # Newton on cp/T
        dt = (k_phi(t, far) - phi) * t / k_cp(t, far)
        t = min(max(t - dt, _T_MIN), _T_MAX)
        if abs(dt) < 1e-9 * t:
            return t
    return t


@njit(cache=True)
def k_isentropic_t(t1: float, p_ratio: float, far: float) -> float:
    """Compiled :meth:`Gas.isentropic_t`: the temperature after an isentropic step.

    Parameters
    ----------
    t1 : float
        Temperature before the step [K].
    p_ratio : float
        p2/p1 [-].
    far : float
        Fuel-air ratio of the stream [-] (0: dry air).

    Returns
    -------
    float
        Temperature after the step [K].
    """
    phi2 = k_phi(t1, far) + k_r(far) * math.log(p_ratio)
    g = k_gamma(t1, far)
    return k_t_from_phi(phi2, far, t1 * p_ratio ** ((g - 1.0) / g))


@njit(cache=True)
def k_compress(t1: float, pr: float, eff: float, far: float):
    """Compiled :meth:`Gas.compress`: adiabatic compression.

    Parameters
    ----------
    t1 : float
        Temperature before the step [K].
    pr : float
        p2/p1 [-].
    eff : float
        Isentropic efficiency [-].
    far : float
        Fuel-air ratio of the stream [-] (0: dry air).

    Returns
    -------
    tuple
        (t2 [K], specific work h2 - h1 [J/kg]).
    """
    h1 = k_h(t1, far)
    dh = (k_h(k_isentropic_t(t1, pr, far), far) - h1) / eff
    return k_t_from_h(h1 + dh, far, t1 * pr ** 0.3), dh


@njit(cache=True)
def k_expand(t1: float, pr: float, eff: float, far: float):
    """Compiled :meth:`Gas.expand`: adiabatic expansion.

    Parameters
    ----------
    t1 : float
        Temperature before the step [K].
    pr : float
        p1/p2 > 1 [-].
    eff : float
        Isentropic efficiency [-].
    far : float
        Fuel-air ratio of the stream [-] (0: dry air).

    Returns
    -------
    tuple
        (t2 [K], specific work h1 - h2 > 0 [J/kg]).
    """
    h1 = k_h(t1, far)
    dh = (h1 - k_h(k_isentropic_t(t1, 1.0 / pr, far), far)) * eff
    return k_t_from_h(h1 - dh, far, t1 * pr ** -0.25), dh


@njit(cache=True)
def k_work_to_pr(t1: float, dh: float, eff: float, far: float) -> float:
    """Compiled :meth:`Gas.work_to_pr`: the expansion ratio of a turbine's specific work.

    Parameters
    ----------
    t1 : float
        Inlet temperature [K].
    dh : float
        Specific work delivered [J/kg].
    eff : float
        Isentropic efficiency [-].
    far : float
        Fuel-air ratio of the stream [-] (0: dry air).

    Returns
    -------
    float
        p1/p2 [-].
    """
    t2s = k_t_from_h(k_h(t1, far) - dh / eff, far, t1 * 0.8)
    return math.exp((k_phi(t1, far) - k_phi(t2s, far)) / k_r(far))


LHV_J_KG = _LHV
"""Lower heating value of the kerosene at 298.15 K [J/kg] (the default engine file's fuel)."""
H_PRODUCTS_J_KG = _h(_DLT[0], T_REF)
"""Enthalpy change of the stream per kg of fuel burnt, at 298.15 K [J/kg]: products less the oxygen taken."""
H_FUEL_J_KG = _LHV + H_PRODUCTS_J_KG
"""Absolute enthalpy of the fuel at 298.15 K consistent with the LHV [J/kg]."""
LHV_ELEMENTS_J_KG = -H_PRODUCTS_J_KG
"""The heating value of a CH_1.9167 fuel whose own enthalpy is 0 (its elements'; pyCycle's Jet-A(g) with the
burner's reactant enthalpy left at its default) [J/kg]."""


def fuel_enthalpy_j_kg(lhv_j_kg: float) -> float:
    """Absolute enthalpy at 298.15 K of a CH_1.9167 fuel of lower heating value ``lhv_j_kg`` [J/kg].

    Parameters
    ----------
    lhv_j_kg : float
        Lower heating value at 298.15 K [J/kg].

    Returns
    -------
    float
        Absolute enthalpy of the fuel [J/kg].
    """
    return lhv_j_kg + H_PRODUCTS_J_KG
FAR_STOICH = -_air_moles()["O2"] / _fuel_delta_moles()["O2"]
"""Stoichiometric fuel-air ratio of the kerosene [-]."""


@dataclass(frozen=True)
class Gas:
    """Properties of air + kerosene products; every method takes T [K] and far [-].

    Units: h [J/kg], cp and phi and R [J/(kg K)]. The arithmetic is in the compiled kernels
    above (numba); the methods are the API.
    """

    @property
    def lhv_j_kg(self) -> float:
        """Lower heating value of the kerosene at 298.15 K [J/kg] (the compiled burner's ``LHV_J_KG``)."""
        return LHV_J_KG

    # -- properties ---------------------------------------------------------------------
    def h(self, t: float, far: float = 0.0) -> float:
        """Specific enthalpy, absolute (formation included) [J/kg].

        Parameters
        ----------
        t : float
            Temperature [K].
        far : float, optional
            Fuel-air ratio of the stream [-] (0: dry air).

        Returns
        -------
        float
            Specific enthalpy [J/kg].
        """
        return k_h(float(t), float(far))

    def cp(self, t: float, far: float = 0.0) -> float:
        """Specific heat at constant pressure [J/(kg K)].

        Parameters
        ----------
        t : float
            Temperature [K].
        far : float, optional
            Fuel-air ratio of the stream [-] (0: dry air).

        Returns
        -------
        float
            cp [J/(kg K)].
        """
        return k_cp(float(t), float(far))

    def phi(self, t: float, far: float = 0.0) -> float:
        """Entropy function s0(T) at fixed composition [J/(kg K)].

        Parameters
        ----------
        t : float
            Temperature [K].
        far : float, optional
            Fuel-air ratio of the stream [-] (0: dry air).

        Returns
        -------
        float
            phi [J/(kg K)].
        """
        return k_phi(float(t), float(far))

    def r(self, far: float = 0.0) -> float:
        """Gas constant [J/(kg K)].

        Parameters
        ----------
        far : float, optional
            Fuel-air ratio of the stream [-] (0: dry air).

        Returns
        -------
        float
            R [J/(kg K)].
        """
        return k_r(float(far))

    def gamma(self, t: float, far: float = 0.0) -> float:
        """Ratio of specific heats [-].

        Parameters
        ----------
        t : float
            Temperature [K].
        far : float, optional
            Fuel-air ratio of the stream [-] (0: dry air).

        Returns
        -------
        float
            gamma [-].
        """
        return k_gamma(float(t), float(far))

    @property
    def far_stoich(self) -> float:
        """Stoichiometric fuel-air ratio of the kerosene [-]."""
        return FAR_STOICH

    @property
    def h_fuel_j_kg(self) -> float:
        """Absolute enthalpy of the fuel at 298.15 K consistent with the LHV [J/kg]."""
        return H_FUEL_J_KG

    # -- inversions ---------------------------------------------------------------------
    def t_from_h(self, h: float, far: float = 0.0, t_guess: float = 800.0) -> float:
        """Temperature with enthalpy ``h`` (Newton on cp) [K].

        Parameters
        ----------
        h : float
            Specific enthalpy, absolute [J/kg].
        far : float, optional
            Fuel-air ratio of the stream [-] (0: dry air).
        t_guess : float, optional
            Start of the Newton iteration [K].

        Returns
        -------
        float
            Temperature [K].
        """
        return k_t_from_h(float(h), float(far), float(t_guess))

    def t_from_phi(self, phi: float, far: float = 0.0, t_guess: float = 800.0) -> float:
        """Temperature with entropy function ``phi`` (Newton on cp/T) [K].

        Parameters
        ----------
        phi : float
            Entropy function [J/(kg K)].
        far : float, optional
            Fuel-air ratio of the stream [-] (0: dry air).
        t_guess : float, optional
            Start of the Newton iteration [K].

        Returns
        -------
        float
            Temperature [K].
        """
        return k_t_from_phi(float(phi), float(far), float(t_guess))

    def isentropic_t(self, t1: float, p_ratio: float, far: float = 0.0) -> float:
        """Temperature after an isentropic step from t1 by p2/p1 = ``p_ratio`` [K].

        Parameters
        ----------
        t1 : float
            Temperature before the step [K].
        p_ratio : float
            p2/p1 [-].
        far : float, optional
            Fuel-air ratio of the stream [-] (0: dry air).

        Returns
        -------
        float
            Temperature after the step [K].
        """
        return k_isentropic_t(float(t1), float(p_ratio), float(far))

    def compress(self, t1: float, pr: float, eff: float, far: float = 0.0) -> tuple[float, float]:
        """Adiabatic compression by ``pr`` with isentropic efficiency ``eff``.

        Parameters
        ----------
        t1 : float
            Temperature before the step [K].
        pr : float
            p2/p1 [-].
        eff : float
            Isentropic efficiency [-].
        far : float, optional
            Fuel-air ratio of the stream [-] (0: dry air).

        Returns
        -------
        tuple of float
            (t2 [K], h2 - h1 [J/kg]).
        """
        return k_compress(float(t1), float(pr), float(eff), float(far))

    def expand(self, t1: float, pr: float, eff: float, far: float = 0.0) -> tuple[float, float]:
        """Adiabatic expansion by ``pr`` = p1/p2 > 1 with isentropic efficiency ``eff``.

        Parameters
        ----------
        t1 : float
            Temperature before the step [K].
        pr : float
            p1/p2 > 1 [-].
        eff : float
            Isentropic efficiency [-].
        far : float, optional
            Fuel-air ratio of the stream [-] (0: dry air).

        Returns
        -------
        tuple of float
            (t2 [K], h1 - h2 [J/kg]).
        """
        return k_expand(float(t1), float(pr), float(eff), float(far))

    def work_to_pr(self, t1: float, dh: float, eff: float, far: float = 0.0) -> float:
        """Expansion ratio p1/p2 of a turbine that delivers ``dh`` [J/kg] at ``eff``.

        Parameters
        ----------
        t1 : float
            Inlet temperature [K].
        dh : float
            Specific work delivered [J/kg].
        eff : float
            Isentropic efficiency [-].
        far : float, optional
            Fuel-air ratio of the stream [-] (0: dry air).

        Returns
        -------
        float
            p1/p2 [-].
        """
        return k_work_to_pr(float(t1), float(dh), float(eff), float(far))


GAS = Gas()
"""The one gas model instance (immutable)."""


def _compile_now() -> None:
    """Compile (or load from the numba cache) every kernel at import, never in the middle of a realtime run."""
    k_compress(300.0, 2.0, 0.9, 0.0)
    k_expand(1500.0, 2.0, 0.9, 0.02)
    k_work_to_pr(1500.0, 1e5, 0.9, 0.02)
    k_t_from_h(1e6, 0.02, 900.0)
    k_gamma(300.0, 0.0)


_compile_now()
