"""From Eq. 15 to the height exponent: cross-slope velocity and zero net cross-flow (Eq. 15–22).

Starting point is the cross-slope balance integrated from the bed with C(Z) = 0 (paper Eq. 15),

    μ w = − u H_Z − N2 ∂_Z ∫₀^y u dy′,

written here once as an operator on a velocity field u(y, Z) (:func:`mu_w_eq15`). That this operator
follows from Eq. 1 through the ε-expansion and the momentum balances (Eq. 3–14) is checked in
:mod:`camber.symbolic.momentum`. Everything else in this module is computed by SymPy from it:

* the kinematic condition, zero net cross-flow ∫₀^H w dy = 0 (Eq. 17), solved for H_Z,
* the power-law profile u = U (1 − s^α) (Eq. 18): w (Eq. 19), λ (Eq. 20), μ w|_{s=0} (Eq. 22),
* any profile u = U(Z) f(s) with f(0) = 1, f(1) = 0 (beyond the paper): λ[f] in terms of
  m = M1/F0 and μ w|_{s=0} in terms of F0 (F0 = ∫₀¹ f ds, M1 = ∫₀¹ s f ds),
* the exact consequences: the supremum of λ over N2 < 0, the inverse N2(λ) and the α below which
  the surface drift reverses as N2 → 0.

Each function is cached: the derivation runs once per process, in well under a second.
Results are in the plain symbols of :mod:`camber.symbolic.symbols` (H, U, H_z, U_z), in which ε
cancels (Eq. 15 and Eq. 17 are homogeneous in ε after Z = ε z).
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from camber.symbolic.symbols import (
    F0,
    M1,
    N2,
    H,
    H_s,
    H_z,
    U,
    U_s,
    U_z,
    Z,
    alpha,
    f,
    lam,
    m,
    s,
    t,
    to_plain,
    y,
)

__all__ = [
    "mu_w_eq15",
    "mu_w_in_depth_coordinate",
    "power_law_velocity",
    "profile_velocity",
    "power_law_mu_w",
    "profile_mu_w",
    "net_cross_flow",
    "power_law_net_cross_flow",
    "profile_net_cross_flow",
    "height_exponent_from_constraint",
    "power_law_height_exponent",
    "profile_height_exponent",
    "profile_moments_of_power_law",
    "power_law_surface_mu_w",
    "profile_surface_mu_w",
    "surface_mu_w_eliminated",
    "height_exponent_bound",
    "inverse_height_exponent",
    "drift_reversal_exponent",
    "concrete_profile_mu_w",
    "concrete_profile_height_exponent",
    "concrete_profile_surface_mu_w",
]

_y_prime = sp.Symbol("y_prime", real=True)
_K = sp.Function("K")  # a second antiderivative of the profile: f = K''
_K1 = sp.Function("K_1")  # K' evaluated at a point


def mu_w_eq15(u: sp.Expr) -> sp.Expr:
    """μ w = − u H_Z − N2 ∂_Z ∫₀^y u dy′ (paper Eq. 15) for a velocity ``u`` in (y, Z).

    The y′-integral is rewritten by SymPy in the depth variable t = 1 − y′/H (y′ = H (1 − t))
    and done there (it stays unevaluated for an undetermined profile f); the Z-derivative then
    follows Leibniz's rule with the moving limit t = 1 − y/H.
    """
    integral = sp.Integral(u.subs(y, _y_prime), (_y_prime, 0, y))
    done = integral.transform(_y_prime, (H * (1 - t), t)).doit()
    return -u * sp.diff(H, Z) - N2 * sp.diff(done, Z)


def mu_w_in_depth_coordinate(mu_w: sp.Expr) -> sp.Expr:
    """Rewrite an expression in (y, Z) in the depth coordinate s = 1 − y/H (y = H (1 − s))."""
    return sp.expand(sp.powsimp(sp.powdenest(mu_w.subs(y, H * (1 - s)), force=True)))


def power_law_velocity() -> sp.Expr:
    """u = U(Z) (1 − s^α), s = 1 − y/H (paper Eq. 18), in (y, Z)."""
    return U * (1 - (1 - y / H) ** alpha)


def profile_velocity() -> sp.Expr:
    """u = U(Z) f(s), s = 1 − y/H, for an undetermined shape f (beyond the paper), in (y, Z)."""
    return U * f(1 - y / H)


@cache
def power_law_mu_w() -> sp.Expr:
    """μ w(s) for the power-law profile (paper Eq. 19), in the plain symbols H, U, H_z, U_z."""
    return sp.expand(to_plain(mu_w_in_depth_coordinate(mu_w_eq15(power_law_velocity()))))


@cache
def profile_mu_w() -> sp.Expr:
    """μ w(s) for u = U f(s); contains f(s) and ∫_1^s f(t) dt (plain symbols)."""
    return sp.expand(to_plain(mu_w_in_depth_coordinate(mu_w_eq15(profile_velocity()))))


def net_cross_flow(mu_w_of_s: sp.Expr) -> sp.Expr:
    """μ ∫₀^H w dy = H ∫₀¹ μ w ds (dy = −H ds, y: 0 → H is s: 1 → 0) (paper Eq. 17).

    By linearity: the expanded integrand is Σ c_i g_i(s) with c_i free of s, and each distinct
    g_i is integrated once (SymPy is much faster on these than on the sum).
    """
    parts: dict[sp.Expr, list[sp.Expr]] = {}
    for term in sp.Add.make_args(sp.expand(mu_w_of_s)):
        coefficient, part = term.as_independent(s, as_Add=False)
        parts.setdefault(part, []).append(coefficient)
    return H_s * sp.Add(*(sp.Add(*coefficients) * sp.integrate(part, (s, 0, 1))
                          for part, coefficients in parts.items()))


@cache
def power_law_net_cross_flow() -> sp.Expr:
    """μ ∫₀^H w dy for the power-law profile (the integral that Eq. 17 sets to zero)."""
    return sp.factor(net_cross_flow(power_law_mu_w()))


def _profile_moment_rules() -> dict[sp.Expr, sp.Expr]:
    """K(0) and K′(0) in terms of F0 = ∫₀¹ f ds and M1 = ∫₀¹ s f ds, with f = K″ (by SymPy)."""
    second = sp.Lambda(t, sp.Derivative(_K(t), (t, 2)))
    f0 = _evaluate_subs(sp.integrate(second(s), (s, 0, 1)))
    m1 = _evaluate_subs(sp.integrate(s * second(s), (s, 0, 1)))
    solution = sp.solve([sp.Eq(F0, f0), sp.Eq(M1, m1)], [_K(0), _K1(0)], dict=True)
    (rules,) = solution
    return rules


def _evaluate_subs(expr: sp.Expr) -> sp.Expr:
    """Replace Subs(K′(v), v, a) (SymPy's form of K′ at a point) by the function K_1(a)."""
    return expr.replace(
        lambda e: isinstance(e, sp.Subs) and e.expr.func == sp.Derivative,
        lambda e: _K1(e.point[0]),
    )


@cache
def profile_net_cross_flow() -> sp.Expr:
    """μ ∫₀^H w dy for u = U f(s), in terms of F0 and M1 (beyond the paper).

    The shape is written f = K″ for an undetermined K, so that SymPy integrates the inner
    integral ∫_1^s f dt and the moments by the fundamental theorem and by parts; K(0) and K′(0)
    are then eliminated in favour of F0 and M1. K(1) and K′(1) must drop out: if they did not,
    the result would depend on more than the two moments, and a ValueError is raised.
    """
    second = sp.Lambda(t, sp.Derivative(_K(t), (t, 2)))
    mu_w = profile_mu_w().replace(f, second).doit()
    net = _evaluate_subs(net_cross_flow(mu_w))
    net = sp.expand(net.subs(_profile_moment_rules()))
    if net.has(_K) or net.has(_K1):
        raise ValueError(f"net cross-flow depends on more than F0 and M1: {net}")
    return net


def height_exponent_from_constraint(net: sp.Expr) -> sp.Expr:
    """Solve net = 0 (linear in H_z) and return λ = (H_z/H)/(U_z/U) (paper Eq. 20).

    net = a H_z + b with a, b free of H_z (checked: ∂²net/∂H_z² = 0), so H_z = −b/a.
    """
    net = sp.expand(net)
    if sp.diff(net, H_z, 2) != 0:
        raise ValueError(f"net cross-flow is not linear in H_z: {net}")
    h_z = -net.subs(H_z, 0) / sp.diff(net, H_z)
    return sp.factor(sp.cancel(h_z * U_s / (H_s * U_z)))


@cache
def power_law_height_exponent() -> sp.Expr:
    """λ(N2, α) for the power-law profile, derived (paper Eq. 20)."""
    return height_exponent_from_constraint(power_law_net_cross_flow())


@cache
def profile_height_exponent() -> sp.Expr:
    """λ[f](N2, m), m = M1/F0, for any profile shape (beyond the paper)."""
    lam_f = height_exponent_from_constraint(profile_net_cross_flow())
    lam_m = sp.factor(sp.cancel(lam_f.subs(M1, m * F0)))
    if lam_m.has(F0):
        raise ValueError(f"λ[f] depends on F0 as well as on m: {lam_m}")
    return lam_m


@cache
def profile_moments_of_power_law() -> tuple[sp.Expr, sp.Expr]:
    """(F0, m) of f = 1 − s^α, integrated by SymPy."""
    shape = 1 - s**alpha
    f0 = sp.integrate(shape, (s, 0, 1))
    m1 = sp.integrate(s * shape, (s, 0, 1))
    return sp.simplify(f0), sp.factor(sp.simplify(m1 / f0))


@cache
def power_law_surface_mu_w() -> sp.Expr:
    """μ w|_{s=0} for the power-law profile (paper Eq. 22, first line), plain symbols."""
    return sp.collect(sp.expand(power_law_mu_w().subs(s, 0)), [H_z, U_z])


@cache
def profile_surface_mu_w() -> sp.Expr:
    """μ w|_{s=0} for u = U f(s), in terms of F0, using f(0) = 1 (beyond the paper)."""
    surface = profile_mu_w().subs(s, 0).subs(f(0), 1)
    surface = surface.replace(lambda e: isinstance(e, sp.Integral),
                              lambda e: -F0 if _is_f0_reversed(e) else e)
    if surface.has(sp.Integral) or surface.has(f):
        raise ValueError(f"surface velocity not reduced to F0: {surface}")
    return sp.collect(sp.expand(surface), [H_z, U_z])


def _is_f0_reversed(integral: sp.Integral) -> bool:
    """True for ∫_1^0 f(t) dt (= −F0)."""
    (limits,) = integral.limits
    return integral.function == f(limits[0]) and tuple(limits[1:]) == (1, 0)


def surface_mu_w_eliminated(surface: sp.Expr, exponent: sp.Expr) -> sp.Expr:
    """μ w|_{s=0} with H_z eliminated by H_z = λ H U_z / U (paper Eq. 22, second line)."""
    return sp.factor(sp.cancel(surface.subs(H_z, exponent * H_s * U_z / U_s)))


@cache
def height_exponent_bound() -> sp.Expr:
    """sup over N2 < 0 of λ[f](N2, m): the limit N2 → −∞ (λ[f] is monotone in N2 there).

    Monotonicity is checked by :mod:`camber.symbolic.verification` (the sign of ∂λ/∂N2).
    """
    return sp.factor(sp.limit(profile_height_exponent(), N2, -sp.oo))


@cache
def inverse_height_exponent(exponent_key: str) -> sp.Expr:
    """N2 as a function of λ: ``"power_law"`` → N2(λ, α), ``"profile"`` → N2(λ, m)."""
    exponent = {"power_law": power_law_height_exponent,
                "profile": profile_height_exponent}[exponent_key]()
    (n2,) = sp.solve(sp.Eq(lam, exponent), N2)
    return sp.factor(n2)


@cache
def drift_reversal_exponent() -> sp.Expr:
    """α at which the surface drift changes sign as N2 → 0 (power law).

    μ w|_{s=0} (Eq. 22 with Eq. 20) = N2 H U_z c(α) + O(N2²); the positive root of c(α) = 0.
    """
    eliminated = surface_mu_w_eliminated(power_law_surface_mu_w(), power_law_height_exponent())
    leading = sp.diff(eliminated, N2).subs(N2, 0)
    roots = [r for r in sp.solve(sp.numer(sp.together(leading)), alpha) if r.is_positive]
    (root,) = roots
    return sp.nsimplify(root)


@cache
def concrete_profile_mu_w(shape: sp.Lambda) -> sp.Expr:
    """μ w(s) for u = U shape(s) with a given shape (a Lambda of one variable), plain symbols."""
    return sp.expand(to_plain(mu_w_in_depth_coordinate(mu_w_eq15(U * shape(1 - y / H)))))


def concrete_profile_height_exponent(shape: sp.Lambda) -> sp.Expr:
    """λ for a given shape by direct integration of Eq. 15 and Eq. 17 (no moments used)."""
    return height_exponent_from_constraint(net_cross_flow(concrete_profile_mu_w(shape)))


def concrete_profile_surface_mu_w(shape: sp.Lambda) -> sp.Expr:
    """μ w|_{s=0} for a given shape by direct evaluation of Eq. 15 at the surface."""
    return sp.collect(sp.expand(sp.simplify(concrete_profile_mu_w(shape).subs(s, 0))),
                      [H_z, U_z])


@cache
def closed_forms() -> dict[str, dict[str, sp.Expr]]:
    """F0, m, λ, sup λ, N2(λ) and μ w|_{s=0} (with and without Eq. 20) for three profiles.

    ``"power law"`` f = 1 − s^α, ``"Bagnold"`` f = 1 − s^{3/2}, ``"exponential"``
    f = (e^{−ks} − e^{−k})/(1 − e^{−k}) (k > 0; k → 0 is the linear profile). All by substituting
    the SymPy-integrated moments into the general results λ[f], sup λ[f], N2(λ, m), μ w|_{s=0}.
    """
    k = sp.Symbol("k", positive=True)
    shapes = {"power law": 1 - s**alpha, "Bagnold": 1 - s ** sp.Rational(3, 2),
              "exponential": (sp.exp(-k * s) - sp.exp(-k)) / (1 - sp.exp(-k))}
    forms = {}
    for name, shape in shapes.items():
        f0 = sp.simplify(sp.integrate(shape, (s, 0, 1)))
        m_value = sp.simplify(sp.integrate(s * shape, (s, 0, 1)) / f0)
        exponent = sp.factor(sp.simplify(profile_height_exponent().subs(m, m_value)))
        surface = profile_surface_mu_w().subs(F0, f0)
        forms[name] = {
            "F0": f0,
            "m": m_value,
            "lambda": exponent,
            "sup lambda (N2 -> -oo)": sp.factor(sp.simplify(height_exponent_bound()
                                                            .subs(m, m_value))),
            "N2(lambda)": sp.factor(sp.simplify(inverse_height_exponent("profile")
                                                .subs(m, m_value))),
            "mu w at s=0": sp.collect(sp.expand(surface), [H_z, U_z]),
            "mu w at s=0 with H_z = lambda H U_z/U": sp.factor(sp.simplify(
                surface_mu_w_eliminated(surface, exponent))),
        }
    return forms
