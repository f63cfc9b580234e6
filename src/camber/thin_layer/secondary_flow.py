"""The secondary flow of the thin-layer theory on an (s, z) grid: u, w, v, ψ and the eddies.

Given the surface velocity U(z), a profile shape f(s), N2 and the friction μ, camber computes
(paper Eq. 15–22, docs/theory/model.md, "The thin-layer theory"; derivation of the discrete forms in
docs/thin_layer.md):

* H(z) = H0 (U/U0)^λ (Eq. 21) with λ = λ[f](N2) (Eq. 20), or a given H(z);
* u = U(z) f(s), the down-slope velocity;
* w from Eq. 15, μ w = −u H_z − N2 ∂_z ∫₀^y u dy′: closed form Eq. 19 for the power law
  (``method="closed_form"``), or for any profile (``method="quadrature"``) the same equation
  written in s, μ w = −U H_z f (1 − N2 (1 − s)) − N2 (UH)_z G(s), G(s) = ∫_s^1 f ds′, with G by
  the cumulative trapezoidal rule on the s-grid (both expressions are lambdified from the SymPy
  derivation in :mod:`camber.symbolic`);
* ψ = ∫₀^y w dy′ = H ∫_s^1 w ds′ (closed form for the power law, integrated by SymPy; the
  trapezoidal rule otherwise), so w = ∂ψ/∂y and v = −∂ψ/∂z;
* v = −∂ψ/∂z|_y = −∂_z ψ|_s + (1 − s) H_z w (second-order differences in z), which satisfies
  continuity and the kinematic surface condition; the direct integral of continuity,
  v = −H ∫_s^1 [∂_z w|_s + (1 − s′)(H_z/H) ∂_s w] ds′, is the cross-check
  (:meth:`SecondaryFlowResult.bed_normal_velocity_from_continuity`);
* the surface cross velocity, μ w|_{s=0} = −(1 − N2) U H_z − N2 F0 (UH)_z (Eq. 22);
* the net cross flux ∫₀^H w dy (zero by Eq. 17 when H follows Eq. 21), and the eddies.

μ defaults to its leading-order value (1 − N2) tan θ. All velocities are physical (m/s); the
shallowness ε of the paper's expansion does not appear. Grid: n_s nodes uniform in s ∈ [0, 1],
n_z nodes uniform across the domain of U(z). Declared order of the grid quantities: 2 --
in Δz for v (and the eddy centres and circulation); in Δs for w and ψ of the quadrature method
(the closed form is exact in s). For shapes with f ≈ 1 − s^α near the surface and α < 1 the
Δs-order of the trapezoidal rule drops to 1 + α.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from typing import Any, ClassVar

import numpy as np
from scipy import integrate, optimize

from camber import __version__
from camber.errors import InputError
from camber.rheology.coefficients import check_second_normal_stress_difference
from camber.symbolic import lambdified
from camber.thin_layer.cross_slope import CrossSlopeFunction
from camber.thin_layer.eddies import Eddy, find_eddies
from camber.thin_layer.exponents import height_exponent_for_profile
from camber.thin_layer.profiles import ProfileShape, as_profile
from camber.thin_layer.surface_height import surface_height

__all__ = ["Grid", "SecondaryFlow", "SecondaryFlowResult", "integral_to_bed", "centre_of_flow"]

@dataclass(frozen=True)
class Grid:
    """The (s, z) grid: ``n_s`` nodes uniform in s ∈ [0, 1], ``n_z`` uniform across the slope.

    Examples
    --------
    >>> Grid(n_s=5, n_z=5).depth_nodes()
    array([0.  , 0.25, 0.5 , 0.75, 1.  ])
    """

    n_s: int = 65
    n_z: int = 201

    #: Observed-order target of the convergence tests (trapezoid, second-order differences).
    declared_order: ClassVar[float] = 2.0

    def __post_init__(self):
        for name in ("n_s", "n_z"):
            value = getattr(self, name)
            if not (isinstance(value, (int, np.integer)) and value >= 5):
                raise InputError(name, value, "an integer >= 5")

    def depth_nodes(self) -> np.ndarray:
        return np.linspace(0.0, 1.0, self.n_s)

    def cross_slope_nodes(self, domain: tuple[float, float]) -> np.ndarray:
        return np.linspace(domain[0], domain[1], self.n_z)


def integral_to_bed(values: np.ndarray, s: np.ndarray) -> np.ndarray:
    """∫_s^1 values ds′ at every node s (axis 0), by the cumulative trapezoidal rule.

    Examples
    --------
    >>> s = np.linspace(0, 1, 5)
    >>> integral_to_bed(np.ones(5), s)
    array([1.  , 0.75, 0.5 , 0.25, 0.  ])
    """
    reversed_integral = integrate.cumulative_trapezoid(values[::-1], s[::-1], axis=0, initial=0)
    return 0.0 - reversed_integral[::-1]


@cache
def _general_profile_mu_w():
    """μ w(s) for u = U f(s), lambdified from :func:`camber.symbolic.cross_flow.profile_mu_w`.

    Arguments (s, N2, f(s), ∫_1^s f dt, U, U_z, H, H_z); the integral is −G(s).
    """
    import sympy as sp

    from camber.symbolic import cross_flow
    from camber.symbolic.symbols import N2, H_s, H_z, U_s, U_z, f, s

    expression = cross_flow.profile_mu_w()
    integrals = list(expression.atoms(sp.Integral))
    if len(integrals) != 1:  # pragma: no cover - guards a change of the symbolic layer
        raise RuntimeError(f"expected one integral of f in mu w, got {integrals}")
    f_value, integral = sp.symbols("f_value integral_1_to_s", real=True)
    expression = expression.subs(integrals[0], integral).subs(f(s), f_value)
    if expression.atoms(sp.Function):  # pragma: no cover
        raise RuntimeError(f"unexpected functions left in mu w: {expression}")
    return sp.lambdify((s, N2, f_value, integral, U_s, U_z, H_s, H_z), expression, "numpy")


@cache
def _power_law_mu_w_integral_to_bed():
    """∫_s^1 μ w ds′ for the power law, integrated by SymPy from Eq. 19 and lambdified.

    Arguments (s, N2, α, U, U_z, H, H_z); ψ = H × this / μ, exact (no grid quadrature).
    """
    import sympy as sp

    from camber.symbolic import cross_flow
    from camber.symbolic.symbols import N2, H_s, H_z, U_s, U_z, alpha, s

    dummy = sp.Symbol("sigma", positive=True)
    integral = sp.integrate(cross_flow.power_law_mu_w().subs(s, dummy), (dummy, s, 1))
    if integral.atoms(sp.Integral, sp.Piecewise):  # pragma: no cover - guards SymPy changes
        raise RuntimeError(f"SymPy did not integrate Eq. 19 in closed form: {integral}")
    return sp.lambdify((s, N2, alpha, U_s, U_z, H_s, H_z), integral, "numpy")


def bed_normal_velocity_from_stream_function(s: np.ndarray, z: np.ndarray, H_z: np.ndarray,
                                             w: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """v = −∂ψ/∂z|_y = −∂_z ψ|_s + (1 − s) H_z w (since ∂ψ/∂s = −H w), z-differences of order 2."""
    dpsi_dz = np.gradient(psi, z, axis=1, edge_order=2)
    return -dpsi_dz + (1.0 - s[:, None]) * H_z * w


def centre_of_flow(curve: CrossSlopeFunction, nodes: np.ndarray) -> float:
    """Where U is largest: the best node, refined by a bounded 1-D maximisation."""
    values, _ = curve.evaluate(nodes)
    k = int(np.argmax(values))
    if k in (0, nodes.size - 1):
        return float(nodes[k])
    best = optimize.minimize_scalar(lambda zz: -float(curve.evaluate(np.array([zz]))[0][0]),
                                    bounds=(nodes[k - 1], nodes[k + 1]), method="bounded",
                                    options={"xatol": 1e-12 * (nodes[-1] - nodes[0])})
    return float(best.x) if -best.fun >= values[k] else float(nodes[k])


@dataclass(frozen=True)
class SecondaryFlow:
    """The thin-layer secondary flow driven by a cross-slope surface-velocity profile U(z).

    Parameters
    ----------
    surface_velocity
        U(z) (m/s) with its slope: :class:`~camber.thin_layer.cross_slope.AnalyticFunction`
        (differentiated exactly) or :class:`~camber.thin_layer.cross_slope.SmoothedSamples`
        (smoothing spline). U > 0 on the whole domain.
    profile
        The shape f(s): :class:`PowerLaw`, :class:`Bagnold`, :class:`Tabulated`,
        :class:`Shape`, a callable or samples ``(s, f)``.
    n2
        N2 = (σyy − σzz)/p (dimensionless), N2 < 1 (positive leading-order pressure
        p = ρ g cos θ (H − y)/(1 − N2)).
    centreline_height
        H0 (m): H = H0 at ``z_reference`` and H = H0 (U/U0)^λ elsewhere (Eq. 21).
    height
        Alternatively, H(z) itself (m) as a cross-slope function. Then H does not in general
        satisfy Eq. 17, and the net cross flux reports by how much.
    slope
        Slope angle θ (rad), for the default μ = (1 − N2) tan θ.
    friction
        μ, overriding the default.
    z_reference
        Where H = H0 and U = U0 (m); default the centre of the flow (largest U).
    method
        ``"closed_form"`` (Eq. 19; power laws only), ``"quadrature"`` (Eq. 15, any profile) or
        ``"auto"`` (closed form when the profile is a power law).

    Examples
    --------
    >>> import sympy as sp
    >>> from camber.thin_layer.cross_slope import AnalyticFunction
    >>> from camber.thin_layer.profiles import PowerLaw
    >>> z = sp.Symbol("z", real=True)
    >>> U = AnalyticFunction.from_sympy(0.12 * sp.exp(-(z / 0.04) ** 2), z, (-0.06, 0.06))
    >>> flow = SecondaryFlow(U, PowerLaw(1.0), n2=-0.1, centreline_height=8e-3,
    ...                      slope=np.radians(32))
    >>> result = flow.solve(Grid(n_s=33, n_z=61))
    >>> round(result.height_exponent, 4), len(result.eddies)
    (0.0323, 2)
    """

    surface_velocity: CrossSlopeFunction
    profile: Any
    n2: float
    centreline_height: float | None = None
    height: CrossSlopeFunction | None = None
    slope: float | None = None
    friction: float | None = None
    z_reference: float | None = None
    method: str = "auto"

    def __post_init__(self):
        object.__setattr__(self, "profile", as_profile(self.profile))
        if np.isfinite(self.n2):
            height_exponent_for_profile(self.n2, self.profile)  # N2 below the pole of λ
        check_second_normal_stress_difference(self.n2, "n2")  # finite, N2 < 1
        if (self.centreline_height is None) == (self.height is None):
            raise InputError("centreline_height, height", (self.centreline_height, self.height),
                             "exactly one of them (H0 for Eq. 21, or H(z))")
        if self.centreline_height is not None and not (
                np.isfinite(self.centreline_height) and self.centreline_height > 0):
            raise InputError("centreline_height", self.centreline_height, "H0 > 0 (m)")
        if self.friction is None:
            if self.slope is None:
                raise InputError("slope", None, "a slope angle (rad) for mu = (1 - N2) tan(theta)"
                                 ", or give friction")
            if not (np.isfinite(self.slope) and 0 < self.slope < np.pi / 2):
                raise InputError("slope", self.slope, "0 < theta < pi/2 (rad)")
        elif not (np.isfinite(self.friction) and self.friction > 0):
            raise InputError("friction", self.friction, "mu > 0")
        if self.method not in ("auto", "closed_form", "quadrature"):
            raise InputError("method", self.method, "'auto', 'closed_form' or 'quadrature'")
        if self.method == "closed_form" and self.profile.alpha is None:
            raise InputError("method", self.method,
                             "'quadrature' for a profile that is not a power law")

    @property
    def mu(self) -> float:
        """μ: the given friction, or the leading-order (1 − N2) tan θ."""
        if self.friction is not None:
            return float(self.friction)
        return (1.0 - self.n2) * float(np.tan(self.slope))

    @property
    def resolved_method(self) -> str:
        if self.method != "auto":
            return self.method
        return "closed_form" if self.profile.alpha is not None else "quadrature"

    def solve(self, grid: Grid | None = None) -> SecondaryFlowResult:
        """Evaluate every field on ``grid`` (default ``Grid()``)."""
        grid = grid or Grid()
        s = grid.depth_nodes()
        z = grid.cross_slope_nodes(self.surface_velocity.domain)
        U, U_z = self.surface_velocity.evaluate(z)
        bad = np.flatnonzero(~(U > 0))
        if bad.size:
            raise InputError("U", float(U[bad[0]]), "U > 0 across the whole domain (the "
                             "theory's H = H0 (U/U0)^lambda needs it)", f"z = {z[bad[0]]:.6g} m")
        lam = float(height_exponent_for_profile(self.n2, self.profile))
        z_ref = (centre_of_flow(self.surface_velocity, z) if self.z_reference is None
                 else float(self.z_reference))
        lo, hi = self.surface_velocity.domain
        if not lo <= z_ref <= hi:
            raise InputError("z_reference", z_ref, f"inside the domain [{lo:g}, {hi:g}] m")
        U0 = float(self.surface_velocity.evaluate(np.array([z_ref]))[0][0])
        if self.height is None:
            H0 = float(self.centreline_height)
            H = surface_height(z, U, lam, H0=H0, U0=U0)
            H_z = lam * H * U_z / U  # Eq. 20
        else:
            H, H_z = self.height.evaluate(z)
            if not np.all(H > 0):
                raise InputError("H", float(H[~(H > 0)][0]), "H > 0 across the domain")
            H0 = float(self.height.evaluate(np.array([z_ref]))[0][0])
        mu = self.mu
        f = self.profile.f(s)
        ss = s[:, None]
        method = self.resolved_method
        if method == "closed_form":
            args = (self.n2, self.profile.alpha, U, U_z, H, H_z)
            mu_w = lambdified.cross_velocity_power_law(ss, *args)
            w = mu_w / mu
            psi = H * _power_law_mu_w_integral_to_bed()(ss, *args) / mu
            quadrature = "closed form: integral of Eq. 19 over s (SymPy, exact)"
        else:
            integral_1_to_s = -integral_to_bed(f, s)
            mu_w = _general_profile_mu_w()(ss, self.n2, f[:, None], integral_1_to_s[:, None],
                                           U, U_z, H, H_z) + np.zeros((s.size, z.size))
            w = mu_w / mu
            psi = H * integral_to_bed(w, s)
            quadrature = "trapezoidal rule on the s-grid (order 2)"
        v = bed_normal_velocity_from_stream_function(s, z, H_z, w, psi)
        surface = lambdified.surface_cross_velocity(self.n2, self.profile.f0, U, U_z, H, H_z) / mu
        eddies = find_eddies(s, z, H, H_z, w, v, psi)
        return SecondaryFlowResult(
            flow=self, grid=grid, s=s, z=z, U=U, U_z=U_z, H=H, H_z=H_z,
            u=U * f[:, None], w=w, v=v, psi=psi, surface_cross_velocity=surface,
            net_cross_flux=psi[0].copy(), psi_method=quadrature,
            height_exponent=lam, mu=mu, method=method, z_reference=z_ref, H0=H0, U0=U0,
            eddies=eddies)


@dataclass(frozen=True, eq=False)
class SecondaryFlowResult:
    """Fields of a solved :class:`SecondaryFlow`; arrays on the grid have shape (n_s, n_z)."""

    flow: SecondaryFlow
    grid: Grid
    s: np.ndarray
    z: np.ndarray
    U: np.ndarray
    U_z: np.ndarray
    H: np.ndarray
    H_z: np.ndarray
    u: np.ndarray
    w: np.ndarray
    v: np.ndarray
    psi: np.ndarray
    surface_cross_velocity: np.ndarray
    net_cross_flux: np.ndarray
    psi_method: str
    height_exponent: float
    mu: float
    method: str
    z_reference: float
    H0: float
    U0: float
    eddies: tuple[Eddy, ...] = field(default=())

    @property
    def y(self) -> np.ndarray:
        """Height above the bed of every grid node, y = H (1 − s) (m)."""
        return self.H[None, :] * (1.0 - self.s[:, None])

    def bed_normal_velocity_from_continuity(self) -> np.ndarray:
        """v integrated from continuity, ∂v/∂y = −∂w/∂z|_y, v = 0 on the bed (a second route).

        v = −H ∫_s^1 [∂_z w|_s + (1 − s′)(H_z/H) ∂_s w] ds′, with second-order differences for
        the derivatives of w and the trapezoidal rule in s. It agrees with :attr:`v`
        (= −∂ψ/∂z) to the discretisation error, O(Δs² + Δz²).
        """
        s, z = self.s, self.z
        dw_dz = np.gradient(self.w, z, axis=1, edge_order=2)
        dw_ds = np.gradient(self.w, s, axis=0, edge_order=2)
        integrand = dw_dz + (1.0 - s[:, None]) * (self.H_z / self.H) * dw_ds
        return -self.H * integral_to_bed(integrand, s)

    def to_dataset(self, attrs: dict[str, Any] | None = None):
        """The result as an :class:`xarray.Dataset` with CF-style attributes (SI units)."""
        from camber.thin_layer.dataset import secondary_flow_dataset

        return secondary_flow_dataset(self, attrs or {})

    @property
    def profile(self) -> ProfileShape:
        return self.flow.profile

    def __repr__(self) -> str:
        return (f"SecondaryFlowResult(n_s={self.s.size}, n_z={self.z.size}, "
                f"lambda={self.height_exponent:.6g}, mu={self.mu:.6g}, method={self.method!r}, "
                f"eddies={len(self.eddies)}, camber {__version__})")
