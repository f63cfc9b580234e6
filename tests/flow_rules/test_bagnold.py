"""The steady uniform μ(I) (Bagnold) flow, with the paper's μ = (1 − N2) tan θ explicit."""

import numpy as np
import pytest

from camber.errors import InputError
from camber.flow_rules import BagnoldFlow
from camber.rheology import MuI
from tests.flow_rules.glass_beads import GLASS

pytestmark = [pytest.mark.analytic, pytest.mark.property]

LAW = GLASS.friction


def flow(theta_deg, n2=0.0):
    return BagnoldFlow(LAW, grain_diameter=0.53e-3, volume_fraction=0.6,
                       slope=np.radians(theta_deg), second_normal_stress_difference=n2)


@pytest.mark.parametrize("n2", [0.0, -0.1, -0.2])
@pytest.mark.parametrize("theta", [24.0, 26.0, 28.0])
def test_momentum_balance_to_round_off(theta, n2):
    """σxy = μ(I) p with I = d ∂u/∂y / sqrt(p/ρ_s) equals ρ g sin θ (h − y) (ρ = φ ρ_s).

    The shear rate of the closed form is checked against a Richardson-extrapolated central
    difference of u(y) (truncation O(δ⁴) ≈ 1e-13 relative); the balance itself uses the exact
    shear rate and must hold to round-off (1e-13)."""
    f = flow(theta, n2)
    h, rho_s = 5e-3, 2500.0
    y = np.linspace(0.05, 0.95, 19) * h
    d = 1e-6 * h
    fd = lambda s: (f.velocity(y + s, h) - f.velocity(y - s, h)) / (2 * s)  # noqa: E731
    richardson = (4 * fd(d / 2) - fd(d)) / 3
    np.testing.assert_allclose(richardson, f.shear_rate(y, h), rtol=1e-7)
    p = f.pressure(y, h, rho_s)
    inertial = f.grain_diameter * f.shear_rate(y, h) / np.sqrt(p / rho_s)
    shear_stress = LAW.value(inertial) * p
    weight = f.volume_fraction * rho_s * f.gravity * np.sin(f.slope) * (h - y)
    np.testing.assert_allclose(shear_stress, weight, rtol=1e-13)


def test_paper_friction_is_one_minus_n2_tan_theta():
    """p = ρ g cos θ (H − y)/(1 − N2), σxy = ρ g sin θ (H − y) ⇒ μ = (1 − N2) tan θ.

    docs/theory/model.md, "The thin-layer theory" (paper Eq. 10–11)."""
    for n2 in (0.0, -0.05, -0.1):
        f = flow(26.0, n2)
        assert f.required_friction == pytest.approx((1 - n2) * np.tan(np.radians(26.0)),
                                                    rel=1e-15)
        assert f.inertial_number == pytest.approx(LAW.inverse((1 - n2) * np.tan(f.slope)),
                                                  rel=1e-15)
    assert flow(26.0, -0.1).inertial_number > flow(26.0, 0.0).inertial_number


def test_bagnold_table_jfp_glass_beads():
    """I_θ, ū, Fr at θ = 24°, 26°, 28°, h = 5 mm, φ = 0.6, d = 0.53 mm (JFP μ(I)).

    Oracle: the [D] table of docs/references.md, "μ(I), the Bagnold solution and the side-wall
    problem" (derived there from the same formulas; no
    published table was reached to compare with, so these rows test the implementation of the
    formulas, not the literature)."""
    table = {24.0: (0.0892, 0.055, 0.26), 26.0: (0.190, 0.116, 0.55), 28.0: (0.374, 0.228, 1.09)}
    for theta, (i_ref, u_ref, fr_ref) in table.items():
        f = flow(theta)
        assert f.inertial_number == pytest.approx(i_ref, abs=6e-4)
        assert float(f.depth_averaged_velocity(5e-3)) == pytest.approx(u_ref, abs=6e-4)
        assert float(f.froude_number(5e-3)) == pytest.approx(fr_ref, abs=6e-3)


def test_profile_is_power_law_three_halves():
    """u = U (1 − s^{3/2}) (paper Eq. 18 with α = 3/2), ū = (3/5) U, q = h ū."""
    f = flow(27.0)
    h = 4e-3
    s = np.linspace(0, 1, 11)
    u = f.velocity(h * (1 - s), h)
    np.testing.assert_allclose(u, f.surface_velocity(h) * (1 - s**1.5), rtol=1e-14, atol=1e-15)
    assert f.shape_exponent == 1.5
    assert float(f.depth_averaged_velocity(h) / f.surface_velocity(h)) == pytest.approx(0.6)
    assert float(f.mass_flux_per_width(h, 2500.0)) == pytest.approx(
        2500.0 * 0.6 * h * float(f.depth_averaged_velocity(h)), rel=1e-15)
    assert float(f.depth_from_froude_number(f.froude_number(h))) == pytest.approx(h, rel=1e-14)


@pytest.mark.parametrize("theta", [15.0, 20.9, 32.76, 40.0])
def test_no_steady_flow_outside_mu_s_mu_2(theta):
    with pytest.raises(InputError, match="steady uniform flow"):
        flow(theta)


def test_n2_shifts_the_range():
    """With N2 < 0 the range is atan(μ_s/(1 − N2)) < θ < atan(μ_2/(1 − N2))."""
    lo, hi = BagnoldFlow.slope_range(LAW, -0.1)
    assert lo == pytest.approx(np.arctan(LAW.mu_s / 1.1))
    with pytest.raises(InputError, match="N2 = -0.1"):
        flow(np.degrees(hi) + 0.01, -0.1)
    flow(np.degrees(hi) - 0.01, -0.1)


def test_bad_parameters():
    with pytest.raises(InputError, match="volume_fraction"):
        BagnoldFlow(LAW, 0.5e-3, 1.2, np.radians(25))
    with pytest.raises(InputError, match="MuI"):
        BagnoldFlow(0.5, 0.5e-3, 0.6, np.radians(25))
    with pytest.raises(InputError, match="depth"):
        flow(25.0).depth_averaged_velocity(-1.0)
    assert isinstance(LAW, MuI)


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=60, deadline=None)
@given(n2=st.floats(-0.3, 0.0), fraction=st.floats(0.02, 0.98), depth=st.floats(1e-3, 2e-2))
def test_balance_property(n2, fraction, depth):
    """For any N2 <= 0 and any slope inside the steady range, μ(I(y)) p = ρ g sin θ (h − y)."""
    lo, hi = BagnoldFlow.slope_range(LAW, n2)
    f = flow(np.degrees(lo + fraction * (hi - lo)), n2)
    y = np.linspace(0.0, 0.9, 7) * depth
    p = f.pressure(y, depth, 2500.0)
    inertial = f.grain_diameter * f.shear_rate(y, depth) / np.sqrt(p / 2500.0)
    weight = f.volume_fraction * 2500.0 * f.gravity * np.sin(f.slope) * (depth - y)
    np.testing.assert_allclose(LAW.value(inertial) * p, weight, rtol=1e-11)
