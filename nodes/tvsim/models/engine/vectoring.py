"""The paper's nozzle coefficients under vector deflection: fits of its section V-A curves.

Flow capacity little changed below 10 deg and about 6.5 % lower at 20 deg; relative thrust
coefficient about 0.5 % lower at 20 deg; effective vector angle slightly below the geometric
one. They are stated fits of published numbers, not a model: ``./tvsim steady --vector-deg``
takes the nozzle model's coefficients (models/nozzle/estimator.engine_coefficients) and these
only with ``--paper-curves``, which its output labels as the paper's curves.
"""

from __future__ import annotations

import math

__all__ = ["paper_coefficients"]


def paper_coefficients(vector_deg: float) -> tuple[float, float, float]:
    """(C_A8e, C_thR, effective vector angle [rad]) at a geometric deflection [deg].

    Parameters
    ----------
    vector_deg : float
        Geometric deflection angle [deg].

    Returns
    -------
    tuple of float
        (C_A8e [-], C_thR [-], effective vector angle [rad]).
    """
    x = min(abs(vector_deg), 25.0) / 20.0
    c_a8e = 1.0 - 0.065 * x ** 3  # eq 34 values of the paper: ~0.8 % at 10 deg, 6.5 % at 20 deg
    c_thr = 1.0 - 0.005 * x ** 2  # eq 36: -0.5 % at 20 deg
    eff = math.copysign(math.radians(abs(vector_deg)) * 0.95, vector_deg)
    return c_a8e, c_thr, eff
