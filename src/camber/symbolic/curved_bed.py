"""The thin-layer cross flow over a curved bed: Eq. 12–22 with a bed y = B(Z) (beyond the paper).

The paper's channel has a flat bed y = 0 and a free surface y = H(Z). Here the bed is
y = B(Z) and the free surface y = S(Z), the local depth H = S − B. The ingredients are the same
as in :mod:`camber.symbolic.momentum` (σ from Eq. 1 through the ε-expansion, the O(ε) z-balance)
and the derivation follows the same steps; only the limits move:

1. the leading-order pressure from the bed-normal balance with p(S) = 0 (Eq. 10 with H → S),
   p = g_y (S − y)/(1 − N2) (g_y = ρ g cos θ per unit density, as in momentum.py);
2. the O(ε) z-balance ∂_y σ_yz⁽¹⁾ + ∂_Z σ_zz⁽⁰⁾ = 0 (Eq. 12) integrated down from the free
   surface, where the traction vanishes (σ_yz⁽¹⁾ = S_Z σ_zz⁽⁰⁾ = 0 at y = S): σ_yz⁽¹⁾ = −p S_Z,
   solved for w_y (Eq. 14 with C = 0):  μ w_y = −S_Z u_y − N2 u_Z;
3. integrated from the no-slip bed, w(B) = u(B) = 0 (Eq. 15 generalised),
       μ w = −S_Z u − N2 ∂_Z ∫_B^y u dy′        (∂_Z at fixed y, Leibniz with u(B) = 0);
4. zero net cross-flow ∫_B^S w dy = 0 (Eq. 17), for ANY u(y, Z) (no profile shape assumed),
       (1 − N2) S_Z q = −N2 ∂_Z M,    q = ∫_B^S u dy,   M = ∫_B^S (S − y) u dy;
   with u = U(Z) f(s, Z), s = (S − y)/H: q = H U F0, M = H² U M1 (F0, M1 may vary with Z);
5. the surface cross velocity μ w|_{y=S} = −(1 − N2) U S_Z − N2 ∂_Z q (Eq. 22 generalised).

For B = 0, S = H and a fixed shape, step 4 is H_z/H = λ[f] U_z/U with λ[f] = −N2 m/(1 − N2(1 − 2m))
(Eq. 20 for the power law) and step 5 is Eq. 22: :func:`flat_bed_height_exponent`,
:func:`flat_bed_surface_mu_w`, compared in the tests with :mod:`camber.symbolic.cross_flow`.

The part-2 section solver (:mod:`camber.section.secondary`) linearises about the flat surface
y = D of the down-slope solution instead: base pressure p0 with p0(D) = 0, an isotropic pressure
correction π, surface deflection δh = π(D)/g_y, no N2·π term (π is isotropic: it does not
enter the anisotropic stress N2 p n nᵀ). :func:`flat_surface_cross_shear` and
:func:`flat_surface_net_cross_flow` derive that model the same way; its constraint is step 4
with S_Z → δh_Z and S → D inside q and M, i.e. exactly the same formula evaluated on the
undeflected base state. So the thin-layer prediction built from a part-1 solution is the
consistent shallow limit of the *linearised* part-2 model at every N2 (the constraints agree
exactly, not only to first order in N2). It is not a statement about the nonlinear problem:
the linearised model drops the N2·π coupling and the deflection of the domain, which changes
S_Z by O(N2²), a relative error O(|N2|) (measured in docs/numerics/section_secondary.md §3),
and a comparison with this prediction cannot see it. The interior profile of the linearised
model, μ w = −(1 − N2) δh_Z u − N2 ∂_Z ∫_B^y u dy′, differs from step 3 by N2 S_Z u, also
O(N2²).

Identities for "any u" are proved with u = P″(y) Q(Z), P and Q undetermined functions: every
statement is linear in u and involves finitely many derivatives of u at the points B, S and y,
and sums of such products realise any finite set of those values. Each function is cached.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from camber.symbolic import momentum as mo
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
    eps,
    f,
    g_y,
    mu,
    p,
    s,
    to_plain,
    u,
    w,
    y,
)

__all__ = [
    "S", "B", "D", "depth", "delta_h",
    "leading_pressure_curved",
    "cross_shear_curved",
    "mu_w_curved",
    "generic_velocity",
    "net_cross_flow_curved",
    "net_cross_flow_template",
    "surface_mu_w_template",
    "net_cross_flow_claim",
    "check_mu_w_operator",
    "surface_mu_w_curved",
    "surface_mu_w_claim",
    "profile_integrals",
    "surface_slope",
    "surface_slope_from_moments",
    "flat_bed_height_exponent",
    "flat_bed_surface_mu_w",
    "flat_surface_cross_shear",
    "flat_surface_net_cross_flow",
    "lambdified",
]

S = sp.Function("S", real=True)(Z)  # free-surface elevation
B = sp.Function("B", real=True)(Z)  # bed elevation
D = sp.Symbol("D", positive=True)  # flat surface of the part-2 base state
delta_h = sp.Function("delta_h", real=True)(Z)  # surface deflection δh = S − D (part 2)
depth = S - B  # local depth H(Z)

_y_prime = sp.Symbol("y_prime", real=True)
_P, _Q = sp.Function("P"), sp.Function("Q")

# plain symbols for the lambdified results
q_s, q_z, M_z = sp.symbols("q q_z M_z", real=True)
S_z, M1_z = sp.symbols("S_z M1_z", real=True)  # H_s, U_s, H_z, U_z: camber.symbolic.symbols


def _cross_shear(pressure: sp.Expr, surface: sp.Expr, isotropic: sp.Expr = sp.S.Zero,
                 tilt: sp.Expr | None = None) -> sp.Expr:
    """μ w_y from the O(ε) z-balance integrated down from a traction-free surface y = ``surface``.

    σ from :func:`camber.symbolic.momentum.stress` with p = ``pressure``, plus an extra isotropic
    stress −``isotropic`` 1 (a function of Z, O(1)). The traction on the surface, whose slope is
    ∂_Z ``tilt`` (``surface`` itself by default), is σ_yz⁽¹⁾ − tilt_Z σ_zz⁽⁰⁾,base = 0; the
    integration constant vanishes because σ_zz⁽⁰⁾,base = 0 there (checked). Raises ValueError if
    the z-balance is not ∂_y σ_yz⁽¹⁾ + ∂_Z σ_zz⁽⁰⁾ (checked against
    momentum.momentum_residual) or if the surface term does not vanish.
    """
    sigma = mo.stress()
    s_yz1 = sp.expand(sigma[1, 2]).coeff(eps, 1).subs(p, pressure)
    base_zz0 = sigma[2, 2].subs(eps, 0).subs(p, pressure)
    s_zz0 = base_zz0 - isotropic
    residual = sp.expand(mo.momentum_residual(2).subs(p, pressure).doit()).coeff(eps, 1)
    if sp.simplify(sp.diff(s_yz1, y) + sp.diff(base_zz0, Z) - residual) != 0:
        raise ValueError("the O(ε) z-balance is not ∂_y σ_yz⁽¹⁾ + ∂_Z σ_zz⁽⁰⁾")
    tilt = surface if tilt is None else tilt
    surface_term = sp.simplify(sp.diff(tilt, Z) * base_zz0.subs(y, surface))
    if surface_term != 0:
        raise ValueError(f"σ_yz⁽¹⁾ ≠ 0 on the surface: {surface_term}")
    integrated = s_yz1 + sp.integrate(sp.diff(s_zz0, Z).subs(y, _y_prime), (_y_prime, surface, y))
    (w_y,) = sp.solve(sp.Eq(integrated, 0), w.diff(y))
    return sp.expand(mu * w_y)


@cache
def leading_pressure_curved() -> sp.Expr:
    """p at O(1) with p(S) = 0: the flat-bed result of momentum.leading_pressure with H → S (the
    bed-normal balance is local in Z and only the surface condition enters)."""
    return mo.leading_pressure().subs(H, S)


@cache
def cross_shear_curved() -> sp.Expr:
    """μ w_y = −S_Z u_y − N2 u_Z (derived; Eq. 14 with the surface at S)."""
    return _cross_shear(leading_pressure_curved(), S)


def mu_w_curved(velocity: sp.Expr) -> sp.Expr:
    """μ w = −S_Z u − N2 ∂_Z ∫_B^y u dy′ for a velocity in (y, Z) with u(B) = 0 (Eq. 15 with the
    bed at B; checked against :func:`cross_shear_curved` in :func:`check_mu_w_operator`)."""
    integral = sp.Integral(velocity.subs(y, _y_prime), (_y_prime, B, y))
    return -sp.diff(S, Z) * velocity - N2 * sp.diff(integral, Z)


def generic_velocity(no_slip: bool = True) -> sp.Expr:
    """u = P″(y) Q(Z) (minus its bed value if ``no_slip``): the test field of "any u"."""
    field = sp.diff(_P(y), y, 2) * _Q(Z)
    return field - field.subs(y, B) if no_slip else field


@cache
def check_mu_w_operator() -> tuple[sp.Expr, sp.Expr]:
    """(∂_y μw − μ w_y, μw at the bed) for u = :func:`generic_velocity`: both must be 0."""
    velocity = generic_velocity()
    mw = mu_w_curved(velocity).doit()
    w_y = cross_shear_curved().subs({u.diff(y): sp.diff(velocity, y),
                                     u.diff(Z): sp.diff(velocity, Z)}).doit()
    return sp.simplify(sp.diff(mw, y) - w_y), sp.simplify(mw.subs(y, B))


def _flux_and_moment(velocity: sp.Expr, surface: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    q = sp.integrate(velocity, (y, B, surface))
    moment = sp.integrate(sp.expand((surface - y) * velocity), (y, B, surface))
    return q, moment


@cache
def net_cross_flow_curved() -> sp.Expr:
    """μ ∫_B^S w dy for the generic u (Eq. 17 with the bed at B), integrated by SymPy."""
    return sp.integrate(sp.expand(mu_w_curved(generic_velocity(no_slip=False)).doit()), (y, B, S))


def net_cross_flow_template(n2, slope, flux, moment_slope):
    """The claimed form of μ ∫_B^S w dy: −(1 − N2) S_Z q − N2 M_Z (the statement that
    :func:`net_cross_flow_claim` proves for any u; written once, here)."""
    return -(1 - n2) * slope * flux - n2 * moment_slope


def surface_mu_w_template(n2, surface_velocity, slope, flux_slope):
    """The claimed form of μ w|_{y=S}: −(1 − N2) U S_Z − N2 q_Z (proved by
    :func:`surface_mu_w_claim` for any u; written once, here)."""
    return -(1 - n2) * surface_velocity * slope - n2 * flux_slope


@cache
def net_cross_flow_claim() -> sp.Expr:
    """:func:`net_cross_flow_template` for the generic u; equals :func:`net_cross_flow_curved`."""
    q, moment = _flux_and_moment(generic_velocity(no_slip=False), S)
    return net_cross_flow_template(N2, sp.diff(S, Z), q, sp.diff(moment, Z))


@cache
def surface_mu_w_curved() -> sp.Expr:
    """μ w at y = S for the generic u."""
    return mu_w_curved(generic_velocity(no_slip=False)).doit().subs(y, S)


@cache
def surface_mu_w_claim() -> sp.Expr:
    """:func:`surface_mu_w_template` for the generic u (U = u(S)); equals surface_mu_w_curved."""
    velocity = generic_velocity(no_slip=False)
    q, _ = _flux_and_moment(velocity, S)
    return surface_mu_w_template(N2, velocity.subs(y, S), sp.diff(S, Z), sp.diff(q, Z))


@cache
def profile_integrals() -> tuple[sp.Expr, sp.Expr]:
    """(q, M) for u = U f((S − y)/H), H = S − B, by SymPy's change of variable y = S − H s:
    H U ∫₀¹ f ds and H² U ∫₀¹ s f ds."""
    velocity = U * f((S - y) / depth)
    out = []
    for weight in (1, S - y):
        integral = sp.Integral(weight * velocity, (y, B, S))
        out.append(sp.simplify(integral.transform(y, (S - depth * s, s))))
    return tuple(out)


@cache
def surface_slope() -> sp.Expr:
    """S_Z solving net cross-flow = 0 (:func:`net_cross_flow_template`), in the plain symbols
    q, M_z: −N2 M_z/((1 − N2) q)."""
    (solution,) = sp.solve(sp.Eq(net_cross_flow_template(N2, S_z, q_s, M_z), 0), S_z)
    return sp.factor(solution)


@cache
def surface_slope_from_moments() -> sp.Expr:
    """S_Z = −N2 ∂_Z(H² U M1)/((1 − N2) H U F0), expanded in H_z, U_z, M1_z (F0 cancels from
    the ratio only through m = M1/F0 when M1_z = 0)."""
    hh, uu, mm = (sp.Function(n)(Z) for n in ("Hf", "Uf", "M1f"))
    moment = hh**2 * uu * mm
    flux = hh * uu * F0
    slope = surface_slope().subs({q_s: flux, M_z: sp.diff(moment, Z)})
    slope = slope.subs({sp.Derivative(hh, Z): H_z, sp.Derivative(uu, Z): U_z,
                        sp.Derivative(mm, Z): M1_z}).subs({hh: H_s, uu: U_s, mm: M1})
    return sp.collect(sp.expand(sp.cancel(slope)), [H_z, U_z, M1_z], sp.factor)


@cache
def flat_bed_height_exponent() -> sp.Expr:
    """λ = (H_z/H)/(U_z/U) from the curved-bed constraint with B = 0 (S = H) and a fixed shape
    (M1_z = 0), in terms of m = M1/F0: must equal cross_flow.profile_height_exponent()."""
    from camber.symbolic.cross_flow import height_exponent_from_constraint
    from camber.symbolic.symbols import m

    # S_Z = H_z (S = H) is the constraint H_z − S_Z(H_z, U_z) = 0, linear in H_z
    exponent = height_exponent_from_constraint(surface_slope_from_moments().subs(M1_z, 0) - H_z)
    return sp.factor(sp.cancel(exponent.subs(M1, m * F0)))


@cache
def flat_bed_surface_mu_w() -> sp.Expr:
    """μ w|_{s=0} from the curved-bed result with B = 0, S = H, q = H U F0 (fixed F0), in the
    plain symbols H, U, H_z, U_z of camber.symbolic.symbols: must equal
    cross_flow.profile_surface_mu_w() (Eq. 22, general f)."""
    result = surface_mu_w_template(N2, U, sp.diff(H, Z), sp.diff(H * U * F0, Z))
    return sp.collect(sp.expand(to_plain(result)), [H_z, U_z])


@cache
def flat_surface_cross_shear() -> sp.Expr:
    """μ w_y of the part-2 model: p = p0 with p0(D) = 0 (flat surface), plus −π 1 with
    π = g_y δh(Z) (uniform in y at O(1) and −σ_yy^tot(D) = g_y δh). Derived:
    μ w_y = −(1 − N2) δh_Z u_y − N2 u_Z."""
    base = mo.leading_pressure().subs(H, D)
    return _cross_shear(base, D, isotropic=g_y * delta_h, tilt=delta_h)


@cache
def flat_surface_net_cross_flow() -> tuple[sp.Expr, sp.Expr]:
    """(μ ∫_B^D w dy, claim) for the part-2 model and the generic u, claim =
    −(1 − N2) δh_Z q_D − N2 ∂_Z M_D with q_D, M_D over the flat-surface depth [B, D]."""
    velocity = generic_velocity()
    w_y = flat_surface_cross_shear().subs({u.diff(y): sp.diff(velocity, y),
                                           u.diff(Z): sp.diff(velocity, Z)}).doit()
    mw = sp.integrate(sp.expand(w_y.subs(y, _y_prime)), (_y_prime, B, y))
    net = sp.integrate(sp.expand(mw), (y, B, D))
    q, moment = _flux_and_moment(velocity, D)
    claim = net_cross_flow_template(N2, sp.diff(delta_h, Z), q, sp.diff(moment, Z))
    return net, claim


@cache
def lambdified(name: str):
    """numpy functions: ``"surface_slope"`` (n2, q, M_z) → S_z (dimensionless) and
    ``"surface_mu_w"`` (n2, U, S_z, q_z) → μ w|_S (m/s); ``"surface_slope_shape_part"``
    (n2, H, F0, M1_z) → the part of S_z due to the change of the profile shape along z,
    −N2 H ∂_z M1/((1 − N2) F0) (from :func:`surface_slope_from_moments`); ``"interior_mu_w"``
    (n2, δh_z, u, ∫_B^y u_z dy′) → μ w inside the part-2 model, −(1 − N2) δh_z u − N2 ∫ u_z dy′
    (from :func:`flat_surface_cross_shear`, integrated up from the bed where u = 0). Each
    statement is used only after it has been proved for any u (:func:`net_cross_flow_curved` =
    :func:`net_cross_flow_claim`, :func:`surface_mu_w_curved` = :func:`surface_mu_w_claim`, the
    form of μ w_y checked here); ValueError otherwise."""
    if name == "surface_slope":
        if sp.simplify((net_cross_flow_curved() - net_cross_flow_claim()).doit()) != 0:
            raise ValueError("net cross-flow does not reduce to the claimed form")
        return sp.lambdify((N2, q_s, M_z), surface_slope(), modules="numpy")
    if name == "surface_mu_w":
        if sp.simplify((surface_mu_w_curved() - surface_mu_w_claim()).doit()) != 0:
            raise ValueError("surface cross velocity does not reduce to the claimed form")
        return sp.lambdify((N2, U_s, S_z, q_z), surface_mu_w_template(N2, U_s, S_z, q_z),
                           modules="numpy")
    if name == "interior_mu_w":
        # μ w = ∫_B^y μ w_y dy′ with u(B) = 0, for μ w_y = a u_y + b u_Z of the part-2 model
        shear = flat_surface_cross_shear()
        a, b = shear.coeff(u.diff(y)), shear.coeff(u.diff(Z))
        if (sp.simplify(shear - a * u.diff(y) - b * u.diff(Z)) != 0
                or a.has(y) or b.has(y)):
            raise ValueError("μ w_y of the part-2 model is not a u_y + b u_Z with a, b free of y")
        u_v, uz_integral = sp.symbols("u uz_integral", real=True)
        return sp.lambdify((N2, S_z, u_v, uz_integral),
                           (a * u_v + b * uz_integral).subs(sp.diff(delta_h, Z), S_z),
                           modules="numpy")
    if name == "surface_slope_shape_part":
        part = sp.expand(sp.diff(surface_slope_from_moments(), M1_z) * M1_z)
        return sp.lambdify((N2, H_s, F0, M1_z), part, modules="numpy")
    raise KeyError(name)
