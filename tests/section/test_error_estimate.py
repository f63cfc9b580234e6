"""The discretisation-error estimate of the section solver (camber.section.error_estimate).

Unit tests of the three-grid estimate on sequences with known limits, then its reliability on
the validation cases with exact solutions: the estimate must bound the true error of the flux
and of the maximum surface velocity, and not exceed it by more than a factor 4 (a useless
bound would pass the first test). The ratios estimate/true error quoted in the docstrings are
measured; docs/numerics/section.md §5 lists them.
"""

import numpy as np
import pytest

from camber.rheology import NewtonianFluid
from camber.section import Rectangle, SectionProblem, Semicircle, SolverOptions, solve_section
from camber.section.analytic import newtonian_rectangle, newtonian_rectangle_flux
from camber.section.error_estimate import SAFETY_FACTOR, richardson_estimate, sequence_estimates
from camber.section.geometry import Grading
from tests.laws import bagnold_profile, mu_i_law
from tests.section.cases import (
    GRADED,
    NEWTONIAN,
    QUIET,
    RHO,
    SINGULAR,
    SLOPE,
    newtonian_problem,
)

ESTIMATE = SolverOptions(verbose=False, error_estimate=True)


@pytest.mark.analytic
@pytest.mark.parametrize("order", [1.1, 1.5, 2.0])
def test_richardson_recovers_order_and_limit_of_a_power_sequence(order):
    """f_k = 3 + 0.7 h_k^P, h = 1/4, 1/8, 1/16: the observed order is P, the extrapolated value
    3, and the estimate F_s times the true error (exact identities of Richardson's formula)."""
    f = [3 + 0.7 * h**order for h in (1 / 4, 1 / 8, 1 / 16)]
    e = richardson_estimate(f)
    assert e.status == "asymptotic"
    assert e.observed_order == pytest.approx(order, abs=1e-12)
    assert e.extrapolated == pytest.approx(3.0, abs=1e-12)
    assert e.error == pytest.approx(SAFETY_FACTOR * 0.7 / 16**order, rel=1e-9)


@pytest.mark.analytic
def test_richardson_caps_the_order_at_the_formal_order():
    """f = 1 + h³ (order 3 > the formal 2 of Q1): the estimate uses order 2, larger than the
    true error (the cap is conservative)."""
    f = [1 + h**3 for h in (1 / 4, 1 / 8, 1 / 16)]
    e = richardson_estimate(f)
    assert e.observed_order == pytest.approx(3.0, abs=1e-12) and e.order_used == 2.0
    assert e.error > 1 / 16**3


@pytest.mark.parametrize("values", [[1.0, 1.1, 1.05], [1.0, 1.1, 1.3]],
                         ids=["oscillating", "diverging"])
@pytest.mark.unit
def test_richardson_without_an_observed_order_is_the_largest_change(values):
    e = richardson_estimate(values)
    assert e.status == "not asymptotic" and np.isnan(e.observed_order)
    assert e.error == pytest.approx(SAFETY_FACTOR * max(abs(np.diff(values))))
    assert e.extrapolated == values[-1]


@pytest.mark.unit
def test_richardson_of_an_unchanged_value_is_zero():
    e = richardson_estimate([2.0, 2.5, 2.5])
    assert e.status == "converged" and e.error == 0.0


@pytest.mark.unit
def test_richardson_refuses_bad_input():
    with pytest.raises(ValueError, match="three finite values"):
        richardson_estimate([1.0, np.nan, 2.0])
    with pytest.raises(ValueError, match="three finite values"):
        richardson_estimate([1.0, 2.0])


def _check_bound(estimate, true_error, efficiency=4.0):
    assert estimate.error >= true_error, (estimate, true_error)
    assert estimate.error <= efficiency * true_error, (estimate, true_error)


@pytest.mark.analytic
@pytest.mark.parametrize("grading", [None, GRADED], ids=["uniform", "graded"])
def test_estimate_bounds_the_true_error_newtonian_rectangle(grading):
    """Newtonian rectangle (Fourier series), 64 × 32 from 16 × 8 and 32 × 16: estimate / true
    error measured 1.25 (flux) and 1.25 (max U) on the uniform grid, 1.27 and 1.25 graded
    (observed orders 2.00 and 1.98)."""
    width, depth = 0.05, 0.02
    problem = newtonian_problem(Rectangle(width, depth))
    sol = solve_section(problem, 64, 32, ESTIMATE, grading=grading)
    est = sol.discretisation_error
    q = newtonian_rectangle_flux(width, depth, NEWTONIAN.viscosity, problem.forcing)
    u_max = float(newtonian_rectangle(depth, 0.0, width, depth, NEWTONIAN.viscosity,
                                      problem.forcing))
    assert est["flux"].status == "asymptotic"
    assert abs(est["flux"].observed_order - 2) < 0.1
    _check_bound(est["flux"], abs(sol.flux - q))
    _check_bound(est["max_surface_velocity"], abs(sol.surface_velocity.max() - u_max))


@pytest.mark.analytic
def test_estimate_bounds_the_true_error_newtonian_semicircle():
    """Poiseuille half-pipe, 64 × 32 (arc columns): flux Q = π f R⁴/(16 η), max U = f R²/(4 η);
    measured estimate / true error 1.26 (flux) and 1.26 (max U), observed order 1.98."""
    radius = 0.02
    problem = newtonian_problem(Semicircle(radius))
    sol = solve_section(problem, 64, 32, ESTIMATE)
    est = sol.discretisation_error
    q = np.pi * problem.forcing * radius**4 / (16 * NEWTONIAN.viscosity)
    u_max = problem.forcing * radius**2 / (4 * NEWTONIAN.viscosity)
    _check_bound(est["flux"], abs(sol.flux - q))
    _check_bound(est["max_surface_velocity"], abs(sol.surface_velocity.max() - u_max))


@pytest.mark.analytic
def test_estimate_bounds_the_surface_velocity_error_of_bagnold():
    """μ(I), W/h = 50 (no-slip walls far from the centre): max U against the Bagnold surface
    velocity (docs/references.md, Bagnold formula, computed in tests/laws.py), graded grid
    400 × 32 from 100 × 8 and 200 × 16. The walls change U at the centre by far less than the
    discretisation error here; measured estimate / true error 1.31 (observed order 1.92)."""
    h = 5e-3
    problem = SectionProblem(Rectangle(50 * h, h), mu_i_law(), SLOPE, RHO)
    sol = solve_section(problem, 400, 32, ESTIMATE, grading=Grading(surface=2.0))
    exact = float(bagnold_profile(np.array([h]), h, SLOPE)[0])
    _check_bound(sol.discretisation_error["max_surface_velocity"],
                 abs(sol.surface_velocity.max() - exact))


@pytest.mark.unit
def test_estimate_is_stored_in_the_dataset():
    """The Dataset holds the estimates with their order and status, and the max U they refer
    to; the values on the three grids are those of independent solves on those grids."""
    problem = newtonian_problem(Rectangle(0.05, 0.02))
    sol = solve_section(problem, 32, 16, ESTIMATE)
    ds = sol.to_dataset()
    flux = ds["flux_error_estimate"]
    assert float(flux.values) == sol.discretisation_error["flux"].error
    assert flux.attrs["units"] == "m3 s-1" and flux.attrs["status"] == "asymptotic"
    assert float(ds["max_surface_velocity"]) == sol.surface_velocity.max()
    coarse = [solve_section(problem, n, n // 2, QUIET).flux
              for n in (8, 16)]
    np.testing.assert_allclose(flux.attrs["values_on_grids_coarsest_first"],
                               [*coarse, sol.flux], rtol=1e-9)


@pytest.mark.unit
def test_no_estimate_without_three_nested_grids():
    """An odd cell count ends the grid sequence: no estimate, and none in the Dataset."""
    problem = newtonian_problem(Rectangle(0.05, 0.02))
    sol = solve_section(problem, 30, 15, ESTIMATE)
    assert sol.discretisation_error is None
    assert "flux_error_estimate" not in sol.to_dataset()
    assert sequence_estimates([sol, sol]) is None


@pytest.mark.convergence
@pytest.mark.slow
def test_estimate_bounds_the_true_error_on_the_singular_case():
    """μ(I), no-slip, 100 × 10 mm (docs §3): reference = the graded 640 × 256 solve
    (4:1 cells), Richardson-extrapolated with its observed order (flux 1.76485e-4 m³/s, max U
    0.368308 m/s, own estimates 1.5e-5 and 6.4e-6 relative). The estimate must cover the
    difference to the reference plus the reference's own estimate. Measured estimate / true
    error: uniform 320 × 32 (observed orders 1.24 and 1.45) 1.14 (flux) and 1.32 (max U);
    graded 640 × 64 (orders 1.90, 1.97) 1.34 and 1.26."""
    ref = solve_section(SINGULAR, 640, 256, ESTIMATE, grading=GRADED)
    for sol in (solve_section(SINGULAR, 320, 32, ESTIMATE),
                solve_section(SINGULAR, 640, 64, ESTIMATE, grading=GRADED)):
        for name, value in (("flux", sol.flux),
                            ("max_surface_velocity", sol.surface_velocity.max())):
            reference = ref.discretisation_error[name]
            true = abs(value - reference.extrapolated) + reference.error
            _check_bound(sol.discretisation_error[name], true)


@pytest.mark.cli
def test_command_prints_the_datasets_estimate_and_takes_grading(tmp_path, capsys):
    """``camber section`` with ``[grid] grading`` and the default ``error_estimate = true``:
    the printed estimate is the Dataset's, which is that of the library solve on the same
    graded grid; a bad grading names the field (exit 2, nothing written)."""
    import re

    import xarray as xr

    from camber.cli import main
    from tests.section.test_cli import CONFIG

    text = CONFIG.replace("nz = 24\nny = 12", 'nz = 32\nny = 16\ngrading = "surface_and_walls"')
    cfg = tmp_path / "s.toml"
    cfg.write_text(text)
    out = tmp_path / "s.nc"
    assert main(["section", str(cfg), "--out", str(out), "--quiet"]) == 0
    line = capsys.readouterr().out.splitlines()[-1]
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        err = float(ds["flux_error_estimate"])
        assert ds.attrs["grid_grading_walls"] == 2.0
    assert re.search(rf"flux {err:.2g} ", line), line
    law = NewtonianFluid(viscosity=1.0)
    problem = SectionProblem(Rectangle(0.05, 0.01), law, SLOPE, 1000.0)
    sol = solve_section(problem, 32, 16, ESTIMATE, grading=GRADED)
    assert err == pytest.approx(sol.discretisation_error["flux"].error, rel=1e-9)
    cfg.write_text(text.replace('"surface_and_walls"', '"walls"'))
    assert main(["section", str(cfg), "--out", str(tmp_path / "t.nc"), "--quiet"]) == 2
    assert "grid.grading" in capsys.readouterr().err
    assert not (tmp_path / "t.nc").exists()
