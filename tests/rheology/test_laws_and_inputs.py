"""Coefficient laws, the equation of state, and the documented errors for bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from camber.errors import InputError
from camber.rheology import (
    Constant,
    GranularSecondOrderFluid,
    LinearInI,
    MuI,
    NewtonianFluid,
    SecondOrderFluid,
    equation_of_state_function,
    equation_of_state_pressure,
    inertial_number,
)
from tests.laws import JFP

pytestmark = [pytest.mark.analytic, pytest.mark.property]


def test_mu_i_limits_and_midpoint():
    """μ(0) = μ_s, μ(I_0) = (μ_s + μ_2)/2, μ → μ_2 as I → ∞ (the JFP 2006 form)."""
    assert JFP.value(0.0) == JFP.mu_s
    assert JFP.value(JFP.i_0) == pytest.approx(0.5 * (JFP.mu_s + JFP.mu_2), rel=1e-15)
    assert JFP.value(1e12) == pytest.approx(JFP.mu_2, rel=1e-11)
    # the printed form μ_s + (μ_2 − μ_s)/(I_0/I + 1)
    i = np.array([1e-3, 0.1, 0.5, 3.0])
    np.testing.assert_allclose(JFP.value(i), JFP.mu_s + (JFP.mu_2 - JFP.mu_s) / (JFP.i_0 / i + 1),
                               rtol=1e-15)


@given(st.floats(1e-6, 1e3))
def test_mu_i_inverse_round_trip(i):
    assert JFP.inverse(JFP.value(i)) == pytest.approx(i, rel=1e-9)


@pytest.mark.parametrize("mu", [0.2, 0.6435, 0.9, float("nan")])
def test_mu_i_inverse_outside_range(mu):
    with pytest.raises(InputError, match="friction.*mu_s <= mu < mu_2"):
        JFP.inverse(mu)


def test_mu_i_derivative(rng):
    i = rng.uniform(1e-3, 2.0, 20)
    h = 1e-6 * i
    np.testing.assert_allclose(JFP.derivative(i), (JFP.value(i + h) - JFP.value(i - h)) / (2 * h),
                               rtol=1e-7)


@pytest.mark.parametrize("kwargs, field", [
    ({"mu_s": 0.5, "mu_2": 0.4, "i_0": 0.3}, "mu_2"),
    ({"mu_s": -0.1, "mu_2": 0.4, "i_0": 0.3}, "mu_s"),
    ({"mu_s": 0.3, "mu_2": 0.4, "i_0": 0.0}, "i_0"),
])
def test_mu_i_bad_parameters(kwargs, field):
    with pytest.raises(InputError, match=field):
        MuI(**kwargs)


def test_negative_inertial_number_rejected():
    with pytest.raises(InputError, match="inertial_number"):
        JFP.value(np.array([0.1, -0.2]))


def test_constant_and_linear_laws():
    i = np.array([0.0, 0.5, 1.0])
    np.testing.assert_array_equal(Constant(-0.1).value(i), [-0.1] * 3)
    np.testing.assert_array_equal(Constant(-0.1).derivative(i), [0.0] * 3)
    np.testing.assert_allclose(LinearInI(-0.05, -0.2).value(i), [-0.05, -0.15, -0.25])
    np.testing.assert_allclose(LinearInI(-0.05, -0.2).derivative(i), [-0.2] * 3)


def test_any_object_with_the_protocol_is_accepted(rng):
    """A user's own law (value and derivative at I) works wherever a law is accepted."""

    class Exponential:
        depends_on_inertial_number = True

        def value(self, i):
            return -0.1 * (1 - np.exp(-i / 0.2))

        def derivative(self, i):
            return -0.5 * np.exp(-i / 0.2)

    law = GranularSecondOrderFluid(friction=JFP, second_normal_stress_difference=Exponential(),
                                   grain_diameter=5e-4, grain_density=2500.0)
    lg = np.zeros((3, 3))
    lg[0, 1] = 10.0
    s = law.stress(lg, 50.0)
    i = 5e-4 * 10.0 / np.sqrt(50.0 / 2500.0)
    assert s[1, 1] - s[2, 2] == pytest.approx(Exponential().value(i) * 50.0, rel=1e-12)


def test_equation_of_state_round_trip(rng):
    """Eq. 2 with f = 1/(φ I²) reproduces the pressure that defines I (camber.rheology.state)."""
    d, rho_s, phi = 5e-4, 2500.0, 0.6
    g = rng.uniform(1, 100, 10)
    p = rng.uniform(1, 1000, 10)
    i = inertial_number(g, p, d, rho_s)
    f = equation_of_state_function(i, phi)
    np.testing.assert_allclose(equation_of_state_pressure(g, d, phi * rho_s, f), p, rtol=1e-13)


# --- bad input to law.stress ------------------------------------------------------------
LAW = GranularSecondOrderFluid(friction=JFP, grain_diameter=5e-4, grain_density=2500.0)
SHEAR = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])


@pytest.mark.parametrize("law", [LAW, SecondOrderFluid(1.0, 0.1, 0.2), NewtonianFluid(1.0)])
@pytest.mark.parametrize("args, match", [
    ((np.zeros((3, 2)), 1.0), r"velocity_gradient: got 'array of shape \(3, 2\)'"),
    ((np.stack([SHEAR] * 4), np.ones(3)), r"pressure: got 'array of shape \(3,\)'"),
    ((SHEAR * np.nan, 1.0), "velocity_gradient.*non-finite"),
    ((SHEAR, np.inf), "pressure.*non-finite"),
    ((SHEAR, -1.0), "pressure: got -1.0; allowed: p >= 0"),
    ((SHEAR + np.diag([1e-3, 0, 0]), 1.0), r"tr L = 1.000e-03.*incompressible"),
])
def test_bad_input_raises_named_error(law, args, match):
    with pytest.raises(InputError, match=match):
        law.stress(*args)


def test_bad_convected_shape():
    with pytest.raises(InputError, match="convected_strain_rate"):
        LAW.stress(SHEAR, 1.0, np.zeros((2, 3, 3)))


def test_zero_shear_raises_unless_regularised():
    lg = np.stack([SHEAR, np.zeros((3, 3))])
    with pytest.raises(InputError, match=r"at index \(1,\).*\|A\| = 0.*shear_rate_regularisation"):
        LAW.stress(lg, 1.0)
    with pytest.raises(InputError, match=r"\|A\| = 0"):
        LAW.stress_reference(lg, 1.0)
    reg = GranularSecondOrderFluid(friction=JFP, grain_diameter=5e-4, grain_density=2500.0,
                                   shear_rate_regularisation=1e-3)
    s = reg.stress(lg, 1.0)
    np.testing.assert_allclose(s[1], -np.eye(3))  # no shear: isotropic −p 1
    np.testing.assert_allclose(s, reg.stress_reference(lg, 1.0), rtol=1e-13)


def test_law_needing_grains_without_them():
    with pytest.raises(InputError, match="grain_diameter"):
        GranularSecondOrderFluid(friction=JFP)
    with pytest.raises(InputError, match="friction"):
        GranularSecondOrderFluid(friction="0.5")


@pytest.mark.parametrize("method", ["stress", "stress_reference"])
def test_bad_point_located_in_a_later_chunk(rng, method):
    """Errors from the chunked kernel name the index of the first bad point, past chunk 1."""
    lg = np.zeros((3, 10_000, 3, 3))
    lg[..., 0, 1] = 1.0
    lg[2, 1234, 0, 0] = 0.5  # compressible
    with pytest.raises(InputError, match=r"at index \(2, 1234\).*tr L = 5.000e-01"):
        getattr(LAW, method)(lg, 1.0)
    lg[2, 1234, 0, 0] = 0.0
    lg[1, 17, 1, 2] = np.inf
    with pytest.raises(InputError, match=r"at index \(1, 17\).*non-finite"):
        getattr(LAW, method)(lg, 1.0)


def test_round_off_trace_accepted(rng):
    """A traceless gradient built in floating point (tr L ~ 1e-16 |L|) is accepted."""
    lg = rng.normal(size=(1000, 3, 3)) * 1e3
    lg[:, 2, 2] = -lg[:, 0, 0] - lg[:, 1, 1]
    assert np.isfinite(LAW.stress(lg, 10.0)).all()
