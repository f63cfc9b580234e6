"""Validations 2 and 5 and the regularisation study, for μ(I) with JFP glass beads.

Rows 2 and 5 of the validation table of docs/numerics/section.md §5. Bagnold reference:
docs/references.md, "μ(I), the Bagnold solution and the side-wall problem" (the standard
steady-uniform μ(I) solution, [R]; its formulas are computed here, in tests/laws.py,
independently of camber.flow_rules).
"""

import numpy as np
import pytest

from camber.section import Parabola, Rectangle, SectionProblem, Semicircle, solve_section
from tests.convergence import assert_order
from tests.laws import bagnold_profile, mu_i_law
from tests.section.cases import QUIET, RHO, SLOPE

pytestmark = [pytest.mark.analytic, pytest.mark.convergence]


def test_wide_rectangle_centre_is_bagnold():
    """W/h = 50, no-slip walls: centre profile and centre surface velocity within 0.5% of
    Bagnold after grid convergence. Measured max relative errors: 0.87% (100×8), 0.32%
    (200×16), 0.12% (400×32): the error falls at order ~1.5 (the (h − y)^{3/2} profile is not
    smooth at the surface), and the two finer grids are within 0.5%."""
    h = 5e-3
    problem = SectionProblem(Rectangle(50 * h, h), mu_i_law(), SLOPE, RHO)
    errors = []
    for nz, ny in ((100, 8), (200, 16), (400, 32)):
        sol = solve_section(problem, nz, ny, QUIET)
        j = nz // 2
        exact = bagnold_profile(sol.grid.y[:, j], h, SLOPE)
        errors.append(np.abs(sol.velocity[:, j] - exact).max() / exact.max())
        surface_error = abs(sol.surface_velocity[j] / exact[0] - 1)
    assert errors[0] > errors[1] > errors[2]
    assert errors[-1] < 5e-3 and errors[-2] < 5e-3
    assert surface_error < 5e-3


@pytest.mark.parametrize("shape", [Rectangle(0.05, 0.01), Semicircle(0.01),
                                   Semicircle(0.01, column_spacing="uniform"),
                                   Parabola(0.05, 0.01)],
                         ids=["rectangle", "semicircle", "semicircle_uniform", "parabola"])
def test_mirror_symmetry_to_round_off(shape):
    """u(z) = u(−z) to round-off: the grid is exactly symmetric and nothing breaks the symmetry."""
    sol = solve_section(SectionProblem(shape, mu_i_law(), SLOPE, RHO), 48, 24, QUIET)
    u = sol.velocity
    assert np.abs(u - u[:, ::-1]).max() <= 1e-12 * np.abs(u).max()
    assert np.array_equal(sol.static_mask(), sol.static_mask()[:, ::-1])


def _successive_differences(problem, grids, columns=8):
    flux, surf = [], []
    for nz, ny in grids:
        sol = solve_section(problem, nz, ny, QUIET)
        flux.append(sol.flux)
        surf.append(sol.surface_velocity[:: nz // columns])
    return (np.abs(np.diff(flux)),
            np.abs(np.diff(np.array(surf), axis=0)).max(axis=1))


def test_flux_and_surface_velocity_converge_at_declared_order():
    """Validation 5, μ(I) with Coulomb side walls (μ_w = 0.25, W = 20 mm, D = 15 mm), grids
    16×32 ... 128×256: the successive differences of the flux and of U(z) (9 common columns)
    fall at the declared order 2 of the Q1 scheme within 0.2 (measured: flux differences 4.12e-8,
    1.10e-8, 3.10e-9 m³/s, local orders 1.90 and 1.83, fitted 1.87; U(z) local orders 1.94 and
    1.71, fitted 1.83)."""
    problem = SectionProblem(Rectangle(0.02, 0.015, wall_friction=0.25), mu_i_law(), SLOPE, RHO)
    dq, du = _successive_differences(problem, [(16, 32), (32, 64), (64, 128), (128, 256)])
    assert_order([1, 2, 4], dq, 2.0)
    assert_order([1, 2, 4], du, 2.0)


@pytest.mark.slow
def test_no_slip_rectangle_converges_below_declared_order():
    """μ(I), no-slip walls (rectangle 50 × 10 mm): the flux and U(z) converge, but only at order
    ≈ 1 (measured 1.07 for the flux), below the declared 2. Cause: where a no-slip wall meets
    the p = 0 surface, η = μ p/γ̇ → 0 and U(z) jumps from 0 to a finite value over a layer
    that no grid resolves (docs §4). This test pins the measured order so that a change shows."""
    problem = SectionProblem(Rectangle(0.05, 0.01), mu_i_law(), SLOPE, RHO)
    dq, du = _successive_differences(problem, [(32, 16), (64, 32), (128, 64), (256, 128)],
                                     columns=32)
    # declared order 1 here (the wall-surface corner, docs §4); pinned window [0.9, 1.3]:
    # stricter than the project rule below 1, looser above
    assert_order([1, 2, 4], dq, 1.0, tolerance=(0.1, 0.3))
    assert np.all(np.diff(du) < 0), du


def test_regularisation_study():
    """δ = 1e-1, 1e-2, 1e-3, 1e-4 s⁻¹ (rectangle 50 × 10 mm, 100 × 50): the flux and U(z) change
    by less and less as δ → 0 (the regularised law converges to the unregularised one), and at
    δ = 1e-3 (the default) the flux differs from δ = 1e-4 by < 0.1%. Figures in docs §4."""
    shape = Rectangle(0.05, 0.01)
    flux, surf = [], []
    for delta in (1e-1, 1e-2, 1e-3, 1e-4):
        sol = solve_section(SectionProblem(shape, mu_i_law(delta=delta), SLOPE, RHO), 100, 50,
                            QUIET)
        flux.append(sol.flux)
        surf.append(sol.surface_velocity)
    dq = np.abs(np.diff(flux)) / flux[-1]
    du = np.abs(np.diff(np.array(surf), axis=0)).max(axis=1) / np.max(surf[-1])
    assert np.all(np.diff(dq) < 0) and np.all(np.diff(du) < 0), (dq, du)
    assert dq[-1] < 1e-3


def test_semicircle_arc_columns_converge_and_flux_is_second_order():
    """μ(I) in the semicircle with arc-spaced columns (the default): the primal–dual Newton
    reaches 1e-10 on 64 × 32 … 256 × 128, where the exact Newton stalls from 128 × 64 on
    (docs/numerics/section.md §4, known limitations), and the flux converges at the declared
    order 2 (Richardson: successive differences 9.0e-9, 2.2e-9 m³/s, measured order 2.05)."""
    problem = SectionProblem(Semicircle(0.01), mu_i_law(), SLOPE, RHO)
    fluxes = []
    for n in (32, 64, 128):
        sol = solve_section(problem, 2 * n, n, QUIET)
        assert sol.residual <= 1e-10
        fluxes.append(sol.flux)
    assert_order([1, 2], np.abs(np.diff(fluxes)), 2.0)


@pytest.mark.slow
def test_semicircle_uniform_columns_converge_on_fine_grid():
    """μ(I) in the semicircle at 128 × 64 reaches 1e-10 with uniform columns (with arc-spaced
    columns the exact Newton stalls near |R|/|F| ~ 0.1 on the edge slivers: docs §4)."""
    problem = SectionProblem(Semicircle(0.01, column_spacing="uniform"), mu_i_law(), SLOPE, RHO)
    sol = solve_section(problem, 128, 64, QUIET)
    assert sol.residual <= 1e-10
    assert sol.static_mask().any() and not sol.static_mask()[0].all()
