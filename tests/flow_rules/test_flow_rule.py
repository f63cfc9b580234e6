"""h_stop(θ), the flow rules, basal frictions, the roll-wave reference state and materials."""

import numpy as np
import pytest
import sympy as sp

from camber.errors import InputError
from camber.flow_rules import (
    FlowRule,
    HystereticFriction,
    inertial_number_scale_from_flow_rule,
    material,
)
from camber.flow_rules.viscosity import gray_edwards_viscosity
from tests.flow_rules.glass_beads import GLASS, RULE

pytestmark = pytest.mark.analytic


def test_roll_wave_reference_state_is_steady_uniform():
    """Forterre & Pouliquen (2003) as used by Gray & Edwards (2014): θ = 29°, h = 3.199 mm,
    ū = 0.169 m/s, Fr = 1.02.

    [S2] confirmed in a public Basilisk script "consistent with Table 1 and Table 2 of Gray &
    Edwards (2014)": NORMALDEPTH 0.00319914, NORMALVEL 0.16899, FR 1.02, and its comment
    "GAMMA = BETA*NORMALDEPTH/(ell*FR) // 0.517 in G&E". Fr is quoted to 2 decimals."""
    theta = np.radians(29.0)
    h, u = 0.00319914, 0.16899
    fr = u / np.sqrt(9.81 * h * np.cos(theta))
    assert fr == pytest.approx(1.02, abs=0.005)
    assert float(RULE.froude_number(h, theta)) == pytest.approx(1.02, abs=0.005)
    assert float(RULE.depth_averaged_velocity(h, theta)) == pytest.approx(0.169, abs=1e-3)
    assert RULE.beta * h / (RULE.length * 1.02) == pytest.approx(0.517, abs=5e-4)
    assert float(RULE.basal_friction(h, float(RULE.froude_number(h, theta)))) == pytest.approx(
        np.tan(theta), rel=1e-14)
    assert float(RULE.h_stop(theta)) * 1e3 == pytest.approx(0.427, abs=5e-4)  # [D]


def test_viscosity_and_reynolds_number_at_29_degrees():
    """ν(29°) = (2/9)(L√g/β)(sin ζ/√cos ζ)(tan ζ2 − tan ζ)/(tan ζ − tan ζ1) = 1.132e-3 m^{3/2}/s
    and ū h^{1/2}/ν = 8.45 ([S2]: the Basilisk script's NUE formula and its "// #define RE
    8.45"; docs/references.md, "Flow rules, levées and the channel" [D]: 1.132e-3)."""
    nu = float(gray_edwards_viscosity(np.radians(29.0), RULE, gravity=9.81))
    assert nu == pytest.approx(1.132e-3, abs=5e-7)
    assert 0.16899 * np.sqrt(0.00319914) / nu == pytest.approx(8.45, abs=0.005)


@pytest.mark.parametrize("gamma", [0.0, 0.3, 0.77])
@pytest.mark.parametrize("theta_deg", [22.0, 26.0, 31.0])
def test_dynamic_friction_is_steady_on_the_flow_rule(gamma, theta_deg):
    """μ_D(h, Fr) = tan θ exactly when Fr = β h/h_stop(θ) − Γ (Edwards et al. 2017 form, [R]:
    as quoted in docs/references.md, not confirmed against the paper's text; the identity is
    exact)."""
    rule = FlowRule(RULE.static_angle, RULE.limiting_angle, RULE.beta, RULE.length, gamma)
    theta = np.radians(theta_deg)
    h = np.array([1.0, 3.0, 10.0]) * float(rule.h_stop(theta))
    fr = rule.froude_number(h, theta)
    ok = fr > 0
    np.testing.assert_allclose(rule.basal_friction(h[ok], fr[ok]), np.tan(theta), rtol=1e-13)
    np.testing.assert_allclose(rule.depth(fr, theta), h, rtol=1e-13)
    assert float(np.tan(rule.stopping_angle(rule.h_stop(theta)))) == pytest.approx(np.tan(theta))


def test_hysteretic_friction_branches_join():
    """The static, intermediate and dynamic branches join continuously. The forms (intermediate
    (Fr/β*)^κ(μ_D(h, β*) − μ_S) + μ_S, β* = 0.136) are [R] as quoted (Edwards et al. 2017/2019,
    Rocha et al. 2019), not confirmed against the papers' text; continuity is exact."""
    mu = HystereticFriction(RULE, np.radians(22.0), 0.136, 0.5)
    h = 2e-3
    assert float(mu.value(h, 0.0)) == pytest.approx(float(mu.static(h)))
    below, above = mu.value(h, 0.136 * (1 - 1e-12)), mu.value(h, 0.136)
    assert float(below) == pytest.approx(float(above), abs=1e-11)
    assert float(mu.value(h, 1.0)) == float(RULE.basal_friction(h, 1.0))
    th = np.radians(25.0)
    assert float(mu.static(mu.h_start(th))) == pytest.approx(np.tan(th), rel=1e-13)
    assert np.isinf(mu.h_start(np.radians(21.5)))
    fr = np.linspace(1e-3, 0.5, 50)
    eps = 1e-7
    fd = (mu.value(h, fr + eps) - mu.value(h, fr - eps)) / (2 * eps)
    keep = np.abs(fr - 0.136) > 2 * eps
    np.testing.assert_allclose(mu.derivative(h, fr)[keep], fd[keep], rtol=1e-5, atol=1e-8)
    with pytest.raises(InputError, match="zeta1"):
        HystereticFriction(RULE, np.radians(20.0), 0.136, 1.0)


def test_inertial_number_scale_from_flow_rule_symbolic():
    """I_0 = 5 β d/(2 L sqrt(φ)) [D]: Bagnold ū/sqrt(g h cos θ) = (2/5)(I_θ/d) sqrt(φ) h equals
    β h/h_stop(θ) for all θ iff this holds (SymPy); 0.282 for the glass-bead set (vs I_0 =
    0.279 of JFP, docs/flow_rules.md)."""
    beta, ell, d, phi, h, t, mus, mu2, i0 = sp.symbols("beta L d phi h t mu_s mu_2 I_0",
                                                       positive=True)
    i_theta = i0 * (t - mus) / (mu2 - t)
    bagnold = sp.Rational(2, 5) * i_theta / d * sp.sqrt(phi) * h
    rule = beta * h / (ell * (mu2 - t) / (t - mus))
    solution = sp.solve(sp.Eq(bagnold, rule), i0)
    assert len(solution) == 1
    assert sp.simplify(solution[0] - 5 * beta * d / (2 * ell * sp.sqrt(phi))) == 0
    value = inertial_number_scale_from_flow_rule(0.136, 0.825e-3, 0.53e-3, 0.6)
    assert value == pytest.approx(0.282, abs=5e-4)


def test_materials_consistency_and_errors():
    GLASS.check_consistency(rtol=0.02)
    from dataclasses import replace

    from camber.rheology import MuI

    bad = replace(GLASS, friction=MuI(GLASS.friction.mu_s, GLASS.friction.mu_2, 0.4))
    with pytest.raises(InputError, match="inconsistent"):
        bad.check_consistency()
    with pytest.raises(InputError, match="glass-beads"):
        material("no-such-material")
    assert set(GLASS.assumed_quantities) == {"zeta3"}
    tags = {s.quantity: s.tag for s in GLASS.sources}
    assert tags["mu_s"] == tags["beta"] == tags["L"] == "[S2]"
    # κ = 1e-3 as quoted for Edwards et al. 2017 / Rocha et al. 2019, not confirmed: [R]
    assert GLASS.friction_exponent == 1e-3 and tags["kappa"] == "[R]"
    assert "JFM 823" in {s.quantity: s.reference for s in GLASS.sources}["kappa"]
    with pytest.raises(InputError, match="hysteretic"):
        _ = replace(GLASS, start_angle=None).hysteretic_friction


def test_h_stop_errors():
    with pytest.raises(InputError, match="zeta1 < theta < zeta2"):
        RULE.h_stop(np.radians(20.0))
    with pytest.raises(InputError, match="zeta2 > zeta1"):
        FlowRule(np.radians(30), np.radians(25), 0.136, 1e-3)


def test_gamma_nonzero_is_refused_where_the_derivation_assumes_gamma_zero():
    """I_0 = 5 β d/(2 L sqrt(φ)) and ν(θ) of Gray & Edwards (2014) are derived for
    Fr = β h/h_stop (Γ = 0); with Γ ≠ 0 camber refuses instead of returning a wrong number,
    while the flow rule and μ_D themselves accept Γ."""
    from dataclasses import replace

    from camber.flow_rules import DepthAveragedViscosity

    rule = FlowRule(RULE.static_angle, RULE.limiting_angle, RULE.beta, RULE.length, 0.3)
    assert float(rule.froude_number(3e-3, np.radians(29))) == pytest.approx(
        float(RULE.froude_number(3e-3, np.radians(29))) - 0.3, rel=1e-14)
    with pytest.raises(InputError, match="gamma.*no mu"):
        inertial_number_scale_from_flow_rule(0.136, 0.825e-3, 0.53e-3, 0.6, gamma=0.3)
    with pytest.raises(InputError, match="gamma"):
        replace(GLASS, flow_rule=rule).check_consistency()
    with pytest.raises(InputError, match="gamma.*Gray & Edwards"):
        gray_edwards_viscosity(np.radians(29), rule)
    with pytest.raises(InputError, match="gamma"):
        DepthAveragedViscosity(rule)
