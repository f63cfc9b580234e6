"""The primal–dual Newton method of the section solver (camber.section.primal_dual).

Reference: Chan, Golub & Mulet (1999), SIAM J. Sci. Comput. 20, 1964–1977, "A nonlinear
primal-dual method for total variation-based image restoration": Newton on the primal variable
u and the flux direction w = ∇u/γ̇_δ together, w eliminated pointwise. The tests check the
linear algebra of that elimination against central finite differences of the extended system

    R_a(u, w) = Σ w_q |J| [τ(γ̇, p) w·∇N_a − f N_a],      G(u, w) = γ̇_δ w − ∇u,

written out here independently of camber's assembly, and that both Newton variants solve the
same discrete equations.
"""

import numpy as np
import pytest

from camber.errors import InputError
from camber.section import Rectangle, SectionProblem, Semicircle, SolverOptions, solve_section
from camber.section.primal_dual import consistent_direction, direction_update
from tests.laws import every_law, mu_i_law
from tests.section.test_jacobian import _state

pytestmark = pytest.mark.analytic

LAWS = every_law()
SHAPES = {"rectangle": Rectangle(0.05, 0.01), "semicircle": Semicircle(0.02)}


def _delta(law):
    return float(getattr(law, "shear_rate_regularisation", None) or 0.0)


def _extended_residual(ops, law, u, w, p, forcing):
    """R(u, w) of the module docstring at the free nodes (N)."""
    gz, gy = ops.gradient(ops.full_field(u))
    tau = np.asarray(law.viscometric(np.sqrt(gz**2 + gy**2), p).shear_stress, dtype=float)
    flux = ops.weight * tau  # (e, q)
    element = (np.einsum("eq,eqa->ea", flux * w[0], ops.grad_z)
               + np.einsum("eq,eqa->ea", flux * w[1], ops.grad_y)
               - forcing * ops.load_shape)
    full = np.zeros(ops.grid.node_count)
    np.add.at(full, ops.element_nodes, element)
    return full[ops.free_nodes]


def _flux_equation(ops, law, u, w):
    """G(u, w) = γ̇_δ w − ∇u at the Gauss points, both components (s⁻¹)."""
    gz, gy = ops.gradient(ops.full_field(u))
    g_delta = np.sqrt(gz**2 + gy**2 + _delta(law) ** 2)
    return g_delta * w[0] - gz, g_delta * w[1] - gy


def _perturbed_direction(ops, law, u, rng, size=0.3):
    """A dual field off the consistent one (|w| < 1)."""
    gz, gy = ops.gradient(ops.full_field(u))
    wz, wy = consistent_direction(gz, gy, _delta(law))
    wz = wz + size * rng.uniform(-1, 1, wz.shape)
    wy = wy + size * rng.uniform(-1, 1, wy.shape)
    scale = np.maximum(1.0, np.sqrt(wz**2 + wy**2) / 0.95)
    return wz / scale, wy / scale


@pytest.mark.parametrize("name", list(LAWS))
@pytest.mark.parametrize("shape", list(SHAPES.values()), ids=list(SHAPES))
def test_consistent_direction_gives_the_exact_jacobian(name, shape, rng):
    """At w = ∇u/γ̇_δ the primal–dual tangent is the exact Jacobian K (to round-off)."""
    law = LAWS[name]
    ops, problem, u, p, extra = _state(shape, law, rng)
    gz, gy = ops.gradient(ops.full_field(u))
    w = consistent_direction(gz, gy, _delta(law))
    _, k = ops.assemble(law, u, p, problem.forcing, **extra)
    _, k_pd = ops.assemble(law, u, p, problem.forcing, direction=w, **extra)
    assert abs(k_pd - k).max() <= 1e-12 * abs(k).max()


# the laws whose κ is not identically 0 (for the Newtonian and second-order fluids without a
# regularisation, κ ≡ 0 and K^pd = K whatever w: the consistency test covers them)
GRANULAR = [name for name in LAWS if name not in ("newtonian", "second_order_fluid")]


@pytest.mark.parametrize("name", GRANULAR)
@pytest.mark.parametrize("shape", list(SHAPES.values()), ids=list(SHAPES))
def test_tangent_is_the_newton_matrix_of_the_extended_system(name, shape, rng):
    """K^pd v = ∂R/∂u v − ∂R/∂w [(∂G/∂u v)/γ̇_δ] (the Schur complement after eliminating w,
    ∂G/∂w = γ̇_δ 1), each derivative by central differences, to 1e-7 relative, at a dual
    field w that is not ∇u/γ̇_δ (there K^pd differs from K by far more than the tolerance)."""
    law = LAWS[name]
    ops, problem, u, p, _ = _state(shape, law, rng)
    f = problem.forcing
    w = _perturbed_direction(ops, law, u, rng)
    _, k_pd = ops.assemble(law, u, p, f, direction=w)
    gz, gy = ops.gradient(ops.full_field(u))
    g_delta = np.sqrt(gz**2 + gy**2 + _delta(law) ** 2)
    for _ in range(3):
        v = rng.standard_normal(u.size)
        eps = 1e-6 * np.abs(u).max() / np.abs(v).max()
        du_r = (_extended_residual(ops, law, u + eps * v, w, p, f)
                - _extended_residual(ops, law, u - eps * v, w, p, f)) / (2 * eps)
        gp = _flux_equation(ops, law, u + eps * v, w)
        gm = _flux_equation(ops, law, u - eps * v, w)
        y = [(a - b) / (2 * eps) / g_delta for a, b in zip(gp, gm, strict=True)]
        eps_w = 1e-6 / max(np.abs(y[0]).max(), np.abs(y[1]).max())
        wp = (w[0] + eps_w * y[0], w[1] + eps_w * y[1])
        wm = (w[0] - eps_w * y[0], w[1] - eps_w * y[1])
        dw_r = (_extended_residual(ops, law, u, wp, p, f)
                - _extended_residual(ops, law, u, wm, p, f)) / (2 * eps_w)
        expected = du_r - dw_r
        assert np.linalg.norm(k_pd @ v - expected) <= 1e-7 * np.linalg.norm(expected)
    _, k = ops.assemble(law, u, p, f)
    assert abs(k_pd - k).max() > 1e-3 * abs(k).max()


def test_wall_term_is_the_same_in_both_tangents(rng):
    """With Coulomb walls the primal–dual tangent adds the same wall-edge matrices as the exact
    Jacobian (they do not involve w)."""
    law = LAWS["mu_i"]
    shape = Rectangle(0.05, 0.01, wall_friction=0.3)
    ops, problem, u, p, extra = _state(shape, law, rng, coulomb=True)
    w = _perturbed_direction(ops, law, u, rng)
    f = problem.forcing
    bare = dict(extra, wall_friction=0.0)
    walls_pd = (ops.assemble(law, u, p, f, direction=w, **extra)[1]
                - ops.assemble(law, u, p, f, direction=w, **bare)[1])
    k = ops.assemble(law, u, p, f, **extra)[1]
    walls = k - ops.assemble(law, u, p, f, **bare)[1]
    assert abs(walls).max() > 1e-10 * abs(k).max()  # 1e3 times the tolerance below
    # both differences are taken from matrices of size |K|: equal to round-off of that size
    assert abs(walls_pd - walls).max() <= 1e-13 * abs(k).max()


@pytest.mark.parametrize("name", ["mu_i", "granular_second_order", "newtonian"])
def test_direction_update_is_the_newton_step_of_the_flux_equation(name, rng):
    """w + δw = w − [G(u, w) + ∂G/∂u δu]/γ̇_δ (central differences), divided by
    max(1, |w + δw|) (the projection onto |w| <= 1, which keeps |w| <= 1 for any step)."""
    law = LAWS[name]
    ops, _, u, _, _ = _state(Rectangle(0.05, 0.01), law, rng)
    w = _perturbed_direction(ops, law, u, rng, size=0.05)
    du = 1e-3 * np.abs(u).max() * rng.standard_normal(u.size)
    gz, gy = ops.gradient(ops.full_field(u))
    sz, sy = ops.gradient(ops.full_field(du))
    g_delta = np.sqrt(gz**2 + gy**2 + _delta(law) ** 2)
    eps = 1e-4
    g0 = _flux_equation(ops, law, u, w)
    gp = _flux_equation(ops, law, u + eps * du, w)
    gm = _flux_equation(ops, law, u - eps * du, w)
    expected = [wc - (g + (a - b) / (2 * eps)) / g_delta
                for wc, g, a, b in zip(w, g0, gp, gm, strict=True)]
    scale = np.maximum(1.0, np.sqrt(expected[0] ** 2 + expected[1] ** 2))
    new = direction_update(w, gz, gy, sz, sy, _delta(law))
    assert 0.1 < np.mean(scale == 1.0) < 0.9  # both cases occur
    for got, want in zip(new, expected, strict=True):
        assert np.abs(got - want / scale).max() <= 1e-7
    big = direction_update(w, gz, gy, 1e3 * sz, 1e3 * sy, _delta(law))
    assert np.sqrt(big[0] ** 2 + big[1] ** 2).max() <= 1 + 1e-14


@pytest.mark.parametrize("shape", [Rectangle(0.05, 0.01), Rectangle(0.05, 0.01, wall_friction=0.3),
                                   Semicircle(0.02)], ids=["rectangle", "coulomb", "semicircle"])
def test_primal_dual_and_exact_newton_solve_the_same_equations(shape):
    """Same grid, same residual, same tolerance: the two Newton variants give one solution
    (to 1e-8 of max u, the size of a 1e-10 relative residual)."""
    problem = SectionProblem(shape, mu_i_law(), np.radians(25), 1500.0)
    sols = {m: solve_section(problem, 32, 16, SolverOptions(verbose=False, newton=m))
            for m in ("primal_dual", "exact")}
    a, b = sols["primal_dual"].u_free, sols["exact"].u_free
    assert np.abs(a - b).max() <= 1e-8 * np.abs(b).max()
    assert all(s.residual <= 1e-10 for s in sols.values())


@pytest.mark.parametrize("shape", [Rectangle(0.05, 0.01), Semicircle(0.01)],
                         ids=["rectangle", "semicircle"])
def test_primal_dual_newton_converges_superlinearly(shape):
    """The solver's handling of w (updated from the gradient before the step and the full
    direction, projected, restarted per grid): with chord steps off, μ(I) on 64 × 32 ends with
    Newton's fast convergence, order >= 1.5 over the last three residuals above 1e-13
    (measured 1.87 and 2.08; with w never updated the same solves converge linearly, at a
    rate of 0.5 to 0.7 per step, in more than 40 steps)."""
    problem = SectionProblem(shape, mu_i_law(), np.radians(25), 1500.0)
    sol = solve_section(problem, 64, 32, SolverOptions(verbose=False, chord_reduction=0,
                                                       tolerance=1e-12))
    fine = [s.residual for s in sol.newton_steps if s.nz == 64]
    assert len(fine) <= 10
    r1, r2, r3 = [r for r in fine if r > 1e-13][-3:]
    assert np.log(r3 / r2) / np.log(r2 / r1) >= 1.5


def test_unknown_newton_method_is_refused():
    with pytest.raises(InputError, match="newton"):
        SolverOptions(newton="secant")


@pytest.mark.parametrize("field, value", [("chord_steps", 0), ("max_iterations", 2.5),
                                          ("coarse_direct_below", -1),
                                          ("coarse_tolerance", 1.5)])
def test_bad_solver_option_is_named(field, value):
    with pytest.raises(InputError, match=field):
        SolverOptions(**{field: value})


@pytest.mark.slow
def test_primal_dual_newton_clears_the_corner_stall():
    """The benchmark problem (docs/numerics/section.md §6: μ(I), no-slip 100 × 10 mm rectangle,
    θ = 25°, δ = 1e-3 s⁻¹) at 512 × 256, where the exact (primal) Newton stalls at the wall–surface
    corner and needs the energy line search (docs/numerics/section.md §4, measured 8 energy
    steps): the primal–dual Newton takes full steps after the first one, with no energy or
    Kačanov step, and factorises at most 6 times on the finest grid (measured: 5)."""
    law = mu_i_law()
    problem = SectionProblem(Rectangle(0.1, 0.01), law, np.radians(25), 0.6 * 2500.0)
    options = SolverOptions(verbose=False, linear_solver="lu")
    sol = solve_section(problem, 512, 256, options)
    fine = [s for s in sol.newton_steps if s.nz == 512]
    assert not [s for s in fine if s.kind in ("energy", "picard")]
    assert all(s.step_length == 1.0 for s in fine[1:])
    assert sum(s.kind == "newton" for s in fine) <= 6
    primal = solve_section(problem, 512, 256, SolverOptions(verbose=False, linear_solver="lu",
                                                            newton="exact"))
    assert any(s.kind == "energy" for s in primal.newton_steps if s.nz == 512)
