"""The set-up the section tests share (docs/numerics/section.md §3, §5).

The 25° slope, solver options without progress output, the glass-bead bulk density, the
Newtonian test fluid, and the singular μ(I) case of §3 with the grading that restores order 2
on it.
"""

import numpy as np

from camber.rheology import NewtonianFluid
from camber.section import Rectangle, SectionProblem, SolverOptions
from camber.section.geometry import Grading
from tests.laws import GRAIN_DENSITY, PACKING, mu_i_law

QUIET = SolverOptions(verbose=False)
SLOPE = np.radians(25)
RHO = PACKING * GRAIN_DENSITY  # bulk density φ ρ_s of the glass beads, 1500 kg/m³
NEWTONIAN = NewtonianFluid(viscosity=1.3)  # Pa s
GRADED = Grading(surface=2.0, walls=2.0, wall_band=0.2)
# μ(I) of glass beads in a no-slip rectangle 100 × 10 mm: order ≈ 1.2 on uniform grids (§3)
SINGULAR = SectionProblem(Rectangle(0.1, 0.01), mu_i_law(), SLOPE, RHO)


def newtonian_problem(shape):
    """The Newtonian test fluid (density 1000 kg/m³) on the shared slope in ``shape``."""
    return SectionProblem(shape, NEWTONIAN, SLOPE, 1000.0)
