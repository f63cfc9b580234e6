"""Exact identities of the granular second-order fluid, paper Eq. 1.

Conventions: docs/theory/model.md §Conventions.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from camber.rheology import (
    Constant,
    GranularSecondOrderFluid,
    LinearInI,
    SecondOrderFluid,
    kinematics_from_callable,
)
from tests.laws import JFP
from tests.rheology.fields import QuadraticField, random_rotation

pytestmark = [pytest.mark.analytic, pytest.mark.property]


def simple_shear(gamma):
    lg = np.zeros(np.shape(gamma) + (3, 3))
    lg[..., 0, 1] = gamma
    return lg


@pytest.fixture
def law_random(rng):
    return GranularSecondOrderFluid(
        friction=Constant(rng.uniform(0.2, 0.8)),
        first_normal_stress_difference=Constant(rng.uniform(-0.3, 0.3)),
        second_normal_stress_difference=Constant(rng.uniform(-0.3, 0.3)))


@pytest.mark.parametrize("trial", range(5))
def test_simple_shear_normal_stress_differences(rng, trial):
    """u = (γ̇ y, 0, 0): σxx − σyy = N1 p, σyy − σzz = N2 p, σxy = μ p to round-off."""
    mu, n1, n2 = rng.uniform(0.2, 0.8), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)
    law = GranularSecondOrderFluid(friction=mu, first_normal_stress_difference=n1,
                                   second_normal_stress_difference=n2)
    gamma = rng.uniform(0.01, 1e3, 50)
    p = rng.uniform(0.1, 1e4, 50)
    s = law.stress(simple_shear(gamma), p)
    np.testing.assert_allclose(s[:, 0, 0] - s[:, 1, 1], n1 * p, rtol=0, atol=1e-13 * p.max())
    np.testing.assert_allclose(s[:, 1, 1] - s[:, 2, 2], n2 * p, rtol=0, atol=1e-13 * p.max())
    np.testing.assert_allclose(s[:, 0, 1], mu * p, rtol=1e-14)
    np.testing.assert_allclose(s[:, 1, 0], mu * p, rtol=1e-14)
    assert np.all(s[:, 0, 2] == 0) and np.all(s[:, 1, 2] == 0)


def test_simple_shear_tensors(rng):
    """A²/|A|² = diag(1, 1, 0) and B = diag(0, 2γ̇², 0) in simple shear (paper, after Eq. 4)."""
    law = GranularSecondOrderFluid(friction=0.5)
    gamma = rng.uniform(0.01, 1e3, 50)
    lg = simple_shear(gamma)
    a = law.strain_rate(lg)
    g = law.shear_rate(lg)
    np.testing.assert_allclose(g, gamma, rtol=1e-15)
    a2 = a @ a / g[:, None, None] ** 2
    np.testing.assert_allclose(a2, np.broadcast_to(np.diag([1.0, 1.0, 0.0]), a2.shape),
                               atol=1e-15)
    b = law.rivlin_ericksen_2(lg)
    expected = np.zeros_like(b)
    expected[:, 1, 1] = 2 * gamma**2
    np.testing.assert_allclose(b, expected, rtol=1e-15, atol=0)


@pytest.mark.parametrize("trial", range(10))
def test_trace_identity_general_incompressible_flow(rng, trial):
    """tr σ / p = −3 + N1 + 2 N2 for div u = 0, also with (u·∇)A ≠ 0.

    Derivation: tr A = 2 div u = 0; tr A² = 2|A|²; tr B = u·∇(tr A) + 2 L:A = 0 + A:A = 2|A|².
    So tr σ/p = −3 + μ·0 + (N1 + N2)·2 − ½ N1·2 = −3 + N1 + 2 N2.
    """
    field = QuadraticField.random(rng)
    r = rng.normal(size=(20, 3))
    lg, conv = field.velocity_gradient(r), field.convected_strain_rate(r)
    assert np.abs(conv).max() > 0.1
    law = GranularSecondOrderFluid(
        friction=JFP, first_normal_stress_difference=LinearInI(-0.02, -0.1),
        second_normal_stress_difference=LinearInI(-0.05, -0.2),
        grain_diameter=5e-4, grain_density=2500.0)
    p = rng.uniform(1.0, 100.0, 20)
    s = law.stress(lg, p, conv)
    mu, n1, n2 = law.coefficients(law.shear_rate(lg), p)
    np.testing.assert_allclose(np.trace(s, axis1=1, axis2=2) / p, -3 + n1 + 2 * n2, atol=1e-12)


def test_mu_i_limit(rng):
    """N1 = N2 = 0 gives the μ(I) law σ = −p 1 + μ(I) p A/|A| exactly (Jop et al. 2006)."""
    law = GranularSecondOrderFluid(friction=JFP, grain_diameter=5e-4, grain_density=2500.0)
    field = QuadraticField.random(rng)
    r = rng.normal(size=(30, 3))
    lg, conv = field.velocity_gradient(r), field.convected_strain_rate(r)
    p = rng.uniform(1.0, 100.0, 30)
    a = lg + np.swapaxes(lg, 1, 2)
    g = np.sqrt(np.trace(a @ a, axis1=1, axis2=2) / 2)
    i = 5e-4 * g / np.sqrt(p / 2500.0)
    expected = -p[:, None, None] * np.eye(3) + (JFP.value(i) * p / g)[:, None, None] * a
    np.testing.assert_allclose(law.stress(lg, p, conv), expected, rtol=1e-13, atol=1e-13 * p.max())


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_frame_indifference(seed):
    """Stress of the rotated field at the rotated point equals Q σ Qᵀ (exercises B and (u·∇)A).

    Kinematics from the finite-difference helper (4th order, exact for quadratic fields up to
    round-off ~ eps/h²), so both the law and the helper are tested; tolerance 1e-7 relative.
    """
    rng = np.random.default_rng(seed)
    field = QuadraticField.random(rng)
    q = random_rotation(rng)
    r = rng.normal(size=(4, 3))
    law = GranularSecondOrderFluid(
        friction=JFP, first_normal_stress_difference=LinearInI(-0.05, -0.1),
        second_normal_stress_difference=Constant(-0.1), grain_diameter=5e-4,
        grain_density=2500.0)
    p = rng.uniform(1.0, 100.0, 4)
    lg, conv = kinematics_from_callable(field.velocity, r)
    rot = field.rotated(q)
    lg_r, conv_r = kinematics_from_callable(rot.velocity, r @ q.T)
    s = law.stress(lg, p, conv)
    s_r = law.stress(lg_r, p, conv_r)
    np.testing.assert_allclose(s_r, q @ s @ q.T, rtol=0, atol=1e-7 * np.abs(s).max())


def test_kinematics_helper_matches_exact(rng):
    """The finite-difference helper reproduces the exact L and (u·∇)A of a quadratic field."""
    field = QuadraticField.random(rng)
    r = rng.normal(size=(10, 3))
    lg, conv = kinematics_from_callable(field.velocity, r)
    np.testing.assert_allclose(lg, field.velocity_gradient(r), atol=1e-10)
    np.testing.assert_allclose(conv, field.convected_strain_rate(r), atol=1e-7)


def test_grid_kinematics_exact_for_quadratic(rng):
    """numpy.gradient with edge_order=2 is exact for quadratic fields, so L and (u·∇)A are too."""
    from camber.rheology import kinematics_from_grid

    field = QuadraticField.random(rng)
    x, y, z = np.linspace(-1, 1, 5), np.linspace(0, 2, 6), np.linspace(-0.5, 0.5, 4)
    grid = np.stack(np.meshgrid(x, y, z, indexing="ij"), axis=-1)
    lg, conv = kinematics_from_grid(field.velocity(grid), (x, y, z))
    np.testing.assert_allclose(lg, field.velocity_gradient(grid), atol=1e-12)
    np.testing.assert_allclose(conv, field.convected_strain_rate(grid), atol=1e-11)


def test_stress_symmetric(rng, law_random):
    field = QuadraticField.random(rng)
    r = rng.normal(size=(25, 3))
    s = law_random.stress(field.velocity_gradient(r), 10.0, field.convected_strain_rate(r))
    np.testing.assert_array_equal(s, np.swapaxes(s, 1, 2))


def test_fast_kernel_matches_reference(rng):
    """The chunked kernel equals the plain broadcasting of the one closure (round-off)."""
    law = GranularSecondOrderFluid(
        friction=JFP, first_normal_stress_difference=LinearInI(-0.02, -0.1),
        second_normal_stress_difference=LinearInI(-0.05, -0.2),
        grain_diameter=5e-4, grain_density=2500.0)
    n = 10_000  # spans several chunks and a ragged last one
    lg = rng.normal(size=(n, 3, 3))
    lg[:, 2, 2] = -lg[:, 0, 0] - lg[:, 1, 1]
    conv = rng.normal(size=(n, 3, 3))
    conv = conv + np.swapaxes(conv, 1, 2)
    p = rng.uniform(0.0, 100.0, n)
    p[::97] = 0.0  # free-surface points: stress vanishes
    fast = law.stress(lg, p, conv)
    ref = law.stress_reference(lg, p, conv)
    np.testing.assert_allclose(fast, ref, rtol=1e-12, atol=1e-12)
    assert np.all(fast[::97] == 0.0)
    # leading shape preserved
    assert law.stress(lg.reshape(100, 100, 3, 3), p.reshape(100, 100)).shape == (100, 100, 3, 3)


@pytest.mark.parametrize("trial", range(3))
def test_classical_second_order_fluid_normal_stresses(rng, trial):
    """σ = −P1 + ηA + α1A² + α2B in simple shear: N1 = −2α2γ̇², N2 = (α1 + 2α2)γ̇².

    From A² = diag(γ̇², γ̇², 0) and B = diag(0, 2γ̇², 0):
    σxx − σyy = α1(γ̇² − γ̇²) + α2(0 − 2γ̇²), σyy − σzz = α1γ̇² + 2α2γ̇².
    """
    law = SecondOrderFluid(viscosity=rng.uniform(0.1, 10), alpha_1=rng.normal(),
                           alpha_2=rng.normal())
    gamma = rng.uniform(0.1, 10, 20)
    s = law.stress(simple_shear(gamma), 5.0)
    np.testing.assert_allclose(s[:, 0, 0] - s[:, 1, 1], -2 * law.alpha_2 * gamma**2,
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(s[:, 1, 1] - s[:, 2, 2], (law.alpha_1 + 2 * law.alpha_2) * gamma**2,
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(s[:, 0, 1], law.viscosity * gamma, rtol=1e-14)
    v = law.viscometric(gamma)
    np.testing.assert_allclose(v.first_normal_stress_difference, s[:, 0, 0] - s[:, 1, 1],
                               atol=1e-12)


def test_viscometric_functions_agree_with_stress(rng):
    law = GranularSecondOrderFluid(
        friction=JFP, first_normal_stress_difference=LinearInI(-0.02, -0.1),
        second_normal_stress_difference=LinearInI(-0.05, -0.2),
        grain_diameter=5e-4, grain_density=2500.0)
    gamma = rng.uniform(1, 100, 30)
    p = rng.uniform(1, 100, 30)
    s = law.stress(simple_shear(gamma), p)
    v = law.viscometric(gamma, p)
    np.testing.assert_allclose(v.shear_stress, s[:, 0, 1], rtol=1e-13)
    np.testing.assert_allclose(v.first_normal_stress_difference, s[:, 0, 0] - s[:, 1, 1],
                               atol=1e-12)
    np.testing.assert_allclose(v.second_normal_stress_difference, s[:, 1, 1] - s[:, 2, 2],
                               atol=1e-12)


@pytest.mark.parametrize("reg", [None, 1e-2])
def test_viscometric_derivative_matches_finite_differences(rng, reg):
    law = GranularSecondOrderFluid(
        friction=JFP, first_normal_stress_difference=LinearInI(-0.02, -0.1),
        second_normal_stress_difference=LinearInI(-0.05, -0.2),
        grain_diameter=5e-4, grain_density=2500.0, shear_rate_regularisation=reg)
    gamma = rng.uniform(0.5, 100, 30)
    p = rng.uniform(1, 100, 30)
    h = 1e-6 * gamma
    d = law.viscometric_derivative(gamma, p)
    up, dn = law.viscometric(gamma + h, p), law.viscometric(gamma - h, p)
    for k in range(3):
        np.testing.assert_allclose(d[k], (up[k] - dn[k]) / (2 * h), rtol=1e-6, atol=1e-12)
