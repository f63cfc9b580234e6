"""The Newton tangent with the pressure sensitivity is the derivative of R(u, p(u)).

p is solved point by point from the bed-normal balance p − n_y² N2p(γ̇, p) = P_lith
(camber.section.pressure), so it depends on ∇u through n_y² and, when N2 depends on I, through
γ̇ and p. With ``pressure_tangent=True`` the assembled K includes (∂η/∂p) ∇u (∂p/∂∇u)ᵀ and must
match central differences of the residual with p re-solved at every perturbed state. Central
differences: truncation O(ε²), round-off O(|R| 10⁻¹⁶/ε), and the fixed point's own tolerance
(10⁻¹⁴ relative in p) over ε = 10⁻⁶: at most ≈ 10⁻⁸ relative, under the 10⁻⁷ of the fixed-p
test (tests/section/test_jacobian.py).
"""

import numpy as np
import pytest

from camber.section import Rectangle, SectionGrid, SectionProblem, Semicircle
from camber.section.discretisation import ElementOperators
from camber.section.pressure import (
    pressure_from_bed_normal_balance,
    pressure_sensitivity,
    viscometric_pressure_derivative,
)
from tests.laws import every_law

pytestmark = pytest.mark.analytic

LAWS = every_law()


def _residual(ops, problem, law, u, lith):
    gz, gy = ops.gradient(ops.full_field(u))
    p = pressure_from_bed_normal_balance(law, gz, gy, lith)
    return ops.assemble(law, u, p, problem.forcing, jacobian=False)[0]


@pytest.mark.parametrize("name", list(LAWS))
@pytest.mark.parametrize("shape", [Rectangle(0.05, 0.01), Semicircle(0.02)],
                         ids=["rectangle", "semicircle"])
def test_tangent_with_pressure_matches_central_differences(name, shape, rng):
    law = LAWS[name]
    grid = SectionGrid.build(shape, 12, 6)
    ops = ElementOperators.build(grid)
    problem = SectionProblem(shape, law, slope=np.radians(25), density=1500.0)
    zf, yf = grid.z.ravel()[ops.free_nodes], grid.y.ravel()[ops.free_nodes]
    u = (0.3 * (1 + np.cos(np.pi * zf / shape.width)) * (yf / shape.max_depth) ** 0.8
         + 0.01 * rng.standard_normal(zf.size))
    lith = problem.normal_weight * (grid.surface_height - ops.y_gauss)
    gz, gy = ops.gradient(ops.full_field(u))
    p = pressure_from_bed_normal_balance(law, gz, gy, lith)
    _, k = ops.assemble(law, u, p, problem.forcing, pressure_tangent=True)
    _, k_fixed = ops.assemble(law, u, p, problem.forcing)
    for _ in range(3):
        v = rng.standard_normal(u.size)
        eps = 1e-6 * np.abs(u).max() / np.abs(v).max()
        fd = (_residual(ops, problem, law, u + eps * v, lith)
              - _residual(ops, problem, law, u - eps * v, lith)) / (2 * eps)
        jv = k @ v
        assert np.linalg.norm(jv - fd) <= 1e-7 * np.linalg.norm(jv)
        if pressure_sensitivity(law, gz, gy, p) is None:  # N2 ≡ 0: nothing is added
            assert np.array_equal(k.toarray(), k_fixed.toarray())


@pytest.mark.parametrize("name", list(LAWS))
def test_pressure_derivative_of_the_viscometric_functions(name):
    """∂/∂p of law.viscometric at fixed γ̇ against central differences (relative step 10⁻⁵;
    truncation ≈ 10⁻¹⁰ relative)."""
    law = LAWS[name]
    rate = np.array([0.0, 0.3, 4.0, 60.0])
    p = np.array([50.0, 120.0, 10.0, 300.0])
    h = 1e-5 * p
    exact = viscometric_pressure_derivative(law, rate, p)
    up, down = law.viscometric(rate, p + h), law.viscometric(rate, p - h)
    for e, a, b in zip(exact, up, down, strict=True):
        fd = (np.asarray(a) - np.asarray(b)) / (2 * h)
        np.testing.assert_allclose(e, fd, rtol=1e-8, atol=1e-12)


class _WithoutPressureDerivative:
    """A law offering only what the solver requires (no ``viscometric_pressure_derivative``)."""

    def __init__(self, law):
        self._law = law
        self.shear_rate_regularisation = law.shear_rate_regularisation

    def viscometric(self, shear_rate, pressure):
        return self._law.viscometric(shear_rate, pressure)

    def viscometric_derivative(self, shear_rate, pressure):
        return self._law.viscometric_derivative(shear_rate, pressure)


def test_a_law_without_the_pressure_derivative_gets_a_central_difference():
    """The fallback of camber.section.pressure (relative step 10⁻⁶) agrees with the law's own
    ∂/∂p to 10⁻⁸ relative (truncation O(10⁻¹²), round-off O(10⁻¹⁶/10⁻⁶))."""
    law = LAWS["granular_N2_of_I"]
    rate = np.array([0.3, 4.0, 60.0])
    p = np.array([120.0, 10.0, 300.0])
    exact = viscometric_pressure_derivative(law, rate, p)
    fallback = viscometric_pressure_derivative(_WithoutPressureDerivative(law), rate, p)
    for e, f in zip(exact, fallback, strict=True):
        np.testing.assert_allclose(f, e, rtol=1e-8, atol=1e-12)
