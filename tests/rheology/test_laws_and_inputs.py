"""Coefficient laws and the equation of state, and the documented errors for bad parameters
(bad input to law.stress: test_stress_input.py)."""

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


def test_law_needing_grains_without_them():
    with pytest.raises(InputError, match="grain_diameter"):
        GranularSecondOrderFluid(friction=JFP)
    with pytest.raises(InputError, match="friction"):
        GranularSecondOrderFluid(friction="0.5")
