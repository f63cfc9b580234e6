"""The ``thin-layer`` sweep model: λ, the surface deflection and the lateral eddies per case.

Each case is one run of the contract's ``thin-layer`` model (:mod:`camber.models.thin_layer`:
a :class:`camber.thin_layer.SecondaryFlow`, paper Eq. 15–22) driven by an analytic cross-slope
surface-velocity profile U(z) on |z| <= ``half_width``:

- ``"gaussian"``:  U(z) = U0 exp(−(z/W)²)
- ``"parabolic"``: U(z) = U0 (1 − (z/W)²)   (U > 0 needs ``half_width`` < W)

with U0 = ``surface_velocity`` and W = ``velocity_width``; U(z) and dU/dz are lambdified once per
worker from one SymPy expression (exact derivative). H = H0 (U/U0)^λ (Eq. 21) with
H0 = ``centreline_height`` at the centre.

Results per case (scalars, SI): ``height_exponent`` λ (Eq. 20, or λ[f] for the profile),
``height_exponent_bound`` (sup of λ over N2 < 0), ``friction`` μ, ``surface_deflection``
H0 − ½(H(−b) + H(b)) (b = ``half_width``; > 0 when the centre is raised) and its ratio to H0,
``max_surface_cross_velocity`` max |w(s = 0)| (Eq. 22), ``eddy_count``, ``eddy_strength``
max |ψ| at an eddy centre (the volume flux per unit length an eddy recirculates),
``eddy_circulation`` max |Γ| over the eddies (mirror eddies have opposite signs), and
``max_net_cross_flux`` max_z |∫₀^H w dy| (Eq. 17; zero up to quadrature error, reported so that
it can be checked).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from camber.models.thin_layer import MODEL as CONTRACT
from camber.models.thin_layer import ThinLayerInputs as ThinLayerCase
from camber.sweeps.registry import SweepModel

__all__ = ["ThinLayerCase", "results", "MODEL", "BENCHMARK_BASE"]


def _scalar(value, units: str, long_name: str, equation: str = "") -> tuple:
    attrs = {"units": units, "long_name": long_name}
    if equation:
        attrs["equation"] = equation
    return ((), float(value), attrs)


def results(run, result) -> xr.Dataset:
    """The scalars of one case (see the module docstring)."""
    from camber.thin_layer import height_exponent_bound

    profile = run.flow.profile
    deflection = result.H0 - 0.5 * (result.H[0] + result.H[-1])
    strongest = max(result.eddies, key=lambda e: abs(e.stream_function), default=None)
    return xr.Dataset({
        "height_exponent": _scalar(result.height_exponent, "1",
                                   "height exponent lambda: H_z/H = lambda U_z/U", "Eq. 20"),
        "height_exponent_bound": _scalar(height_exponent_bound(profile), "1",
                                         "supremum of lambda over N2 < 0: m/(1 - 2m)"),
        "friction": _scalar(result.mu, "1", "friction coefficient mu"),
        "surface_deflection": _scalar(deflection, "m", "centre height minus mean edge height, "
                                      "H0 - (H(-b) + H(b))/2", "Eq. 21"),
        "relative_surface_deflection": _scalar(deflection / result.H0, "1",
                                               "surface deflection / H0", "Eq. 21"),
        "max_surface_cross_velocity": _scalar(np.max(np.abs(result.surface_cross_velocity)),
                                              "m s-1", "max |w| at the surface", "Eq. 22"),
        "eddy_count": _scalar(len(result.eddies), "1", "number of lateral eddies found"),
        "eddy_strength": _scalar(abs(strongest.stream_function) if strongest else np.nan,
                                 "m2 s-1", "max |psi| at an eddy centre (recirculated flux)"),
        "eddy_circulation": _scalar(max((abs(e.circulation) for e in result.eddies),
                                        default=np.nan), "m2 s-1",
                                    "max |circulation| of a lateral eddy"),
        "max_net_cross_flux": _scalar(np.max(np.abs(result.net_cross_flux)), "m2 s-1",
                                      "max over z of |integral of w dy| (zero by Eq. 17)",
                                      "Eq. 17"),
    })


#: N2 (or any value) outside the theory refuses the spec (in [base] or swept)
MODEL = SweepModel.from_model(CONTRACT, results)

#: The [base] of the benchmark and of examples/sweeps (illustrative laboratory numbers).
BENCHMARK_BASE = '''slope = "32 deg"
surface_velocity = "0.12 m/s"
velocity_width = "40 mm"
half_width = "60 mm"
centreline_height = "8 mm"'''
