"""Graded grids (camber.section.geometry.Grading) and the orders they reach.

The singular case is the one of docs/numerics/section.md §3 (μ(I) of glass beads, bulk density
1500 kg/m³, rectangle 100 × 10 mm, no-slip bed and walls, 25°, δ = 1e-3 s⁻¹): on uniform grids
the flux converges at order ≈ 1.2 and the maximum surface velocity at ≈ 1.5 (the pressure
vanishes at the surface, U(z) jumps at the wall–surface corners); graded toward the surface and
the walls both converge at order ≈ 2. Orders are in the number of cells per direction
(refinement ratio 2), from successive differences (Richardson).
"""

import math

import numpy as np
import pytest

from camber.errors import InputError
from camber.section import Rectangle, SectionGrid, Semicircle, solve_section
from camber.section.analytic import newtonian_rectangle, newtonian_rectangle_flux
from camber.section.geometry import Grading
from tests.convergence import assert_order, local_orders
from tests.section.cases import GRADED, NEWTONIAN, QUIET, SINGULAR, newtonian_problem


@pytest.mark.analytic
@pytest.mark.parametrize("grading", [GRADED, Grading(3.0, 1.5, 0.5), Grading(1.0, 4.0, 0.1)])
def test_maps_are_monotone_symmetric_and_nested(grading):
    """s and ζ run from 0 to 1, increase, ζ is mirror-symmetric, and the maps of n/2 cells are
    every other node of those of n cells (the grid sequence stays nested)."""
    for n in (8, 32):
        s, zeta = grading.depth_coordinate(n), grading.cross_coordinate(n)
        for x in (s, zeta):
            assert x[0] == 0.0 and x[-1] == 1.0 and np.all(np.diff(x) > 0)
        np.testing.assert_allclose(zeta + zeta[::-1], 1.0, atol=1e-15)
        np.testing.assert_allclose(s[::2], grading.depth_coordinate(n // 2), atol=1e-15)
        np.testing.assert_allclose(zeta[::2], grading.cross_coordinate(n // 2), atol=1e-15)


@pytest.mark.analytic
def test_cell_sizes_follow_the_power_law():
    """The first cell at the surface has depth n^(−β_s), the first at a wall width
    c t_b^(1 − β_w) n^(−β_w)/β_w (the map's definition); ζ is C¹ at the band edge (adjacent cells
    differ by O(1/n) there)."""
    g = GRADED
    for n in (40, 80):
        assert g.depth_coordinate(n)[1] == pytest.approx(n**-2.0, rel=1e-12)
        c = 0.5 / (0.5 - 0.2 * (1 - 1 / 2.0))
        assert g.cross_coordinate(n)[1] == pytest.approx(c * 0.2**-1.0 * n**-2.0 / 2.0, rel=1e-9)
    h = np.diff(g.cross_coordinate(400))  # band edge at t = 0.2: between cells 79 and 80
    assert abs(h[80] / h[79] - 1) < 0.02 and abs(h[81] / h[80] - 1) < 0.01


@pytest.mark.parametrize("field, value", [("surface", 0.5), ("walls", 5.0),
                                          ("wall_band", 0.0), ("wall_band", 0.7)])
@pytest.mark.unit
def test_bad_grading_names_the_field(field, value):
    with pytest.raises(InputError, match=f"grading.{field}"):
        Grading(**{field: value})


@pytest.mark.analytic
def test_graded_grid_coarsens_to_every_other_node():
    grid = SectionGrid.build(Rectangle(0.1, 0.01), 40, 16, GRADED)
    coarse = grid.coarsened()
    assert coarse.grading == GRADED
    np.testing.assert_array_equal(coarse.z, grid.z[::2, ::2])
    np.testing.assert_allclose(coarse.y, grid.y[::2, ::2], rtol=0, atol=1e-18)
    assert SectionGrid.build(Rectangle(0.1, 0.01), 40, 16, Grading()).grading is None


@pytest.mark.analytic
def test_graded_semicircle_keeps_its_bed_nodes_on_the_arc():
    grid = SectionGrid.build(Semicircle(0.01), 32, 16, GRADED)
    r = np.hypot(grid.z[-1], grid.y[-1] - 0.01)
    np.testing.assert_allclose(r, 0.01, rtol=1e-12)


@pytest.mark.convergence
def test_graded_newtonian_rectangle_is_second_order():
    """A smooth case stays at the scheme's order 2 on the graded grid (Fourier series; flux and
    max U errors over 16 × 8 … 128 × 64 fitted within 0.15 of 2)."""
    width, depth = 0.05, 0.02
    problem = newtonian_problem(Rectangle(width, depth))
    q = newtonian_rectangle_flux(width, depth, NEWTONIAN.viscosity, problem.forcing)
    u = float(newtonian_rectangle(depth, 0.0, width, depth, NEWTONIAN.viscosity, problem.forcing))
    sizes, eq, eu = [], [], []
    for n in (8, 16, 32, 64):
        sol = solve_section(problem, 2 * n, n, QUIET, grading=GRADED)
        sizes.append(n)
        eq.append(abs(sol.flux - q) / q)
        eu.append(abs(sol.surface_velocity.max() - u) / u)
    assert_order(sizes, eq, 2.0, tolerance=0.15)
    assert_order(sizes, eu, 2.0, tolerance=0.15)


def _differences(grading, cells):
    flux, umax = [], []
    for nz, ny in cells:
        sol = solve_section(SINGULAR, nz, ny, QUIET, grading=grading)
        flux.append(sol.flux)
        umax.append(sol.surface_velocity.max())
    return np.abs(np.diff(flux)), np.abs(np.diff(umax))


@pytest.mark.convergence
def test_graded_grid_restores_order_two_on_the_singular_case():
    """The singular case with cells 4 × as long across as deep, 40 × 16, 80 × 32, 160 × 64:
    graded, the flux and max U converge at order >= 1.8 (measured 1.87 and 2.01); uniform, on
    the same cells, the flux at 1.04 (asserted < 1.5; max U 1.73 on these coarse cells, 1.45–1.48
    on the square cells of the full study)."""
    cells = [(40, 16), (80, 32), (160, 64)]
    dq, du = _differences(GRADED, cells)
    for differences in (dq, du):  # at least 2 − 0.2
        assert_order([1, 2], differences, 2.0, tolerance=(0.2, math.inf))
    dq, _ = _differences(None, cells)
    assert local_orders(dq)[0] < 1.5, dq


@pytest.mark.convergence
@pytest.mark.slow
def test_singular_case_orders_full_study():
    """The benchmark's grids (square cells) 80 × 8 … 1280 × 128. Measured local orders: uniform,
    flux 1.24, 1.19 (to 640 × 64), max U 1.45, 1.48; graded, flux 1.86, 1.90, 2.00 and max U
    1.94, 1.97, 1.98. Asserted: graded >= 1.8 at every step, uniform < 1.5."""
    dq, du = _differences(GRADED, [(80, 8), (160, 16), (320, 32), (640, 64), (1280, 128)])
    for differences in (dq, du):  # every local order at least 2 − 0.2
        assert_order([1, 2, 4, 8], differences, 2.0, tolerance=(0.2, math.inf), local=True)
    dq, du = _differences(None, [(80, 8), (160, 16), (320, 32), (640, 64)])
    assert np.all(local_orders(dq) < 1.5) and np.all(local_orders(du) < 1.55), (dq, du)


@pytest.mark.unit
@pytest.mark.parametrize("grading, field", [
    ({"surface": "x"}, "grid.grading.surface"), ({"walls": 9}, "grid.grading.walls"),
    ({"bogus": 1}, "grid.grading"), ("nope", "grid.grading")])
def test_toml_grading_errors_name_the_key(grading, field):
    from camber.section.config import Grid

    with pytest.raises(InputError, match=field.replace(".", r"\.") + ":"):
        Grid(nz=8, ny=4, grading=grading).grading_spec()


@pytest.mark.unit
def test_toml_grading_names_and_table():
    from camber.section.config import Grid

    assert Grid(nz=8, ny=4).grading_spec() is None
    assert Grid(nz=8, ny=4, grading="surface_and_walls").grading_spec() == GRADED
    assert Grid(nz=8, ny=4, grading={"surface": 2}).grading_spec() == Grading(surface=2.0)
