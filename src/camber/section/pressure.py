"""The pressure of a rectilinear flow from the bed-normal balance (docs/numerics/section.md §2).

For u = (u(y, z), 0, 0) every camber law has the cross-section stress −p 1 + N2 p n nᵀ with
n = ∇u/|∇u| (derived symbolically in :mod:`camber.symbolic.section_balance`); in particular

    σyy = −p + n_y² N2p(γ̇, p),       N2p = σyy − σzz in simple shear (the law's viscometric N2·p).

At the order of part 1 (no secondary flow) the bed-normal stress is lithostatic,
σyy = −ρ g cos θ (D − y) =: −P_lith, so p solves, point by point,

    p − n_y² N2p(γ̇, p) = P_lith,

i.e. p = P_lith/(1 − N2 n_y²) for a constant N2 (p = P_lith/(1 − N2) where the shear is purely
bed-normal, the paper's leading order), p = P_lith when N2 = 0 (μ(I), Newtonian). With the law's
regularisation δ, n_y² is u_y²/(γ̇² + δ²), exactly as in the regularised Eq. 1.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from camber.errors import ConvergenceError

__all__ = ["pressure_from_bed_normal_balance", "pressure_and_shear_stress",
           "bed_normal_direction_squared", "lithostatic_pressure", "wall_lithostatic_pressure",
           "gauss_pressure", "pressure_sensitivity", "viscometric_pressure_derivative"]


def bed_normal_direction_squared(law: Any, grad_z: np.ndarray, grad_y: np.ndarray) -> np.ndarray:
    """n_y² = u_y²/(γ̇² + δ²) (0 where there is no shear and δ = 0)."""
    delta = float(getattr(law, "shear_rate_regularisation", None) or 0.0)
    denom = grad_z**2 + grad_y**2 + delta**2
    return np.where(denom > 0, grad_y**2 / np.where(denom > 0, denom, 1.0), 0.0)


def pressure_from_bed_normal_balance(law: Any, grad_z: np.ndarray, grad_y: np.ndarray,
                                     lithostatic: np.ndarray, tolerance: float = 1e-14,
                                     max_iterations: int = 100) -> np.ndarray:
    """p (Pa) solving p − n_y² N2p(γ̇, p) = P_lith at every point, by fixed-point iteration.

    The iteration p ← P_lith + n_y² N2p(γ̇, p) contracts with factor |N2| n_y² < 1 for a constant
    N2 (one step is exact when N2p does not depend on p, as for the classical second-order fluid,
    and the loop is skipped when N2 ≡ 0).

    Examples
    --------
    >>> from camber.rheology import GranularSecondOrderFluid
    >>> law = GranularSecondOrderFluid(friction=0.5, second_normal_stress_difference=-0.2)
    >>> p = pressure_from_bed_normal_balance(law, np.array([0.0]), np.array([3.0]),
    ...                                      np.array([120.0]))
    >>> round(float(p[0]), 10)   # P_lith/(1 − N2) = 120/1.2
    100.0
    """
    return pressure_and_shear_stress(law, grad_z, grad_y, lithostatic, tolerance,
                                     max_iterations)[0]


def pressure_and_shear_stress(law: Any, grad_z: np.ndarray, grad_y: np.ndarray,
                              lithostatic: np.ndarray, tolerance: float = 1e-14,
                              max_iterations: int = 100):
    """(p, τ): p as :func:`pressure_from_bed_normal_balance`, and the law's viscometric shear
    stress τ(γ̇, p) (Pa) at that very p when the fixed point evaluated it there (the iteration
    ended with no change, as whenever N2 ≡ 0), else None. Spares the caller a second
    ``law.viscometric`` call at the same point."""
    rate = np.sqrt(grad_z**2 + grad_y**2)
    ny2 = bed_normal_direction_squared(law, grad_z, grad_y)
    p = np.array(lithostatic, dtype=float, copy=True)
    scale = float(np.max(np.abs(lithostatic))) if np.size(lithostatic) else 0.0
    for _ in range(max_iterations):
        visc = law.viscometric(rate, p)
        n2p = np.asarray(visc.second_normal_stress_difference, dtype=float)
        new = lithostatic + ny2 * n2p
        change = float(np.max(np.abs(new - p))) if new.size else 0.0
        same = change == 0.0
        p = new
        if change <= tolerance * max(scale, 1e-300):
            return p, (np.asarray(visc.shear_stress, dtype=float) if same else None)
    raise ConvergenceError("bed-normal pressure fixed point", max_iterations, change / scale,
                           tolerance, "is |N2| n_y^2 < 1 for this law?")


def viscometric_pressure_derivative(law: Any, shear_rate: np.ndarray, pressure: np.ndarray):
    """∂/∂p of ``law.viscometric`` at fixed γ̇ (dimensionless): the law's own
    ``viscometric_pressure_derivative`` if it has one, else a central difference in p with a
    relative step of 10⁻⁶ (truncation O(10⁻¹²) relative for a smooth law)."""
    own = getattr(law, "viscometric_pressure_derivative", None)
    if own is not None:
        return own(shear_rate, pressure)
    from camber.rheology import Viscometric

    h = 1e-6 * np.maximum(np.abs(pressure), 1e-300)
    up, down = law.viscometric(shear_rate, pressure + h), law.viscometric(shear_rate, pressure - h)
    return Viscometric(*((np.asarray(a, dtype=float) - np.asarray(b, dtype=float)) / (2 * h)
                         for a, b in zip(up, down, strict=True)))


def pressure_sensitivity(law: Any, grad_z: np.ndarray, grad_y: np.ndarray,
                         pressure: np.ndarray):
    """(∂p/∂u_z, ∂p/∂u_y) (Pa s) of the pointwise balance p − n_y² N2p(γ̇, p) = P_lith, or None
    where the law has N2p ≡ 0 at these points (then p = P_lith does not depend on ∇u).

    Differentiating the balance at fixed P_lith,

        dp (1 − n_y² ∂N2p/∂p) = n_y² (∂N2p/∂γ̇) dγ̇ + N2p d(n_y²),
        dγ̇ = ∇u·d∇u/γ̇,   n_y² = u_y²/S,  S = γ̇² + δ²,
        ∂(n_y²)/∂u_z = −2 u_y² u_z/S²,   ∂(n_y²)/∂u_y = 2 u_y (u_z² + δ²)/S².

    The Newton tangent of the down-slope residual gains ∂η/∂p ∇u (∂p/∂∇u)ᵀ from it
    (:meth:`camber.section.discretisation.ElementOperators.assemble`).
    """
    gz = np.asarray(grad_z, dtype=float)
    gy = np.asarray(grad_y, dtype=float)
    rate = np.sqrt(gz**2 + gy**2)
    n2p = np.asarray(law.viscometric(rate, pressure).second_normal_stress_difference,
                     dtype=float)
    if not np.any(n2p):
        return None
    delta = float(getattr(law, "shear_rate_regularisation", None) or 0.0)
    dn2_drate = np.asarray(law.viscometric_derivative(rate, pressure)
                           .second_normal_stress_difference, dtype=float)
    dn2_dp = np.asarray(viscometric_pressure_derivative(law, rate, pressure)
                        .second_normal_stress_difference, dtype=float)
    s = gz**2 + gy**2 + delta**2
    positive = s > 0
    s_safe = np.where(positive, s, 1.0)
    ny2 = np.where(positive, gy**2 / s_safe, 0.0)
    dny2_dz = np.where(positive, -2 * gy**2 * gz / s_safe**2, 0.0)
    dny2_dy = np.where(positive, 2 * gy * (gz**2 + delta**2) / s_safe**2, 0.0)
    sheared = rate > 0
    along = np.where(sheared, ny2 * dn2_drate / np.where(sheared, rate, 1.0), 0.0)
    c = 1.0 / (1.0 - ny2 * dn2_dp)
    return c * (along * gz + n2p * dny2_dz), c * (along * gy + n2p * dny2_dy)


def lithostatic_pressure(problem: Any, ops: Any) -> np.ndarray:
    """P_lith = ρ g cos θ (H − y) (Pa) at the Gauss points of ``ops``
    (:class:`camber.section.discretisation.ElementOperators`) for a
    :class:`camber.section.problem.SectionProblem`."""
    return problem.normal_weight * (ops.grid.surface_height - ops.y_gauss)


def wall_lithostatic_pressure(problem: Any, ops: Any) -> np.ndarray | None:
    """P_lith (Pa) at the Gauss points of the Coulomb wall faces, None without Coulomb walls."""
    if ops.wall is None:
        return None
    return problem.normal_weight * (ops.grid.surface_height - ops.wall["y"])


def gauss_pressure(problem: Any, ops: Any, u_free: np.ndarray, lithostatic: np.ndarray):
    """p at the Gauss points (Pa), the gradient it was computed from, and τ(γ̇, p) when the
    pressure fixed point evaluated it at that p (else None;
    :func:`camber.section.pressure.pressure_and_shear_stress`)."""
    grad = ops.gradient(ops.full_field(u_free))
    p, tau = pressure_and_shear_stress(problem.law, *grad, lithostatic)
    return p, grad, tau
