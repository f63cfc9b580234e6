"""Validation 1: Newtonian open channels against closed-form solutions.

Row 1 of the validation table of docs/numerics/section.md §5. Rectangle: the Fourier series
of camber.section.analytic.newtonian_rectangle (no-slip bed and walls, stress-free surface;
separation of variables after reflection in the surface).
Semicircle: the reflected problem is Poiseuille pipe flow, u = f (R² − r²)/(4η).
Declared order of the Q1 Galerkin scheme: 2 (nodal values, flux and surface velocity); the
observed order over 4 grids must lie within 0.2 of it.
"""

import numpy as np
import pytest

from camber.section import Rectangle, SectionGrid, Semicircle, solve_section
from camber.section.analytic import (
    newtonian_rectangle,
    newtonian_rectangle_flux,
    newtonian_semicircle,
)
from camber.section.solver import solve_on_grid
from tests.convergence import assert_order
from tests.section.cases import NEWTONIAN, QUIET, newtonian_problem

pytestmark = [pytest.mark.analytic, pytest.mark.convergence]

DECLARED_ORDER = 2.0


def test_rectangle_matches_fourier_series_at_second_order():
    width, depth = 0.05, 0.02
    problem = newtonian_problem(Rectangle(width, depth))
    sizes, max_err, flux_err, surf_err = [], [], [], []
    for n in (8, 16, 32, 64):
        sol = solve_section(problem, nz=2 * n, ny=n, options=QUIET)
        g = sol.grid
        exact = newtonian_rectangle(g.y - 0.0, g.z, width, depth, NEWTONIAN.viscosity,
                                    problem.forcing)
        scale = exact.max()
        sizes.append(n)
        max_err.append(np.abs(sol.velocity - exact).max() / scale)
        surf_err.append(np.abs(sol.surface_velocity - exact[0]).max() / scale)
        q = newtonian_rectangle_flux(width, depth, NEWTONIAN.viscosity, problem.forcing)
        flux_err.append(abs(sol.flux - q) / q)
    for errors in (max_err, surf_err, flux_err):
        assert_order(sizes, errors, DECLARED_ORDER)
    assert max_err[-1] < 1e-4


def test_semicircle_matches_poiseuille_at_second_order():
    radius = 0.02
    problem = newtonian_problem(Semicircle(radius))
    sizes, max_err, flux_err = [], [], []
    for n in (8, 16, 32, 64):
        sol = solve_section(problem, nz=2 * n, ny=n, options=QUIET)
        g = sol.grid
        exact = newtonian_semicircle(g.y, g.z, radius, NEWTONIAN.viscosity, problem.forcing)
        sizes.append(n)
        max_err.append(np.abs(sol.velocity - exact).max() / exact.max())
        q = np.pi * problem.forcing * radius**4 / (16 * NEWTONIAN.viscosity)  # half the pipe flux
        flux_err.append(abs(sol.flux - q) / q)
    for errors in (max_err, flux_err):
        assert_order(sizes, errors, DECLARED_ORDER)


@pytest.mark.parametrize("shape", [Rectangle(0.05, 0.01), Semicircle(0.02)],
                         ids=["rectangle", "semicircle"])
def test_linear_law_converges_in_one_newton_step(shape):
    """For a Newtonian fluid the residual is linear in u: one Newton step solves it exactly."""
    problem = newtonian_problem(shape)
    grid = SectionGrid.build(shape, 24, 12)
    state = solve_on_grid(problem, grid, np.zeros(grid.unknown_count), QUIET)
    assert len(state.steps) == 1 and state.steps[0].step_length == 1.0
    assert state.residual < 1e-12
