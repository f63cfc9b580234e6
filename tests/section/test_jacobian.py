"""Validation 3: the Newton Jacobian is the exact derivative of the residual.

Row 3 of the validation table of docs/numerics/section.md §5. Reference: central finite
differences of the discrete residual R(u) at fixed pressure (the Jacobian is exact at fixed p;
p is re-evaluated from u between Newton steps, see camber.section.solver). Central differences
have truncation error O(ε²) and round-off O(|R| 1e-16/ε). Measured for μ(I) in the semicircle:
the discrepancy falls as ε² (1.7e-3, 1.7e-5, 1.7e-7, 1.7e-9 for ε = 1e-3 ... 1e-6 of the field
scale; the constant is large where γ̇ ~ δ), so at ε = 1e-6 what remains (< 2e-9) is
truncation, well below the 1e-7 tolerance. The largest
discrepancy of all cases is 3.0e-8, for N2(I) in the semicircle (measured).
"""

import numpy as np
import pytest

from camber.section import Rectangle, SectionGrid, SectionProblem, Semicircle
from camber.section.discretisation import ElementOperators
from camber.section.pressure import pressure_from_bed_normal_balance
from tests.laws import every_law

pytestmark = pytest.mark.analytic

LAWS = every_law()


def _state(shape, law, rng, coulomb=False):
    grid = SectionGrid.build(shape, 12, 6)
    ops = ElementOperators.build(grid)
    problem = SectionProblem(shape, law, slope=np.radians(25), density=1500.0)
    zf = grid.z.ravel()[ops.free_nodes]
    yf = grid.y.ravel()[ops.free_nodes]
    w, d = shape.width, shape.max_depth
    u = 0.3 * (1 + np.cos(np.pi * zf / w)) * (yf / d) ** 0.8 + 0.01 * rng.standard_normal(zf.size)
    gz, gy = ops.gradient(ops.full_field(u))
    lith = problem.normal_weight * (grid.surface_height - ops.y_gauss)
    p = pressure_from_bed_normal_balance(law, gz, gy, lith)
    extra = {}
    if coulomb:
        extra = dict(wall_pressure=problem.normal_weight * (grid.surface_height - ops.wall["y"]),
                     wall_friction=shape.wall_friction,
                     slip_regularisation=problem.slip_regularisation)
    return ops, problem, u, p, extra


@pytest.mark.parametrize("name", list(LAWS))
@pytest.mark.parametrize("shape", [Rectangle(0.05, 0.01), Semicircle(0.02),
                                   Rectangle(0.05, 0.01, wall_friction=0.3)],
                         ids=["rectangle", "semicircle", "coulomb_walls"])
def test_jacobian_matches_central_differences(name, shape, rng):
    law = LAWS[name]
    coulomb = shape.wall_friction is not None
    ops, problem, u, p, extra = _state(shape, law, rng, coulomb)
    f = problem.forcing
    r, k = ops.assemble(law, u, p, f, **extra)
    for _ in range(3):
        v = rng.standard_normal(u.size)
        eps = 1e-6 * np.abs(u).max() / np.abs(v).max()
        rp, _ = ops.assemble(law, u + eps * v, p, f, jacobian=False, **extra)
        rm, _ = ops.assemble(law, u - eps * v, p, f, jacobian=False, **extra)
        fd = (rp - rm) / (2 * eps)
        jv = k @ v
        assert np.linalg.norm(jv - fd) <= 1e-7 * np.linalg.norm(jv)


@pytest.mark.parametrize("name", list(LAWS))
def test_jacobian_is_symmetric(name, rng):
    """K is the Hessian of a convex energy: symmetric to round-off (docs §3)."""
    ops, problem, u, p, extra = _state(Semicircle(0.02), LAWS[name], rng)
    _, k = ops.assemble(LAWS[name], u, p, problem.forcing)
    assert abs(k - k.T).max() <= 1e-12 * abs(k).max()
