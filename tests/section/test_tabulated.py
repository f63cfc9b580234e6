"""The `tabulated` cross-section b(z), beside rectangle, semicircle and parabola
(docs/numerics/section.md §1).

Exact identity: a table that samples the parabola at the grid's own columns gives the same
grid as `Parabola` (PCHIP passes through the samples and preserves their shape, so the
deepest point is the sampled one), hence the same discrete solution, to round-off. Tables
whose samples fall between the grid columns test the interpolation: the flux error is the
PCHIP error of the bed and falls with the table spacing.
"""

import numpy as np
import pytest
import xarray as xr

from camber.cli import main
from camber.section import Parabola, SectionProblem, Tabulated, solve_section
from tests.convergence import assert_order
from tests.laws import mu_i_law
from tests.section.cases import QUIET, RHO, SLOPE
from tests.section.test_cli import CONFIG

pytestmark = [pytest.mark.analytic, pytest.mark.convergence, pytest.mark.cli]

WIDTH, DEPTH = 0.05, 0.01


def _solve(shape, nz=32, ny=16):
    return solve_section(SectionProblem(shape, mu_i_law(), SLOPE, RHO), nz, ny, QUIET)


def test_table_on_the_grid_columns_is_the_parabola():
    parabola = Parabola(WIDTH, DEPTH)
    z = parabola.column_positions(32)
    table = _solve(Tabulated(tuple(z), tuple(parabola.bed_depth(z))))
    exact = _solve(parabola)
    assert np.abs(table.grid.y - exact.grid.y).max() <= 1e-15
    assert np.abs(table.velocity - exact.velocity).max() <= 1e-9 * np.abs(exact.velocity).max()
    assert abs(table.flux / exact.flux - 1) <= 1e-9


def test_finer_table_interpolates_the_parabola():
    """Tables of 51, 101, 201 samples, grid columns (48) between the samples: the flux differs
    from the parabola's on the same grid only by the PCHIP error of the bed, which falls at
    about third order (measured 1.06e-5, 1.31e-6, 1.28e-7; local orders 3.0 and 3.4)."""
    parabola = Parabola(WIDTH, DEPTH)
    exact = _solve(parabola, nz=48, ny=16).flux
    intervals, errors = (50, 100, 200), []
    for n in intervals:
        z = np.linspace(-WIDTH / 2, WIDTH / 2, n + 1)
        table = _solve(Tabulated(tuple(z), tuple(parabola.bed_depth(z))), nz=48, ny=16)
        errors.append(abs(table.flux / exact - 1))
    assert errors[0] < 1e-4
    # declared 3 (PCHIP), at least 2.5: looser than the project rule below, faster allowed
    assert_order(intervals, errors, 3.0, tolerance=(0.5, np.inf))


def test_tabulated_config_reaches_the_solver(tmp_path):
    """`shape = "tabulated"` with unit-carrying lists in the TOML: the command's flux is that of
    the same table solved directly."""
    parabola = Parabola(WIDTH, DEPTH)
    z = parabola.column_positions(16)
    b = parabola.bed_depth(z)
    lists = ", ".join(f'"{v * 1e3:.17g} mm"' for v in z), ", ".join(f'"{v * 1e3:.17g} mm"'
                                                                      for v in b)
    cfg = tmp_path / "t.toml"
    geometry = f'shape = "tabulated"\nz = [{lists[0]}]\nbed_depth = [{lists[1]}]'
    cfg.write_text(CONFIG.replace('shape = "rectangle"\nwidth = "50 mm"\ndepth = "10 mm"', geometry)
                   .replace("nz = 24\nny = 12", "nz = 16\nny = 8"))
    out = tmp_path / "t.nc"
    assert main(["section", str(cfg), "--out", str(out), "--quiet"]) == 0
    from camber.rheology import NewtonianFluid

    direct = solve_section(SectionProblem(Tabulated(tuple(z), tuple(b)),
                                          NewtonianFluid(viscosity=1.0), SLOPE, 1000.0), 16, 8,
                           QUIET)
    ds = xr.open_dataset(out, engine="h5netcdf")
    assert abs(float(ds.flux) / direct.flux - 1) <= 1e-9
    ds.close()
