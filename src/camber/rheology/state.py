"""The inertial number and the equation of state (paper Eq. 2; conventions in docs/theory).

Units: shear rate |A| in s⁻¹, pressure p in Pa, grain diameter d in m, densities in kg m⁻³.

Note on Eq. 2 and f = 1/I². The paper writes p = d² |A|² ρ f(φ) with ρ the *bulk* density and says
this is equivalent to treating p as independent with f = 1/I². With camber's inertial number
I = d |A| / sqrt(p/ρ_s) (grain density ρ_s, as in Jop, Forterre & Pouliquen 2006), Eq. 2 gives
f = ρ_s/(ρ I²) = 1/(φ I²); f = 1/I² holds exactly only if I is defined with the bulk density.
:func:`equation_of_state_function` returns the former, and the test suite checks the round trip.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from camber.errors import InputError, check_positive

__all__ = ["inertial_number", "equation_of_state_pressure", "equation_of_state_function"]


def inertial_number(shear_rate: Any, pressure: Any, grain_diameter: float,
                    grain_density: float) -> Any:
    """I = d |A| / sqrt(p/ρ_s) (dimensionless); I = inf where p = 0 and |A| > 0.

    Examples
    --------
    >>> round(float(inertial_number(10.0, 100.0, 1e-3, 2500.0)), 12)
    0.05
    """
    d = check_positive("grain_diameter", grain_diameter)
    rho_s = check_positive("grain_density", grain_density)
    g = np.asarray(shear_rate, dtype=float)
    p = np.asarray(pressure, dtype=float)
    if np.any(p < 0):
        raise InputError("pressure", p[p < 0].ravel()[0], "p >= 0")
    with np.errstate(divide="ignore", invalid="ignore"):
        result = d * g / np.sqrt(p / rho_s)
    result = np.where(p > 0, result, np.where(g > 0, np.inf, 0.0))
    return float(result) if result.ndim == 0 else result


def equation_of_state_pressure(shear_rate: Any, grain_diameter: float, bulk_density: float,
                               f_of_phi: Any) -> Any:
    """Paper Eq. 2: p = d² |A|² ρ f(φ) (Pa), ρ the bulk density, f(φ) dimensionless."""
    d = check_positive("grain_diameter", grain_diameter)
    rho = check_positive("bulk_density", bulk_density)
    return d**2 * np.asarray(shear_rate, dtype=float) ** 2 * rho * np.asarray(f_of_phi, dtype=float)


def equation_of_state_function(inertial_number_: Any, packing_fraction: float) -> Any:
    """f(φ) of Eq. 2 that reproduces I = d|A|/sqrt(p/ρ_s): f = 1/(φ I²) (see module note)."""
    phi = check_positive("packing_fraction", packing_fraction)
    if phi > 1:
        raise InputError("packing_fraction", phi, "0 < phi <= 1")
    i = np.asarray(inertial_number_, dtype=float)
    if np.any(~(i > 0)):
        raise InputError("inertial_number", i[~(i > 0)].ravel()[0], "I > 0")
    return 1.0 / (phi * i**2)
