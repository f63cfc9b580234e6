"""Validation 2 of part 2: the shallow limit of the cross-section solver (parts 1 and 2).

Case: the granular second-order fluid of Eq. 1 (μ(I) of Jop, Forterre & Pouliquen for glass
beads, as in test_granular_channel.py; N2 = −0.1, N1 = 0), θ = 25°, in smooth parabolic channels
of depth h = 10 mm and aspect ratio W/h = 20, 40, 80 (and 160 in the slow study).

References.
* The thin-layer theory of McElwaine, Takagi & Huppert (2012), Eq. 12–22 [S1, the paper's text
  in the paper], as derived from Eq. 1 in camber.symbolic (momentum.py, cross_flow.py;
  checked against the printed equations by ``camber verify``), generalised here to a curved bed
  y = B(z) by camber.symbolic.curved_bed (same ingredients, moving limits):
  (1 − N2) S_z q = −N2 ∂_z M and μ w|_S = −(1 − N2) U S_z − N2 ∂_z q, which for a flat bed are
  the paper's H_z/H = λ[f] U_z/U (Eq. 20) and Eq. 22 (tests below).
* Leading order of the down-slope flow: the side-by-side Bagnold flow, U(H) of
  camber.flow_rules.bagnold with the paper's p = ρ g cos θ (H − y)/(1 − N2).
* Expected error: O((h/W)²), the first neglected terms of the thin-layer expansion (lateral
  stresses and |A| − u_y are O(ε²) relative). The surface cross velocity carries in addition a
  logarithmic term: near the free surface u_y → 0 (Bagnold, u_y ∝ s^{1/2}) while u_z stays
  finite, so |A| ≈ u_y fails in a layer s ≲ H_z², and the N2 u_y u_z/|A| term adds
  ≈ −3 H_z² ln(1/s) to the relative surface velocity down to the grid or that layer
  (docs/numerics/shallow_limit.md §4): its observed order approaches 2 from below.
All errors are relative maxima over the central half |z| <= W/4.
"""

import re
from functools import cache

import numpy as np
import pytest
import sympy as sp

from camber.errors import InputError
from camber.rheology import LinearInI
from camber.section import Parabola, SectionProblem, SolverOptions, solve_section
from camber.section.secondary import solve_secondary
from camber.section.shallow_limit import predict_shallow_limit, shallow_limit_errors
from camber.symbolic import cross_flow as cf
from camber.symbolic import curved_bed as cb
from camber.symbolic.lambdified import height_exponent_power_law
from camber.symbolic.symbols import F0, M1, N2, U, Z, alpha, g_y, m, u, y
from tests.convergence import assert_order, local_orders, observed_order
from tests.laws import mu_i_law

pytestmark = [pytest.mark.analytic, pytest.mark.convergence]

DEPTH = 0.01
SLOPE = np.radians(25.0)
RATIOS = (20, 40, 80)
KEYS = ("surface_velocity", "surface_elevation", "surface_cross_velocity")


@cache
def _base(ratio, nz, ny, n2=-0.1):
    problem = SectionProblem(Parabola(width=ratio * DEPTH, depth=DEPTH), mu_i_law(n2=n2),
                             slope=SLOPE, density=1500.0)
    return solve_section(problem, nz=nz, ny=ny, options=SolverOptions(verbose=False))


@cache
def _errors(ratio, nz, ny):
    """(errors, prediction) of the part-2 solution on an nz × ny grid."""
    base = _base(ratio, nz, ny)
    prediction = predict_shallow_limit(base)
    return shallow_limit_errors(prediction, solve_secondary(base)), prediction


@cache
def _velocity_error(ratio, nz, ny):
    """(U error, |m(0) − 5/14|, |F0(0) − 3/5|, |λ[f](0) − λ_Bagnold|) of part 1 alone (no
    secondary solve needed); λ_Bagnold = λ[f](N2, 5/14) = 0.034722 (Eq. 20, α = 3/2)."""
    prediction = predict_shallow_limit(_base(ratio, nz, ny))
    inside = np.abs(prediction.z) <= ratio * DEPTH / 4 * (1 + 1e-12)
    bagnold = prediction.bagnold_surface_velocity[inside]
    error = np.max(np.abs(prediction.surface_velocity[inside] - bagnold)) / np.max(bagnold)
    centre = np.argmin(np.abs(prediction.z))
    bagnold_exponent = float(height_exponent_power_law(-0.1, 1.5))
    return (float(error), abs(prediction.shape_ratio[centre] - 5 / 14),
            abs(prediction.shape_flux[centre] - 3 / 5),
            abs(prediction.height_exponent[centre] - bagnold_exponent))


# --- the curved-bed thin-layer theory, derived (camber.symbolic.curved_bed) ----------------------

def test_cross_shear_over_a_curved_bed_is_derived_from_eq1():
    """Eq. 12 integrated down from the free surface y = S with p = g_y (S − y)/(1 − N2):
    μ w_y = −S_z u_y − N2 u_z (the lead's σ_yz = −p S_z), and the integrated form
    μ w = −S_z u − N2 ∂_z ∫_B^y u dy′ has that y-derivative and vanishes on the bed."""
    assert sp.simplify(cb.leading_pressure_curved() - g_y * (cb.S - y) / (1 - N2)) == 0
    expected = -sp.diff(cb.S, Z) * u.diff(y) - N2 * u.diff(Z)
    assert sp.simplify(cb.cross_shear_curved() - expected) == 0
    assert cb.check_mu_w_operator() == (0, 0)


def test_zero_net_cross_flow_for_any_profile():
    """∫_B^S μ w dy = −(1 − N2) S_z q − N2 ∂_z M for any u(y, z) (u = P″(y)Q(z)), and for
    u = U f((S − y)/H): q = H U F0, M = H² U M1."""
    assert sp.simplify((cb.net_cross_flow_curved() - cb.net_cross_flow_claim()).doit()) == 0
    assert sp.simplify((cb.surface_mu_w_curved() - cb.surface_mu_w_claim()).doit()) == 0
    q, moment = cb.profile_integrals()
    s = sp.Symbol("s", nonnegative=True)
    f0 = sp.Integral(sp.Function("f")(s), (s, 0, 1))
    m1 = sp.Integral(s * sp.Function("f")(s), (s, 0, 1))
    assert sp.simplify(q - cb.depth * U * f0) == 0
    assert sp.simplify(moment - cb.depth**2 * U * m1) == 0
    # the claim's solution: S_z = −N2 M_z/((1 − N2) q)
    assert sp.simplify(cb.surface_slope() - (-N2 * cb.M_z / ((1 - N2) * cb.q_s))) == 0


def test_flat_bed_reduces_to_eq20():
    """B = 0, S = H, fixed shape: H_z/H = λ[f] U_z/U with λ[f] = −N2 m/(1 − N2(1 − 2m))
    (camber.symbolic.cross_flow), and for f = 1 − s^α the paper's Eq. 20,
    λ = −½ N2 (1 + α)/(2 + α − N2)."""
    exponent = cb.flat_bed_height_exponent()
    assert sp.simplify(exponent - cf.profile_height_exponent()) == 0
    assert sp.simplify(exponent - (-N2 * m / (1 - N2 * (1 - 2 * m)))) == 0
    _, m_power = cf.profile_moments_of_power_law()
    assert sp.simplify(exponent.subs(m, m_power) - cf.power_law_height_exponent()) == 0
    paper = -sp.Rational(1, 2) * N2 * (1 + alpha) / (2 + alpha - N2)
    assert sp.simplify(exponent.subs(m, m_power) - paper) == 0


def test_flat_bed_reduces_to_eq22():
    """B = 0, S = H: μ w|_S = −(1 − N2) U H_z − N2 F0 ∂_z(U H) (general f, cross_flow), and for
    f = 1 − s^α (F0 = α/(1 + α)) the paper's Eq. 22 first line (cross_flow.power_law_...)."""
    surface = cb.flat_bed_surface_mu_w()
    assert sp.simplify(surface - cf.profile_surface_mu_w()) == 0
    f0_power, _ = cf.profile_moments_of_power_law()
    assert sp.simplify(surface.subs(F0, f0_power) - cf.power_law_surface_mu_w()) == 0


def test_part_two_linearisation_is_the_same_formula_on_the_base_state():
    """Part 2 linearises about the flat surface y = D: base p0 (p0(D) = 0), isotropic π = g_y δh,
    no N2·π term. Derived the same way: μ w_y = −(1 − N2) δh_z u_y − N2 u_z, and zero net flux
    is (1 − N2) δh_z q_D = −N2 ∂_z M_D — the curved-bed constraint with S → D inside q and M.
    So the prediction from the part-1 state is the consistent thin limit of part 2 at every N2."""
    dh = cb.delta_h
    expected = -(1 - N2) * sp.diff(dh, Z) * u.diff(y) - N2 * u.diff(Z)
    assert sp.simplify(cb.flat_surface_cross_shear() - expected) == 0
    net, claim = cb.flat_surface_net_cross_flow()
    assert sp.simplify((net - claim).doit()) == 0
    assert M1 not in claim.free_symbols


# --- the computed shallow channels -------------------------------------------------------------

def test_centre_velocity_is_the_side_by_side_bagnold_flow():
    """U(z) vs U_Bagnold(H(z)) over |z| <= W/4, part 1 on (2 W/h) × 128 cells (the error is set by
    the lateral stress, O(ε²)). Measured: 6.42e-2, 1.84e-2, 4.66e-3 at W/h = 20, 40, 80, order
    1.89 (local 1.81, 1.98); the profile shape at the centre tends to Bagnold's (m → 5/14,
    F0 → 3/5) at the same rate, and so does λ[f] of the computed shape at the centre to the
    Bagnold value of Eq. 20 (measured 0.03472 at W/h = 80). Refining to 256 cells in depth
    changes the W/h = 80 error by 2.3 % (docs §5)."""
    errors, m_err, f0_err, lam_err = zip(*(_velocity_error(r, 2 * r, 128) for r in RATIOS),
                                         strict=True)
    assert errors[0] > errors[1] > errors[2]
    assert_order(RATIOS, errors, 2.0)
    assert_order(RATIOS[-2:], errors[-2:], 2.0, tolerance=0.1)  # stricter: the finest pair
    for moments in (m_err, f0_err, lam_err):
        assert moments[0] > 3 * moments[1] > 9 * moments[2], moments


@pytest.fixture(scope="module")
def study():
    """Errors of part 2 against the thin-layer prediction on (8 W/h) × 32 cells."""
    return {r: _errors(r, 8 * r, 32) for r in RATIOS}


def test_surface_follows_the_curved_bed_eq20(study):
    """δh(z) − δh(0) vs S(z) − S(0) = ∫₀^z −N2 M_z/((1 − N2) q) dz over |z| <= W/4.
    Measured: 2.94e-2, 8.60e-3, 2.30e-3 at W/h = 20, 40, 80; order 1.84 (local 1.77, 1.91),
    expected 2."""
    errors = [study[r][0]["surface_elevation"] for r in RATIOS]
    assert errors[0] > errors[1] > errors[2]
    assert errors[-1] < 3e-3
    # looser than the project rule (0.2): pre-asymptotic at W/h <= 80 (measured 1.84)
    assert_order(RATIOS, errors, 2.0, tolerance=0.25)
    assert_order(RATIOS[-2:], errors[-2:], 2.0, tolerance=0.15)  # stricter: the finest pair


def test_surface_cross_velocity_follows_eq22(study):
    """w on the surface vs [−(1 − N2) U S_z − N2 q_z]/μ, μ = (1 − N2) tan θ, over |z| <= W/4.
    Measured: 1.07e-1, 3.69e-2, 1.14e-2; order 1.61 (local 1.53, 1.69): below 2 and rising, as
    the surface layer's logarithm predicts (module docstring; the slow study adds W/h = 160,
    local order 1.81)."""
    errors = [study[r][0]["surface_cross_velocity"] for r in RATIOS]
    assert errors[0] > errors[1] > errors[2]
    assert errors[-1] < 0.015
    # looser than the project rule below 2: the surface layer's logarithm (measured 1.61)
    assert_order(RATIOS, errors, 2.0, tolerance=(0.6, 0.1))
    local = local_orders(errors, RATIOS[1] / RATIOS[0])
    assert local[1] > local[0], local


def test_cross_velocity_below_the_surface_layer_is_second_order(study):
    """w(s, z) on the nodes with s >= 0.1 (below the surface layer) vs the thin-layer profile
    [−(1 − N2) S_z u − N2 ∂_z ∫_B^y u dy′]/μ (the flat-surface form part 2 solves,
    camber.symbolic.curved_bed.flat_surface_cross_shear), over |z| <= W/4. Measured: 7.57e-2,
    1.88e-2, 5.05e-3; order 1.95 (local 2.01, 1.90): the slower order of w|_S comes from the
    surface layer only."""
    errors = [study[r][0]["cross_velocity_below_surface"] for r in RATIOS]
    assert errors[0] > errors[1] > errors[2]
    assert_order(RATIOS, errors, 2.0, tolerance=0.15)  # stricter than the project rule
    surface = [study[r][0]["surface_cross_velocity"] for r in RATIOS]
    assert observed_order(RATIOS, errors) > observed_order(RATIOS, surface) + 0.2


def test_profile_shape_varies_along_the_channel_and_is_kept(study):
    """m(z) is not constant: the part of S_z from ∂_z M1, −N2 H ∂_z M1/((1 − N2) F0), is
    1.2e-2, 4.9e-3, 1.5e-3 of max|S_z| (an O(ε²) effect, of the size of the error of the
    prediction, so the exact ∂_z(H² U M1) form is used, not m(0))."""
    parts = []
    for r in RATIOS:
        prediction = study[r][1]
        inside = np.abs(prediction.z) <= r * DEPTH / 4 * (1 + 1e-12)
        parts.append(np.max(np.abs(prediction.surface_slope_shape_part[inside]))
                     / np.max(np.abs(prediction.surface_slope[inside])))
    assert parts[0] > 2 * parts[1] > 4 * parts[2] > 0, parts


def test_grid_is_fine_enough(study):
    """Refining once (both directions ×2) at W/h = 20 changes each error by less than 5 % of it
    (measured: surface elevation 0.05 %, w|_S 3.1 %, w below the surface layer 2.2 %; the
    logarithmic surface layer makes w|_S converge slowly in n_y, docs §5)."""
    coarse = study[20][0]
    fine, _ = _errors(20, 320, 64)
    for key in ("surface_elevation", "surface_cross_velocity", "cross_velocity_below_surface"):
        assert abs(fine[key] - coarse[key]) < 0.05 * coarse[key], (key, coarse[key], fine[key])


def test_prediction_refuses_bad_input():
    """central_fraction outside (0, 1] and an N2 that varies with I are refused by name."""
    base = _base(20, 16, 4)
    for bad in (0.0, 1.5, float("nan")):
        with pytest.raises(InputError, match="central_fraction"):
            predict_shallow_limit(base, central_fraction=bad)
    law = mu_i_law(n2=LinearInI(-0.1, -0.01))
    problem = SectionProblem(Parabola(width=0.2, depth=DEPTH), law, slope=SLOPE, density=1500.0)
    varying = solve_section(problem, nz=16, ny=4, options=SolverOptions(verbose=False))
    with pytest.raises(InputError, match="second_normal_stress_difference") as info:
        predict_shallow_limit(varying)
    # the message gives the range of N2 over the section (N2 = −0.1 − 0.01 I, I > 0)
    low, high = map(float, re.search(r"N2 from (\S+) to (\S+) over", str(info.value)).groups())
    assert low < high <= -0.1


@pytest.mark.slow
def test_shallow_limit_study_with_refinement():
    """The full study: W/h = 20, 40, 80, 160 on (8 W/h) × 64 cells, each refined once: to
    (16 W/h) × 128 for W/h <= 80, in depth only to (8 W/h) × 128 for W/h = 160 (both directions
    would need > 8 GB; n_z matters little at Δz = h/8). Orders are fitted on the refined grids.
    U from part 1 on (2 W/h) × n_y, n_y = 64, 128, 256 (Richardson: the U error of the column
    problem converges at order ≈ 1.5 in n_y, u_y ∝ s^{1/2} at the surface, and does not depend
    on W/h). Prints the table quoted in docs/numerics/shallow_limit.md §5. Measured orders in
    h/W: U 1.93 (local 1.80, 1.95, 2.04), S 1.88 (1.78, 1.91, 1.95), w|_S 1.61 (1.46, 1.60,
    1.78), w at s >= 0.1 1.99 (1.97, 2.01, 1.99); grid changes <= 0.8 %, 8.9 %, 5.8 % of the
    S, w|_S, w(s >= 0.1) errors."""
    ratios = (20, 40, 80, 160)
    table = {r: _errors(r, 8 * r, 64)[0] for r in ratios}
    refined = {r: _errors(r, 16 * r if r <= 80 else 8 * r, 128)[0] for r in ratios}
    levels = {r: [_velocity_error(r, 2 * r, ny)[0] for ny in (64, 128, 256)] for r in ratios}
    velocity = {r: levels[r][-1] for r in ratios}
    print("\nW/h  U-U_B      dU(ref)    S-S_pred   dS(ref)    wS-wpred   dwS(ref)   "
          "w(s>=.1)   dw(ref)")
    for r in ratios:
        row = [velocity[r], levels[r][2] - levels[r][1]]
        for key in ("surface_elevation", "surface_cross_velocity",
                    "cross_velocity_below_surface"):
            row += [refined[r][key], refined[r][key] - table[r][key]]
        print(f"{r:<4d} " + " ".join(f"{v:+.3e}" for v in row))
    orders = {}
    series = {"surface_velocity": velocity}
    for key in ("surface_elevation", "surface_cross_velocity", "cross_velocity_below_surface"):
        series[key] = {r: refined[r][key] for r in ratios}
    for key, data in series.items():
        errors = [data[r] for r in ratios]
        orders[key] = (observed_order(ratios, errors), local_orders(errors, ratios[1] / ratios[0]))
        print(f"{key}: order {orders[key][0]:.3f}, local "
              + ", ".join(f"{v:.3f}" for v in orders[key][1]))
        assert all(a > b for a, b in zip(errors, errors[1:], strict=False)), (key, errors)
    for key in ("surface_velocity", "surface_elevation", "cross_velocity_below_surface"):
        errors = [series[key][r] for r in ratios]
        assert_order(ratios, errors, 2.0, tolerance=0.15)  # stricter than the project rule
        assert_order(ratios[-2:], errors[-2:], 2.0, tolerance=0.1)  # stricter: the finest pair
    local_w = orders["surface_cross_velocity"][1]
    assert all(b > a for a, b in zip(local_w, local_w[1:], strict=False)), local_w
    errors = [series["surface_cross_velocity"][r] for r in ratios]
    # the finest pair at least 1.7 (rising toward 2): looser than the project rule below 2
    assert_order(ratios[-2:], errors[-2:], 2.0, tolerance=(0.3, np.inf))
    # discretisation well below the shallowness error
    for r in ratios:
        first, second = levels[r][1] - levels[r][0], levels[r][2] - levels[r][1]
        order = np.log2(abs(first / second))
        # declared ≈ 1.5 in n_y (u_y ∝ s^{1/2}); window (1.2, 2.2), looser than the project rule
        assert_order([64, 128], [first, second], 1.5, tolerance=(0.3, 0.7))
        estimate = abs(second) / (2**order - 1)  # Richardson error of the n_y = 256 value
        print(f"W/h = {r}: U grid order {order:.2f}, estimated grid error {estimate:.2e} "
              f"({estimate / velocity[r]:.1%} of the U error)")
        assert estimate < 0.1 * velocity[r], (r, levels[r])
    for r in ratios:
        for key, share in (("surface_elevation", 0.03), ("surface_cross_velocity", 0.1),
                           ("cross_velocity_below_surface", 0.1)):
            change = abs(refined[r][key] - table[r][key])
            assert change < share * refined[r][key], (r, key, change / refined[r][key])
