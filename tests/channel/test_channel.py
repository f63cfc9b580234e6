"""The steady channel between levées: first integral vs Newton collocation, structure, N2."""

import numpy as np
import pytest
import xarray as xr

from camber.channel.collocation import DegenerateChannelError
from camber.channel.curves import channel_slope_range, flux_curves
from camber.channel.first_integral import (
    FluxOutOfRangeError,
    _ScalarFriction,
    centre_froude_number,
    depth_band,
    flat_channel_at_depth,
    friction_integral,
    reference_depth,
    solve_flat_channel,
)
from camber.channel.problem import ChannelProblem
from camber.channel.solution import solve_channel
from camber.errors import InputError
from camber.flow_rules import material
from camber.thin_layer import Bagnold, height_exponent_for_profile, surface_height

pytestmark = pytest.mark.analytic

GLASS = material("glass-beads")
SLOPE = np.radians(25.0)
PROBLEM = ChannelProblem(GLASS, SLOPE, 0.5e-3)  # 0.5 g/s: a resolved channel, W = 0.15 m
KAPPA = GLASS.friction_exponent  # 1e-3 [R]


@pytest.fixture(scope="module")
def reference():
    return solve_flat_channel(PROBLEM)


def test_closed_form_friction_integral_matches_quadrature():
    """Ĝ(Fr) in closed form vs adaptive quadrature of μ_b − tan θ, on both branches; the array
    form (friction_integral) is the scalar one (_ScalarFriction.integral, the single
    implementation) element by element, and 0 at Fr <= 0."""
    from scipy import integrate

    h = 1.7315e-3
    fast = _ScalarFriction(PROBLEM, h)
    mu = PROBLEM.friction
    for f in (0.01, 0.1, 0.136, 0.2, 0.5):
        quad = integrate.quad(lambda x: float(mu.value(h, x)) - np.tan(SLOPE), 0, f,
                              points=[0.136] if f > 0.136 else None, epsabs=1e-14)[0]
        assert float(friction_integral(PROBLEM, h, f)) == pytest.approx(quad, abs=1e-13)
        assert fast.integral(f) == pytest.approx(quad, abs=1e-13)
        assert fast.excess(f) == pytest.approx(float(mu.value(h, f)) - np.tan(SLOPE), abs=1e-15)
    f = np.array([[0.0, 0.01, 0.136], [0.2, 0.5, -1.0]])
    expected = [[fast.integral(x) for x in row] for row in np.maximum(f, 0.0)]
    np.testing.assert_array_equal(friction_integral(PROBLEM, h, f), expected)
    assert friction_integral(PROBLEM, h, f)[1, 2] == 0.0 == fast.integral(0.0)


def test_friction_integral_has_no_cancellation_at_small_kappa():
    """Ĝ at κ = 10⁻³ and tiny Fr against 50-digit arithmetic (mpmath) of the defining form
    (μ_S − t) F + (μ_D* − μ_S) β* x^{κ+1}/(κ+1): the closed form used here keeps ~1e-9
    relative accuracy where Ĝ/F is a small difference of O(0.1) numbers."""
    import mpmath as mp

    precision = mp.mp.dps
    with mp.workdps(50):
        h = 1.7315e-3  # h/h* − 1 ≈ 4e-4: the bottom of the band at 25°
        mu, rule = PROBLEM.friction, GLASS.flow_rule
        t = mp.tan(mp.mpf(SLOPE))
        t1, t2, z3 = (mp.tan(mp.mpf(a)) for a in (rule.static_angle, rule.limiting_angle,
                                                   mu.start_angle))
        hh, L, b, bs, k = (mp.mpf(v) for v in (h, rule.length, rule.beta, 0.136, KAPPA))
        mu_s = z3 + (t2 - t1) / (1 + hh / L)
        mu_ds = t1 + (t2 - t1) / (1 + b * hh / (L * bs))
        fast = _ScalarFriction(PROBLEM, h)
        for f in (1e-12, 1e-9, 1e-6, 1e-3, 0.1):
            x = mp.mpf(f) / bs
            exact = (mu_s - t) * f + (mu_ds - mu_s) * bs * x ** (k + 1) / (k + 1)
            assert float(friction_integral(PROBLEM, h, f)) == pytest.approx(float(exact),
                                                                            rel=1e-9)
            assert fast.integral(f) == pytest.approx(float(exact), rel=1e-9)
            assert fast.excess(f) == pytest.approx(float(mu_s + x**k * (mu_ds - mu_s) - t),
                                                   rel=1e-9)
    assert mp.mp.dps == precision  # the 50 digits do not leak into other tests


def test_flat_channel_convergence_error_reports_its_tolerance(monkeypatch):
    """If Brent's method on Q(h) fails, the ConvergenceError names the tolerance actually asked
    of it (DEPTH_TOLERANCE = 1e-12, the xtol and rtol passed to brentq), not another number."""
    from camber.channel import first_integral
    from camber.errors import ConvergenceError

    asked = {}
    brentq = first_integral.optimize.brentq

    def failing_brentq(f, a, b, xtol, rtol, **kwargs):
        if f.__name__ != "flux_error":  # the depth band's own root finding runs as usual
            return brentq(f, a, b, xtol=xtol, rtol=rtol, **kwargs)
        asked.update(xtol=xtol, rtol=rtol)
        raise ValueError("no convergence (test)")

    monkeypatch.setattr(first_integral.optimize, "brentq", failing_brentq)
    with pytest.raises(ConvergenceError, match="tolerance 1e-12; no convergence") as info:
        solve_flat_channel(PROBLEM)
    assert info.value.tolerance == first_integral.DEPTH_TOLERANCE == 1e-12
    assert asked == {"xtol": 1e-12, "rtol": 1e-12}


def test_equal_area_root(reference):
    """At Fr_c, Ĝ = 0 (the first integral vanishes at the centre) and μ_b < tan θ there; the
    band of depths sits just above h* = h_stop (β* + Γ)/β (μ_D(h*, β*) = tan θ)."""
    h = reference.depth
    fr_c = centre_froude_number(PROBLEM, h)
    assert abs(float(friction_integral(PROBLEM, h, fr_c))) < 1e-15
    assert float(PROBLEM.friction.value(h, fr_c)) < np.tan(SLOPE)
    h_star = reference_depth(PROBLEM)
    assert float(GLASS.flow_rule.basal_friction(h_star, 0.136)) == pytest.approx(np.tan(SLOPE),
                                                                                 rel=1e-14)
    lo, hi = depth_band(PROBLEM)
    assert h_star < lo < h < hi < float(PROBLEM.friction.h_start(SLOPE))
    assert centre_froude_number(PROBLEM, h_star * (1 + 1e-5)) is None  # below h_min
    assert centre_froude_number(PROBLEM, hi * (1 + 1e-3)) is None  # Fr_c < 1e-7 there


@pytest.mark.parametrize("slope_deg", [22.05, 22.5, 25.0, 29.0, 32.0])
def test_kappa_1e3_band_of_depths_exists_and_flux_is_monotone(slope_deg):
    """With the quoted κ = 10⁻³ [R] channels exist in a narrow band h/h* − 1 ∈ ~[4e-4, 2e-2]
    (O(κ)), which a grid in h (5–9 % steps) misses. On it Q(h) and W(h) fall strictly from the
    wide-plug end (h_min) to the thin end: one depth per flux (uniqueness of the flat
    channel)."""
    p = ChannelProblem(GLASS, np.radians(slope_deg), 1e-3)
    h_star = reference_depth(p)
    lo, hi = depth_band(p)
    assert 1e-4 < lo / h_star - 1 < hi / h_star - 1 < 5e-2
    chans = [flat_channel_at_depth(p, lo + (hi - lo) * e) for e in np.geomspace(1e-9, 0.999, 30)]
    assert all(c is not None for c in chans)
    assert np.all(np.diff([c.mass_flux for c in chans]) < 0)
    assert np.all(np.diff([c.width for c in chans]) < 0)


def test_channel_at_22_5_degrees_75_g_per_s():
    """First-integral values (a reviewer's independent figures: h = 5.854 mm, W ≈ 0.95 m): h just
    above h_stop(22.5°) = 5.846 mm, by O(κ). Regression pin of camber's own output at 1e-4 mm; the
    inputs are κ = 1e-3 and β* = 0.136 ([R], unconfirmed), ζ3 = 22° (assumed) and the lateral
    factor 1 (derived; Baker's ½ unconfirmed), so these are not published values."""
    ch = solve_flat_channel(ChannelProblem(GLASS, np.radians(22.5), 75e-3))
    assert ch.depth * 1e3 == pytest.approx(5.8541, abs=1e-4)
    assert ch.width == pytest.approx(0.9456, abs=1e-3)
    h_stop = float(GLASS.flow_rule.h_stop(np.radians(22.5)))
    assert 0 < ch.depth / h_stop - 1 < 2 * KAPPA


def test_degenerate_without_viscosity():
    """Rocha et al. 2019 [S1 abstract]: without the viscous term, plug flow and no width
    selection; the solver says so instead of returning a number."""
    inviscid = ChannelProblem(GLASS, SLOPE, 0.5e-3, lateral_factor=0.0)
    with pytest.raises(DegenerateChannelError, match="degenerate.*no W is selected"):
        solve_channel(inviscid)


def test_collocation_matches_first_integral(reference):
    """N = 400 (graded mesh): W and h agree with the semi-analytic solution to the
    discretisation error (order 2, tests/channel/test_mesh_convergence.py: W −5.2e-6 relative,
    h −6.1e-10)."""
    sol = solve_channel(PROBLEM, nodes=400)
    assert sol.width == pytest.approx(reference.width, rel=1e-5)
    assert sol.depth == pytest.approx(reference.depth, rel=2e-9)
    assert sol.flat.report.residual < 1e-10 and sol.flat.report.iterations < 10
    assert sol.flat.report.mesh == "graded" and "graded" in sol.flat.report.summary()


def test_unique_from_two_initial_guesses(reference):
    """Three different starts (the first-integral solution; 20 % wider, 2 % deeper with 80 % of
    the centre speed; 50 % wider with a parabola at 70 %) converge to the same W and h."""
    a = solve_channel(PROBLEM, nodes=200)
    uc = 0.8 * reference.centre_velocity
    b = solve_channel(PROBLEM, nodes=200, initial=(1.2 * reference.width, 1.02 * reference.depth,
                                                   lambda xi: uc * (1 - xi**2) ** 2))
    assert b.flat.report.iterations > a.flat.report.iterations
    assert b.width == pytest.approx(a.width, rel=1e-9)
    assert b.depth == pytest.approx(a.depth, rel=1e-9)
    np.testing.assert_allclose(b.flat.velocity, a.flat.velocity, rtol=1e-7, atol=1e-12)
    far = (1.5 * reference.width, 1.03 * reference.depth,
           lambda xi: 0.7 * reference.centre_velocity * (1 - xi**2))
    c = solve_channel(PROBLEM, nodes=200, initial=far)
    assert c.width == pytest.approx(a.width, rel=1e-9)
    assert c.depth == pytest.approx(a.depth, rel=1e-9)


def test_flux_conserved_and_interface_conditions():
    """ρ_s φ ∫ h ū dz (trapezoid on the Dataset's graded z) = Q to the Newton tolerance; ū = 0
    at the interfaces; profile largest at the centre. Zero shear stress at the interfaces, in two
    ways: the one-sided ∂_z ū over the last cell is < 3e-6 of ū_c/(W/2) (N = 200, measured
    1.4e-6; the exact ū_z ∝ d ln(1/d) over a cell d ~ Δ³ W/2), and the force balance over the
    channel, ∫ H (tan θ − μ_b) dz = (stress at ±W/2) = 0, holds to 3e-4 of ∫ H |tan θ − μ_b| dz
    (trapezoid; measured 1.4e-4, falling like N^-2.5: 5.3e-3 at N = 50, 2.8e-5 at N = 400)."""
    ds = solve_channel(PROBLEM, nodes=200).to_dataset()
    z = ds["z"].values
    q = GLASS.bulk_density * np.trapezoid(ds["surface_height"] * ds["depth_averaged_velocity"], z)
    assert q == pytest.approx(PROBLEM.mass_flux, rel=1e-10)
    u = ds["depth_averaged_velocity"].values
    assert u[0] == u[-1] == 0.0
    assert np.argmax(u) == u.size // 2
    edge_gradient = (u[-2] - u[-1]) / (z[-1] - z[-2])
    assert 0 < edge_gradient < 3e-6 * u.max() / z[-1]
    excess = ds["surface_height"].values * (np.tan(SLOPE) - ds["basal_friction"].values)
    assert abs(np.trapezoid(excess, z)) < 3e-4 * np.trapezoid(np.abs(excess), z)
    assert float(ds["width"]) == pytest.approx(z[-1] - z[0], rel=1e-14)
    assert ds["width"].attrs["units"] == ds["depth"].attrs["units"] == "m"


def test_flat_surface_without_n2():
    ds = solve_channel(PROBLEM, nodes=100).to_dataset()
    assert float(ds["height_exponent"]) == 0.0
    assert np.all(ds["surface_height"].values == float(ds["depth"]))


def test_n2_negative_surface_highest_at_centre():
    """N2 = −0.1: λ[f] of the Bagnold profile (0.0347, docs/references.md, "The paper" [D]);
    H = H0 (U/U0)^λ (Eq. 21) everywhere, the same as camber.thin_layer.surface_height; highest
    at the centre, decreasing monotonically to the levées."""
    problem = ChannelProblem(GLASS, SLOPE, 0.5e-3, second_normal_stress_difference=-0.1)
    sol = solve_channel(problem, nodes=200)
    ds = sol.to_dataset()
    lam = float(ds["height_exponent"])
    assert lam == pytest.approx(float(height_exponent_for_profile(-0.1, Bagnold())), rel=1e-15)
    assert lam == pytest.approx(0.0347, abs=5e-5)
    H = ds["surface_height"].values
    U = ds["surface_velocity"].values
    centre = H.size // 2
    assert np.argmax(H) == centre and H[centre] == pytest.approx(float(ds["depth"]))
    assert np.all(np.diff(H[centre:]) <= 0)
    inner = U > 0
    np.testing.assert_allclose(H[inner], surface_height(ds["z"].values[inner], U[inner], lam,
                                                        H[centre], U.max()), rtol=1e-13)
    half = sol.curved.depth_profile
    np.testing.assert_allclose(H[centre:], half, rtol=1e-13, atol=1e-16)
    assert sol.curved.report.residual < 1e-10


@pytest.fixture(scope="module")
def paper_curves():
    return flux_curves(GLASS, np.radians(22.5), nodes=120)


def test_width_and_depth_with_flux_at_the_paper_rates(paper_curves):
    """At 22.5° (default material) over 31–218 g/s: W grows with Q; h does NOT grow.

    One might expect "W and h grow with Q". In this flat-surface Rocha-type model that cannot
    hold for h: a channel exists only for h/h* − 1 = O(κ) (h* = h_stop(θ) at β* = β, Γ = 0), so
    h ≈ h*(θ)(1 + O(κ)) whatever Q is, and the flux is taken up by the width. Measured: h/h* − 1
    falls from 1.8e-3 to 7.9e-4 (towards h_min, the wide-plug end) while W goes from 0.70 to
    1.36 m, consistent with the paper's observation that the margins sit slightly above
    H_stop."""
    curves = paper_curves
    w = curves["width"].values
    assert np.all(np.isfinite(w)), curves.attrs["failures"]
    assert np.all(np.diff(w) > 0)
    # N = 120 (graded): W within its O(N^-2) error (5.8e-5 relative), h within 3e-7 (1.4e-7
    # at 31 g/s)
    np.testing.assert_allclose(curves["width"], curves["reference_width"], rtol=1e-4)
    np.testing.assert_allclose(curves["depth"], curves["reference_depth"], rtol=3e-7)
    h_ref = curves["reference_depth"].values
    h_star = reference_depth(ChannelProblem(GLASS, np.radians(22.5), 1.0))
    assert np.all((h_ref / h_star - 1 > 0) & (h_ref / h_star - 1 < 2 * KAPPA))
    assert np.all(np.diff(h_ref) < 0)


def test_depth_versus_flux_follows_the_small_kappa_asymptotics(paper_curves):
    """The expectation "W and h grow with Q", made explicit and checkable: h FALLS toward h* as Q
    grows, at the rate the first integral predicts, while W grows like Q^{1/3}.

    Small-κ asymptotics (camber.channel.curves.SmallKappaAsymptotics, docs/channel.md): on the
    intermediate branch ln(Fr_c/β*) = log1p((m + κa)/c)/κ ≈ 1 − |m|/(κc) with m = μ_D(h, β*) −
    tan θ ≈ −M′(h − h*), and Ĝ ≈ κ c F ln(Fr_c/F), so Fr_c = (Q/Q₁)^{2/3}, W = 2ℓ
    sqrt(2π Fr_c/(κc)), mean velocity ū_c/√3 and h = h* + (κc/M′)[1 + (2/3) ln(Q_β/Q)]:
    dh/d ln Q = −(2/3) κc/M′ = −3.047 µm at 22.5°. Measured over 31…139 g/s (below Q_β =
    211.7 g/s): h − h* within 1.6e-3 of the formula (relative), W within 7e-4, Δh/Δln Q =
    −3.054 µm (0.23 %), Q/(ρ h W ū_c) = (1 − 1.7e-4)/√3. At 218 g/s > Q_β the centre is on the
    dynamic branch (Fr_c = 0.1361 > β*) and the formula no longer applies; h still falls.
    (The power law Fr_c ≈ κ a β*/|m| is the first-order Padé of this exponential near
    Fr_c = β* only: 0.0595 against 0.0377 at 31 g/s.)"""
    from camber.channel.curves import small_kappa_asymptotics

    slope = np.radians(22.5)
    asym = small_kappa_asymptotics(GLASS, slope)
    rule, mu = GLASS.flow_rule, GLASS.hysteretic_friction
    h_star = asym.reference_depth
    step = 1e-7 * h_star  # M′ = −dμ_D(h, β*)/dh at h*, by central differences
    slope_mu = (rule.basal_friction(h_star + step, 0.136) - rule.basal_friction(h_star - step,
                                                                                  0.136))
    assert asym.depth_coefficient == pytest.approx(-slope_mu / (2 * step), rel=1e-6)
    assert asym.static_excess == pytest.approx(float(mu.static(h_star)) - np.tan(slope),
                                               rel=1e-12)
    assert asym.branch_flux == pytest.approx(0.2117, abs=1e-4)
    q = paper_curves["mass_flux"].values
    below = q < asym.branch_flux
    assert below.tolist() == [True] * 5 + [False]
    for name in ("depth", "reference_depth"):
        h = paper_curves[name].values
        assert np.all(h > h_star) and np.all(np.diff(h) < 0)  # falls toward h*
        excess = h - h_star
        np.testing.assert_allclose(excess[below], asym.depth(q[below]) - h_star, rtol=3e-3)
        rate = np.diff(h[below]) / np.diff(np.log(q[below]))
        np.testing.assert_allclose(rate, asym.depth_per_log_flux, rtol=5e-3)
    w = paper_curves["width"].values
    assert np.all(np.diff(w) > 0)
    np.testing.assert_allclose(w[below], asym.width(q[below]), rtol=1e-3)
    np.testing.assert_allclose(paper_curves["asymptotic_depth"], asym.depth(q), rtol=1e-15)
    for flux, width, depth in zip(q, paper_curves["reference_width"].values,
                                  paper_curves["reference_depth"].values, strict=True):
        fr_c = centre_froude_number(ChannelProblem(GLASS, slope, flux), depth)
        if flux < asym.branch_flux:
            assert fr_c < 0.136
            assert fr_c == pytest.approx(float(asym.centre_froude_number(flux)), rel=5e-3)
            mean = flux / (GLASS.bulk_density * depth * width * fr_c
                           * np.sqrt(9.81 * np.cos(slope) * depth))
            assert mean * np.sqrt(3) == pytest.approx(1.0, abs=5e-4)
        else:
            assert fr_c > 0.136


@pytest.mark.parametrize("slope_deg, n_below", [(22.2, 3), (23.0, 2)])
def test_small_kappa_depth_law_on_other_slopes(slope_deg, n_below):
    """The same law on other slopes, first integral only: dh/d ln Q = −(2/3) κc/M′ (−4.64 µm at
    22.2°, −1.76 µm at 23°; measured within 0.35 %) and h − h* within 3e-3 of the formula for
    the paper's rates 31, 75 and 218 g/s that lie below Q_β (380 and 96 g/s)."""
    from camber.channel.curves import small_kappa_asymptotics

    slope = np.radians(slope_deg)
    asym = small_kappa_asymptotics(GLASS, slope)
    q = np.array([x for x in (31e-3, 75e-3, 218e-3) if x < asym.branch_flux])
    assert q.size == n_below
    h = np.array([solve_flat_channel(ChannelProblem(GLASS, slope, x)).depth for x in q])
    h_star = asym.reference_depth
    np.testing.assert_allclose(h - h_star, asym.depth(q) - h_star, rtol=3e-3)
    np.testing.assert_allclose(np.diff(h) / np.diff(np.log(q)), asym.depth_per_log_flux,
                               rtol=5e-3)


def test_wide_plug_limit_and_its_width_estimate():
    """Beyond the widest resolved channel (h − h_min = 1e-10 of the band) the flux is refused
    with the plug-asymptotic width W_r + (Q − Q_r)/(ρ h ū_c); at 32° for glass beads 75 g/s
    needs about 253 m (h = 0.0632 mm, ū_c ≈ 3 mm/s)."""
    p = ChannelProblem(GLASS, np.radians(32.0), 75e-3)
    with pytest.raises(FluxOutOfRangeError, match="plug about") as info:
        solve_flat_channel(p)
    err = info.value
    h_min, _ = depth_band(p)
    ch = flat_channel_at_depth(p, h_min * (1 + 1e-12))
    estimate = 75e-3 / (GLASS.bulk_density * h_min * ch.centre_velocity)
    assert err.plug_width == pytest.approx(estimate, rel=1e-3)
    assert 240 < err.plug_width < 270 and err.largest < 1e-5


def test_slope_range():
    lo, hi = channel_slope_range(GLASS, samples=20)
    assert np.degrees(lo) == pytest.approx(20.9, abs=0.01)
    assert np.degrees(hi) == pytest.approx(32.76, abs=0.01)


def test_bad_input():
    with pytest.raises(InputError, match="flux"):
        ChannelProblem(GLASS, SLOPE, -1.0)
    with pytest.raises(InputError, match="slope"):
        ChannelProblem(GLASS, np.radians(35.0), 1e-3)
    with pytest.raises(InputError, match="n2"):
        solve_channel(ChannelProblem(GLASS, SLOPE, 0.5e-3, second_normal_stress_difference=0.1))
    with pytest.raises(InputError, match="flux.*g/s"):
        solve_channel(ChannelProblem(GLASS, np.radians(32.0), 75e-3))
    with pytest.raises(InputError, match="flux.*g/s"):  # below the thinnest resolved channel
        solve_channel(ChannelProblem(GLASS, SLOPE, 1e-12))
    with pytest.raises(InputError, match="material"):
        material("basalt")
    with pytest.raises(InputError, match="steady levee channel"):  # h_start(27°) < h*, β* = 1
        depth_band(ChannelProblem(GLASS.with_hysteresis(np.radians(21.0), 1.0, 1e-3),
                                  np.radians(27.0), 1e-3))


def test_dataset_round_trip(tmp_path):
    from camber.io.netcdf import write_dataset

    ds = solve_channel(PROBLEM, nodes=60).to_dataset()
    path = write_dataset(ds, tmp_path / "c.nc")
    with xr.open_dataset(path, engine="h5netcdf") as back:
        assert float(back["width"]) == pytest.approx(float(ds["width"]))
        assert "zeta3" in back.attrs["assumed_parameters"]


@pytest.mark.slow
def test_slopes_carrying_the_paper_rates():
    """The slopes on which a resolved channel carries 31 and 218 g/s (default material):
    a window above ζ3 = 22° that narrows as Q grows."""
    from camber.channel.curves import flux_slope_range

    low = flux_slope_range(GLASS, 31e-3, samples=12, refinements=8)
    high = flux_slope_range(GLASS, 218e-3, samples=12, refinements=8)
    assert low[0] < np.radians(22.5) < low[1] and high[0] < np.radians(22.5) < high[1]
    assert high[1] < low[1]


def test_steepest_slope_for_the_issue_flux():
    """75 g/s: the widest resolved channel carries it up to 23.28° (bisection on Q_max(θ));
    just below that the flux solves, just above it is refused."""
    from camber.channel.curves import steepest_slope_for_flux

    best = steepest_slope_for_flux(GLASS, 75e-3, np.radians(32.0))
    assert np.degrees(best) == pytest.approx(23.28, abs=0.01)
    solve_flat_channel(ChannelProblem(GLASS, best - np.radians(0.02), 75e-3))
    with pytest.raises(FluxOutOfRangeError):
        solve_flat_channel(ChannelProblem(GLASS, best + np.radians(0.02), 75e-3))


def test_n2_centre_height_against_flux():
    """The paper's mechanism with N2 = −0.1 at 22.5°: does the centre-line surface height H(0)
    grow with Q? Measured (not assumed): no, not beyond the mesh error. H(0) sits 3.2 % above
    the flat depth (H = H0 (U/U0)^λ lowers the margins, and the friction then needs a deeper
    centre) at every flux, and H(0) differs by < 1e-3 (relative) between 31 and 218 g/s (N =
    400: 6.0432 and 6.0463 mm; N = 100 here). W shrinks markedly (0.70 → 0.20 m at 31 g/s)."""
    out = {}
    for q in (31e-3, 218e-3):
        sol = solve_channel(ChannelProblem(GLASS, np.radians(22.5), q,
                                           second_normal_stress_difference=-0.1), nodes=100)
        out[q] = sol
        assert 0.025 < sol.depth / sol.flat.depth - 1 < 0.04
        assert sol.width < sol.flat.width
    assert abs(out[218e-3].depth / out[31e-3].depth - 1) < 1e-3
    assert out[218e-3].width > out[31e-3].width


@pytest.mark.slow
def test_n2_mesh_convergence():
    """N2 = −0.1, 22.5°, 75 g/s (no exact reference). On the graded mesh W and H(0) at N = 100,
    200, 400 agree with N = 800 to 1e-5 (measured W 0.3419733, 0.3419757, 0.3419740, 0.3419749 m,
    H(0) 6.0463664, 6.0463350, 6.0463190, 6.0463198 mm: converged to the 1e-6 level, without a
    clean three-level order, since h = H0 (U/U0)^λ → 0 like d^{2λ} at the interface is smooth on
    no algebraic mesh). The uniform mesh at N = 400 is 1.1e-3 off in W (its first-order error)."""
    def solve(n, mesh="graded"):
        return solve_channel(ChannelProblem(GLASS, np.radians(22.5), 75e-3,
                                            second_normal_stress_difference=-0.1), nodes=n,
                             mesh=mesh)

    finest = solve(800)
    for n in (100, 200, 400):
        sol = solve(n)
        assert sol.width == pytest.approx(finest.width, rel=1e-5)
        assert sol.depth == pytest.approx(finest.depth, rel=1e-5)
    assert abs(solve(400, "uniform").width / finest.width - 1) > 5e-4


def test_width_scales_with_the_square_root_of_the_lateral_factor():
    """At a fixed depth the first integral makes the channel width ∝ sqrt(ν): the unconfirmed [R]
    choice between the derived lateral factor 1 and the quoted ½ of Baker et al. (2016) changes W
    by exactly 1/√2 (so a reader knows what that choice is worth)."""
    import dataclasses

    from camber.channel.first_integral import flat_channel_at_depth

    depth = solve_flat_channel(PROBLEM).depth
    full = flat_channel_at_depth(PROBLEM, depth)
    half = flat_channel_at_depth(dataclasses.replace(PROBLEM, lateral_factor=0.5), depth)
    assert half.width / full.width == pytest.approx(1 / np.sqrt(2), rel=1e-10)
