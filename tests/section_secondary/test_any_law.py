"""One solver, any law: solve_secondary uses only law.stress and the viscometric functions.

References (exact identities): Newtonian and μ(I) (N2 = 0) have S = σ_cs + P_lith 1 = 0 for a
rectilinear flow, hence no secondary flow and a flat surface; every law gives a mirror-symmetric
result (to LU round-off, measured ≤ 1e-9 relative) with zero net cross flux.
"""

import numpy as np
import pytest

from camber.rheology import Constant, LinearInI
from camber.section import Parabola, SectionProblem, SolverOptions, solve_section
from camber.section.secondary import solve_secondary
from tests.laws import every_law, mu_i_law

pytestmark = pytest.mark.analytic

EVERY = every_law()
# each law with whether it is at rest (no secondary flow); the μ(I) laws carry N1 = −0.1
LAWS = {
    "newtonian": (EVERY["newtonian"], True),
    "second_order_fluid": (EVERY["second_order_fluid"], False),
    "mu_i": (mu_i_law(n1=Constant(-0.1)), True),
    "granular_constant_N2": (EVERY["granular_second_order"], False),
    "granular_N2_of_I": (mu_i_law(n1=Constant(-0.1), n2=LinearInI(-0.02, -0.05)), False),
}


@pytest.mark.parametrize("name", list(LAWS))
def test_every_law(name):
    law, at_rest = LAWS[name]
    problem = SectionProblem(Parabola(width=0.1, depth=0.01), law, slope=np.radians(25.0),
                             density=1500.0)
    base = solve_section(problem, nz=32, ny=8, options=SolverOptions(verbose=False))
    sec = solve_secondary(base)
    wmax = np.abs(sec.w).max()
    if at_rest:
        assert wmax == 0 and np.abs(sec.v).max() == 0
        assert np.abs(sec.surface_deflection).max() == 0
        return
    assert wmax > 0 and np.all(np.isfinite(sec.surface_deflection))
    assert np.abs(sec.w + sec.w[:, ::-1]).max() <= 1e-8 * wmax
    assert abs(sec.net_cross_flux) <= 1e-10 * wmax * base.area
    assert sec.residual < 1e-10


@pytest.mark.parametrize("nz, ny", [(31, 8), (32, 5)])
def test_odd_cell_counts_are_refused(nz, ny):
    """The pressure lives on the part-1 grid coarsened 2 × 2: an odd n_z or n_y is an
    InputError naming the odd count, ``nz`` or ``ny``, as the config's ``grid.nz``/``grid.ny``
    do (one check, :func:`camber.section.secondary.check_even_cells`; nothing is solved)."""
    from camber.errors import InputError

    problem = SectionProblem(Parabola(width=0.1, depth=0.01), LAWS["granular_constant_N2"][0],
                             slope=np.radians(25.0), density=1500.0)
    base = solve_section(problem, nz=nz, ny=ny, options=SolverOptions(verbose=False))
    expected = "nz: got 31" if nz % 2 else "ny: got 5"
    with pytest.raises(InputError, match=expected + ".*even") as info:
        solve_secondary(base)
    assert info.value.field == ("nz" if nz % 2 else "ny")
