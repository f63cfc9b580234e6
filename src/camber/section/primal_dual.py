"""The dual variable of the primal–dual Newton method for the down-slope balance.

Chan, Golub & Mulet (1999, SIAM J. Sci. Comput. 20, 1964–1977, "A nonlinear primal-dual method
for total variation-based image restoration") made Newton robust for total-variation problems,
whose flux ∇u/|∇u| is nearly degenerate along ∇u, by treating the flux direction as a second
unknown. The down-slope flux of μ(I) is of that kind where p → 0 (μ(I) → μ2, τ nearly
independent of γ̇: at the wall–surface corner) and where γ̇ ~ δ (the creeping corners). With
the direction field w (dimensionless, at the Gauss points) the down-slope problem reads

    R(u, w) = Σ w_q |J| [ τ(γ̇, p) w·∇N_a − f N_a ] = 0,        G(u, w) = γ̇_δ w − ∇u = 0,

γ̇ = |∇u|, γ̇_δ = sqrt(γ̇² + δ²). It has the same solutions as the primal problem
(w = ∇u/γ̇_δ, |w| < 1). Newton on (u, w), with G (pointwise) eliminated, is

    K^pd δu = −R(u)       (R the primal residual; K^pd in camber.section.discretisation),
    δw = [∇δu − w (∇u·∇δu)/γ̇_δ]/γ̇_δ − (w − ∇u/γ̇_δ),

and w + δw is projected back onto |w| <= 1 point by point (the dual feasibility of Chan et al.,
who scale the step instead; a global scaling froze w on the benchmark grid, the projection does
not). Where w = ∇u/γ̇_δ, K^pd is the primal exact Jacobian K: at the start of every grid,
where w is initialised to ∇u/γ̇_δ, and in the limit, so that convergence is quadratic there.
(The AMG path solves with the symmetric part of K^pd instead, a modified Newton step.)

On the benchmark problem (μ(I), no-slip rectangle, δ = 1e-3 s⁻¹; docs/numerics/section.md
§4) the primal Newton stalls at the wall–surface corner from 512 × 256 on. With chord steps
off, this method takes 7 steps on the finest grid at 400 × 200, 512 × 256 and 640 × 320 (one
damped, then full steps); with the solver's default chord steps, 5 factorisations there.
"""

from __future__ import annotations

import numpy as np

__all__ = ["consistent_direction", "direction_update"]


def consistent_direction(grad_z: np.ndarray, grad_y: np.ndarray, delta: float):
    """w = ∇u/γ̇_δ (dimensionless) at the Gauss points: the dual variable that makes the
    primal–dual tangent the exact primal Jacobian; |w| < 1 for δ > 0."""
    g_delta = np.sqrt(grad_z**2 + grad_y**2 + delta**2)
    safe = np.where(g_delta > 0, g_delta, 1.0)
    return grad_z / safe, grad_y / safe


def direction_update(direction, grad_z, grad_y, step_z, step_y, delta: float):
    """The Newton update of the dual variable, projected onto |w| <= 1.

    ``direction`` = (w_z, w_y) at the Gauss points; (grad_z, grad_y) = ∇u at the iterate the
    step was computed at (s⁻¹); (step_z, step_y) = ∇δu of the Newton direction δu (s⁻¹, the
    full step, not the line-search fraction, as in Chan, Golub & Mulet 1999). Returns the new
    (w_z, w_y): w + δw with δw = [∇δu − w (∇u·∇δu)/γ̇_δ]/γ̇_δ − (w − ∇u/γ̇_δ), divided by
    max(1, |w + δw|)."""
    wz, wy = direction
    g_delta = np.sqrt(grad_z**2 + grad_y**2 + delta**2)
    safe = np.where(g_delta > 0, g_delta, 1.0)
    along = (grad_z * step_z + grad_y * step_y) / safe
    new_z = wz + (step_z - wz * along) / safe - (wz - grad_z / safe)
    new_y = wy + (step_y - wy * along) / safe - (wy - grad_y / safe)
    scale = np.maximum(1.0, np.sqrt(new_z**2 + new_y**2))
    return new_z / scale, new_y / scale
