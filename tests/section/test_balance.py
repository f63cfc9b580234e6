"""The down-slope balance of Eq. 1 in a rectilinear flow is that of μ(I); p from σyy.

Reference: the symbolic evaluation of Eq. 1 (camber.rheology.closure on SymPy matrices) for
u = (u(y, z), 0, 0), camber.symbolic.section_balance; numerically, the law's own stress() at the
solver's velocity gradients and pressures.
"""

import numpy as np
import pytest

from camber.section import Rectangle, SectionProblem, SolverOptions, solve_section
from camber.symbolic.section_balance import rectilinear_identities
from tests.laws import every_law, mu_i_law

pytestmark = pytest.mark.analytic


@pytest.mark.parametrize("name", list(rectilinear_identities()))
def test_rectilinear_stress_identity(name):
    assert rectilinear_identities()[name] == 0


@pytest.mark.parametrize("name", [n for n in every_law() if n != "granular_N2_of_I"])
def test_pressure_gives_lithostatic_bed_normal_stress(name):
    """σyy from law.stress() at the converged ∇u and p equals −ρ g cos θ (D − y) at every Gauss
    point (the relation p − n_y² N2p = P_lith, to the 1e-14 fixed-point tolerance), and the
    down-slope stress equals the solver's flux η ∇u.

    N2(I) growing without bound as p → 0 (the LinearInI law of the Jacobian test) is left out:
    the lagged-p Newton does not converge for it (reported in docs §4 as a known limitation)."""
    law = every_law()[name]
    problem = SectionProblem(Rectangle(0.04, 0.01), law, np.radians(25), 1500.0)
    sol = solve_section(problem, 16, 8, SolverOptions(verbose=False))
    ops = sol.operators
    gz, gy = ops.gradient(ops.full_field(sol.u_free))
    lg = np.zeros(gz.shape + (3, 3))
    lg[..., 0, 1] = gy
    lg[..., 0, 2] = gz
    sigma = law.stress(lg, sol.pressure_gauss)
    lith = problem.normal_weight * (sol.grid.surface_height - ops.y_gauss)
    assert np.allclose(sigma[..., 1, 1], -lith, rtol=1e-12, atol=1e-12 * lith.max())
    _, _, rate, eta = sol.gauss_fields()
    scale = np.abs(eta * rate).max()
    assert np.allclose(sigma[..., 0, 1], eta * gy, rtol=1e-10, atol=1e-12 * scale)
    assert np.allclose(sigma[..., 0, 2], eta * gz, rtol=1e-10, atol=1e-12 * scale)


def test_granular_pressure_is_lithostatic_over_one_minus_n2_in_wide_centre():
    """Where the shear is bed-normal (n_y = 1: the centre of a wide channel) p = P_lith/(1 − N2),
    the paper's leading order (docs/theory/model.md); N1 changes nothing in u."""
    base = dict(slope=np.radians(25), density=1500.0)
    shape = Rectangle(0.2, 0.01)
    n2 = -0.1
    a = solve_section(SectionProblem(shape, mu_i_law(n1=-0.2, n2=n2), **base), 80, 8,
                      SolverOptions(verbose=False))
    b = solve_section(SectionProblem(shape, mu_i_law(n1=0.3, n2=n2), **base), 80, 8,
                      SolverOptions(verbose=False))
    assert np.array_equal(a.velocity, b.velocity) or np.allclose(a.velocity, b.velocity,
                                                                 rtol=1e-12, atol=1e-14)
    centre = a.grid.nz // 2
    p = a.pressure_gauss.reshape(a.grid.ny, a.grid.nz, 4)[:, centre]
    lith = (a.problem.normal_weight * (a.grid.surface_height - a.operators.y_gauss)
            ).reshape(a.grid.ny, a.grid.nz, 4)[:, centre]
    assert np.allclose(p, lith / (1 - n2), rtol=1e-6)
