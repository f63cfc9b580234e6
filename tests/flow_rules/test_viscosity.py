"""Depth-averaged viscosity: G&E ν, the SymPy lateral-shear coefficient, sign, well-posedness."""

import numpy as np
import pytest
import sympy as sp

from camber.flow_rules import DepthAveragedViscosity
from camber.flow_rules.viscosity import (
    barker_well_posed,
    derive_lateral_shear_coefficient,
    gray_edwards_viscosity,
    well_posed_inertial_number_range,
)
from tests.flow_rules.glass_beads import GLASS, RULE

pytestmark = pytest.mark.analytic


def test_lateral_coefficient_equals_gray_edwards_under_the_i0_mapping():
    """The derived ν_z = 5 d √g sin θ/(9 √φ I_θ √cos θ) is G&E's ν exactly when
    I_θ = I_0 (tan θ − tan ζ1)/(tan ζ2 − tan θ), I_0 = 5 β d/(2 L √φ) (SymPy)."""
    expr, (d, g, th, phi, i_) = derive_lateral_shear_coefficient()
    assert sp.simplify(expr - 5 * d * sp.sqrt(g) * sp.sin(th)
                       / (9 * sp.sqrt(phi) * i_ * sp.sqrt(sp.cos(th)))) == 0
    beta, ell, t1, t2 = sp.symbols("beta L t1 t2", positive=True)
    i0 = 5 * beta * d / (2 * ell * sp.sqrt(phi))
    i_theta = i0 * (sp.tan(th) - t1) / (t2 - sp.tan(th))
    ge = (sp.Rational(2, 9) * ell * sp.sqrt(g) / beta * sp.sin(th) / sp.sqrt(sp.cos(th))
          * (t2 - sp.tan(th)) / (sp.tan(th) - t1))
    assert sp.simplify(expr.subs(i_, i_theta) - ge) == 0


def test_from_rheology_matches_formula_numerically():
    """With JFP's I_0 = 0.279 (not the mapped 0.282) the two ν differ by the I_0 ratio only."""
    theta = np.radians(29.0)
    nu_mu = DepthAveragedViscosity.from_rheology(theta, GLASS.friction, 0.53e-3, 0.6)
    nu_ge = float(gray_edwards_viscosity(theta, RULE))
    ratio = GLASS.implied_inertial_number_scale() / GLASS.friction.i_0
    assert nu_mu / nu_ge == pytest.approx(ratio, rel=1e-12)


def test_baker_factor_is_explicit():
    """The quoted 2-D form ∇·(ν h^{3/2} D̄), D̄ = ½(∇ū + ∇ūᵀ), carries ½ ν in pure lateral shear;
    the direct derivation carries 1 × ν. Both are available and differ by exactly 2.

    [R/D]: which factor Baker, Barker & Gray (2016) and Rocha et al. (2019) use was not confirmed
    against their text (docs/references.md); camber's default is the derived factor 1. The effect on
    the channel width is tested in tests/channel (W ∝ sqrt(factor))."""
    theta = np.radians(27.0)
    half = DepthAveragedViscosity(RULE, lateral_factor=0.5)
    full = DepthAveragedViscosity(RULE)
    assert full.lateral(theta) == pytest.approx(2 * half.lateral(theta), rel=1e-15)
    z = sp.Symbol("z")
    u = sp.Function("u")(z)
    grad = sp.Matrix([[0, sp.diff(u, z)], [0, 0]])  # rows x, z; columns ∂x, ∂z; ū = (u(z), 0)
    d_bar = (grad + grad.T) / 2
    assert sp.simplify(d_bar[0, 1] - sp.diff(u, z) / 2) == 0


def test_sign_and_monotonicity():
    """ν > 0 for ζ1 < θ < ζ2 and decreasing with θ; negative outside (G&E 2014 abstract [S1])."""
    inside = np.radians(np.linspace(21.0, 32.7, 40))
    nu = gray_edwards_viscosity(inside, RULE)
    assert np.all(nu > 0) and np.all(np.diff(nu) < 0)
    assert gray_edwards_viscosity(np.radians(20.0), RULE) < 0
    assert gray_edwards_viscosity(np.radians(33.0), RULE) < 0
    visc = DepthAveragedViscosity(RULE)
    assert not visc.is_well_posed(np.radians(20.5)) and visc.is_well_posed(np.radians(25.0))


def test_well_posed_window_barker_2015():
    """(0.020, 0.80) for the JFP law (docs/references.md, "Well-posedness": criterion [R,
    provisional], values [D]); ill posed as I → 0 and I → ∞."""
    lo, hi = well_posed_inertial_number_range(GLASS.friction)
    assert lo == pytest.approx(0.020, abs=5e-4) and hi == pytest.approx(0.80, abs=5e-3)
    assert not barker_well_posed(1e-6, GLASS.friction)
    assert not barker_well_posed(1e3, GLASS.friction)
    assert barker_well_posed(0.1, GLASS.friction)
