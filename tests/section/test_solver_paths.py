"""The solver's cost-saving paths (performance) give the same answer as the plain ones.

Each comparison is exact algebra or a converged-solution identity: the reused-ordering LU solves
the same linear system as a fresh splu (round-off), chord steps and the AMG path converge to the
same discrete solution as refactorising Newton (|R|/|F| <= 1e-10 for both, so the solutions agree
to the conditioning times that), and the element-index-last assembly equals the textbook
(e, q, a) einsum form of K and R.
"""

import numpy as np
import pytest
import scipy.sparse as sp

from camber.section import Rectangle, SectionProblem, SolverOptions, solve_section
from camber.section.discretisation import ElementOperators, effective_viscosity
from camber.section.geometry import SectionGrid, Semicircle
from camber.section.linear_algebra import LinearSolver
from camber.section.pressure import gauss_pressure, lithostatic_pressure
from tests.laws import mu_i_law
from tests.section.cases import RHO, SLOPE

pytestmark = pytest.mark.analytic



def _problem(shape=None):
    return SectionProblem(shape or Rectangle(0.05, 0.01), mu_i_law(), SLOPE, RHO)


def _state(problem, nz, ny, seed=0):
    grid = SectionGrid.build(problem.shape, nz, ny)
    ops = ElementOperators.build(grid)
    rng = np.random.default_rng(seed)
    u = 0.3 * rng.random(grid.unknown_count)
    lith = lithostatic_pressure(problem, ops)
    p, grad, _ = gauss_pressure(problem, ops, u, lith)
    return ops, u, p, grad


def test_reused_ordering_lu_solves_the_same_system():
    """Second factorisation on a grid (P K Pᵀ with NATURAL ordering) vs a fresh splu of the
    same K: the solutions agree to round-off, and so does the first one."""
    problem = _problem()
    ops, u, p, grad = _state(problem, 24, 12)
    _, k = ops.assemble(problem.law, u, p, problem.forcing, gradient=grad)
    rhs = np.random.default_rng(1).standard_normal(k.shape[0])
    reference = sp.linalg.spsolve(k.tocsc(), rhs)
    linear = LinearSolver("lu", 1e-10)
    first = linear.factorise(k).solve(rhs)
    second = linear.factorise(k * 1.0).solve(rhs)
    scale = np.abs(reference).max()
    assert np.abs(first - reference).max() <= 1e-10 * scale
    assert np.abs(second - reference).max() <= 1e-10 * scale
    assert linear.lu.inverse is not None  # the second one did use the stored ordering


def test_assembly_equals_textbook_einsum_form():
    """K_ab = Σ_q w [η ∇N_a·∇N_b + κ (∇u·∇N_a)(∇u·∇N_b)] and R_a = Σ_q w η ∇u·∇N_a − f Σ_q w N_a
    written with (e, q, a) einsums, scattered with scipy's COO summation: equal to 1e-13."""
    problem = _problem(Semicircle(0.01))
    ops, u, p, grad = _state(problem, 12, 6, seed=3)
    r, k = ops.assemble(problem.law, u, p, problem.forcing, gradient=grad)
    gz, gy = grad
    eta, kappa = effective_viscosity(problem.law, np.sqrt(gz**2 + gy**2), p)
    dn = gz[..., None] * ops.grad_z + gy[..., None] * ops.grad_y
    w = ops.weight
    ke = (np.einsum("eq,eqa,eqb->eab", w * eta, ops.grad_z, ops.grad_z)
          + np.einsum("eq,eqa,eqb->eab", w * eta, ops.grad_y, ops.grad_y)
          + np.einsum("eq,eqa,eqb->eab", w * kappa, dn, dn))
    re = (np.einsum("eq,eqa->ea", w * eta, dn)
          - problem.forcing * np.einsum("eq,qa->ea", w, ops.shape_values))
    loc = ops.free_index[ops.element_nodes]
    rows = np.repeat(loc, 4, axis=1).ravel()
    cols = np.tile(loc, (1, 4)).ravel()
    keep = (rows >= 0) & (cols >= 0)
    n = ops.free_nodes.size
    k_ref = sp.coo_matrix((ke.ravel()[keep], (rows[keep], cols[keep])), shape=(n, n)).tocsr()
    r_ref = np.bincount(loc.ravel()[loc.ravel() >= 0], weights=re.ravel()[loc.ravel() >= 0],
                        minlength=n)
    assert abs(k - k_ref).max() <= 1e-13 * abs(k_ref).max()
    assert np.abs(r - r_ref).max() <= 1e-13 * np.abs(re).max()


def test_chord_steps_and_amg_path_reach_the_same_solution():
    """μ(I), 64 × 32 rectangle: default (chord steps), chord steps off, and the AMG path on
    every grid (direct_below = 0) all reach |R|/|F| <= 1e-10; their velocities agree to 1e-8
    of max u. The default log records at least one chord step."""
    problem = _problem()
    base = dict(verbose=False, linear_solver="lu")
    default = solve_section(problem, 64, 32, SolverOptions(**base))
    plain = solve_section(problem, 64, 32, SolverOptions(**base, chord_reduction=0.0))
    amg = solve_section(problem, 64, 32, SolverOptions(verbose=False, linear_solver="amg",
                                                       amg_threshold=0, direct_below=0))
    umax = default.velocity.max()
    for other in (plain, amg):
        assert other.residual <= 1e-10
        assert np.abs(other.velocity - default.velocity).max() <= 1e-8 * umax
    assert default.residual <= 1e-10
    assert any(s.kind == "chord" for s in default.newton_steps)
    assert not any(s.kind == "chord" for s in plain.newton_steps)
    assert all(s.linear_iterations >= 1 for s in amg.newton_steps)


def test_a_start_the_law_refuses_is_a_convergence_error():
    """A starting state the law cannot evaluate (here N2 = −0.02 − 0.3 I, whose bed-normal
    pressure fixed point has no admissible solution for a wildly sheared start) ends the solve
    with ConvergenceError naming the grid, not with the law's InputError (which the CLI would
    report as bad input, exit 2)."""
    import pytest

    from camber.errors import ConvergenceError
    from camber.rheology import LinearInI
    from camber.section.solver import solve_on_grid

    law = mu_i_law(n1=LinearInI(-0.05, -0.2), n2=LinearInI(-0.02, -0.3))
    problem = SectionProblem(Rectangle(0.05, 0.01), law, SLOPE, RHO)
    grid = SectionGrid.build(problem.shape, 16, 8)
    wild = 1e3 * np.random.default_rng(1).standard_normal(grid.unknown_count)
    with pytest.raises(ConvergenceError, match="16x8: the law refuses the starting state"):
        solve_on_grid(problem, grid, wild, SolverOptions(verbose=False))


def test_coulomb_wall_jacobian_keeps_the_grid_pattern():
    """With Coulomb walls K is the element part plus the wall-edge matrices, added into K's own
    data: the same numbers as the sparse sum, on the grid's fixed pattern (which the reused LU
    ordering relies on), whatever the values."""
    shape = Rectangle(0.05, 0.01, wall_friction=0.3)
    problem = _problem(shape)
    ops, u, p, grad = _state(problem, 12, 6)
    wall_p = problem.normal_weight * (ops.grid.surface_height - ops.wall["y"])
    common = dict(wall_pressure=wall_p, wall_friction=0.3, slip_regularisation=1e-5)
    _, k = ops.assemble(problem.law, u, p, problem.forcing, **common)
    _, bulk = ops.assemble(problem.law, u, p, problem.forcing)
    w, eps = ops.wall, 1e-5
    slip = ops.full_field(u)[w["nodes"]] @ w["shape"].T  # u at the edge Gauss points
    derivative = eps**2 / (slip**2 + eps**2) ** 1.5  # d/du of u/sqrt(u² + ε²)
    edge = np.einsum("eq,qa,qb->eab", w["weight"] * 0.3 * wall_p * derivative,
                     w["shape"], w["shape"])
    rows, cols = np.repeat(w["loc"], 2, axis=1).ravel(), np.tile(w["loc"], (1, 2)).ravel()
    ok = (rows >= 0) & (cols >= 0)
    n = ops.free_nodes.size
    reference = bulk + sp.csr_matrix((edge.ravel()[ok], (rows[ok], cols[ok])), shape=(n, n))
    assert abs(k - reference).max() <= 1e-12 * abs(reference).max()
    assert np.array_equal(k.indptr, ops.pattern.indptr)
    assert np.array_equal(k.indices, ops.pattern.indices)
