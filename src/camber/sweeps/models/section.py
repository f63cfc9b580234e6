"""The ``section`` sweep model: the 2-D cross-section down-slope flow (camber.section) per case.

Each case is one run of the contract's ``section`` model (:mod:`camber.models.section`). A
case's configuration is exactly a ``camber section`` TOML config
(:class:`camber.section.config.SectionConfig`: ``[geometry]``, ``[flow]``, ``[rheology]``,
``[grid]``, ``[solver]``), given as the spec's ``[base]`` with nested fields swept by their dotted
names, e.g. ``"geometry.width" = {from = "40 mm", to = "80 mm", steps = 5}``. Quantities stay the
strings the section config parses itself (so the case identity is that of the strings; write a
value the same way to reuse a finished case).

Results per case (scalars, SI): ``flux`` Q = ∫u dA, ``mass_flux`` ρ Q, ``area``,
``mean_velocity`` Q/area, ``max_surface_velocity`` max U(z), ``static_area_fraction`` (cells
below the yield ratio, by area), and the solver's ``newton_iterations`` and
``relative_residual`` (a case that does not converge fails with camber's ConvergenceError).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from camber.models.section import MODEL as CONTRACT
from camber.section.config import GLASS_BEADS_RHEOLOGY
from camber.sweeps.registry import SweepModel

__all__ = ["results", "MODEL", "BENCHMARK_SPEC", "RECTANGLE_CHANNEL_BASE"]


def _scalar(value, units: str, long_name: str) -> tuple:
    return ((), float(value), {"units": units, "long_name": long_name})


def results(run, result) -> xr.Dataset:
    """The scalar results of one cross-section (solved quietly)."""
    problem, solution = run.problem, result.solution
    cell_area = solution.operators.weight.sum(axis=1).reshape(solution.grid.ny,
                                                              solution.grid.nz)
    static = float(np.sum(cell_area[solution.static_mask()]) / np.sum(cell_area))
    flux = solution.flux
    return xr.Dataset({
        "flux": _scalar(flux, "m3 s-1", "volume flux Q"),
        "mass_flux": _scalar(problem.density * flux, "kg s-1", "mass flux rho Q"),
        "area": _scalar(solution.area, "m2", "cross-section area"),
        "mean_velocity": _scalar(flux / solution.area, "m s-1", "mean down-slope velocity"),
        "max_surface_velocity": _scalar(np.max(solution.surface_velocity), "m s-1",
                                        "max surface velocity U(z)"),
        "static_area_fraction": _scalar(static, "1", "static/creeping area fraction"),
        "newton_iterations": _scalar(solution.iterations, "1", "Newton steps (all grids)"),
        "relative_residual": _scalar(solution.residual, "1", "final |R|/|F|"),
    })


MODEL = SweepModel.from_model(CONTRACT, results)

#: The base channel of the example sweeps: a rectangle 50 mm × 10 mm at 25° (its rheology next).
RECTANGLE_CHANNEL_BASE = '''[base.geometry]
shape = "rectangle"
width = "50 mm"
depth = "10 mm"
[base.flow]
slope = "25 deg"
'''

#: The spec of the benchmark: a mu(I) rectangle channel over width and slope (illustrative).
BENCHMARK_SPEC = '''model = "section"
description = "benchmark: mu(I) flow in a rectangular channel over width and slope"
''' + RECTANGLE_CHANNEL_BASE + '''[base.rheology]
law = "mu_i"
''' + GLASS_BEADS_RHEOLOGY + '''[base.grid]
nz = 100
ny = 50
[sweep]
"geometry.width" = {from = "40 mm", to = "80 mm", steps = 5}
"flow.slope" = {from = "23 deg", to = "26.5 deg", steps = 8}
'''
