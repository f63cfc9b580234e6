"""Validation 4: Coulomb side walls against Jop, Forterre & Pouliquen (2005).

JFP 2005 (J. Fluid Mech. 541, 167-192), as summarised in docs/references.md ([R]; the search tool
found the set-up — heap flow between walls, W/h the controlling ratio, Newton Institute abstract
of P. Richard "Superstable granular heap in thin channel" — but not the printed formula):
the walls set the flowing depth through tan θ ≈ μ + μ_w h/W. Derivation [D]: the down-slope force
balance of the layer above depth ζ, with wall stress μ_w p and p = ρ g cos θ ζ, gives exactly

    ⟨σxy/p⟩_z (ζ) = tan θ − μ_w ζ / W,

with ⟨·⟩_z the width average at depth ζ: JFP's μ is this width-averaged friction coefficient and
h the depth where it reaches μ_s. The test checks that relation on the computed field, and JFP's
scaling h ∝ W at fixed θ, μ_w.
"""

import numpy as np
import pytest

from camber.section import Rectangle, SectionProblem, solve_section
from tests.laws import MU_S, mu_i_law
from tests.section.cases import QUIET, RHO, SLOPE

pytestmark = pytest.mark.analytic



def _solve(width, wall_friction, n):
    h_jfp = width * (np.tan(SLOPE) - MU_S) / wall_friction
    problem = SectionProblem(Rectangle(width, 2.5 * h_jfp, wall_friction=wall_friction),
                             mu_i_law(), SLOPE, RHO)
    return solve_section(problem, *n, QUIET), h_jfp


def _width_averaged_ratio(sol):
    """⟨σxy⟩_z/p on the upper Gauss row of each cell row, and its depth ζ."""
    g = sol.grid
    _, gy = sol.operators.gradient(sol.operators.full_field(sol.u_free))
    _, _, _, eta = sol.gauss_fields()
    shape = (g.ny, g.nz, 4)
    sxy = (eta * gy).reshape(shape)[:, :, :2]
    w = sol.operators.weight.reshape(shape)[:, :, :2]
    depth = (g.surface_height - sol.operators.y_gauss.reshape(shape)[:, :, :2]).mean(axis=(1, 2))
    mean = (sxy * w).sum(axis=(1, 2)) / w.sum(axis=(1, 2))
    return depth, mean / (sol.problem.normal_weight * depth)


def test_width_averaged_friction_follows_jfp_relation():
    """⟨σxy/p⟩ = tan θ − μ_w ζ/W through the flowing layer (0.1 h ≤ ζ ≤ 0.95 h; nearer the
    surface both σxy and p → 0 and the ratio of their discretisation errors is O(1)). Largest
    deviation over the layer: 4.9e-3 (20×32), 3.3e-3 (40×64), from the wall regularisation and
    the wall-bed corner; over ζ ≤ 0.65 h: 2.4e-3 and 1.9e-3 (measured)."""
    devs = []
    for n in ((20, 32), (40, 64)):
        sol, h = _solve(0.02, 0.25, n)
        depth, ratio = _width_averaged_ratio(sol)
        jfp = np.tan(SLOPE) - 0.25 * depth / 0.02
        layer = (depth >= 0.1 * h) & (depth <= 0.95 * h)
        devs.append(np.abs(ratio - jfp)[layer].max())
        upper = (depth >= 0.1 * h) & (depth <= 0.65 * h)
        assert np.abs(ratio - jfp)[upper].max() < 3e-3
    assert devs[1] < devs[0] and devs[1] < 4e-3
    # at the JFP depth the width-averaged friction is μ_s (tan θ = μ_s + μ_w h/W)
    k = np.argmin(np.abs(depth - h))
    assert abs(ratio[k] - MU_S) < 5e-3


def test_flowing_depth_scales_with_width():
    """JFP: h/W is set by θ and μ_w alone. Doubling W doubles the flowing depth at the centre
    (first static cell below the surface) within 2% (measured 1.465 h_JFP for both widths)."""
    depths = []
    for width in (0.02, 0.04):
        sol, h = _solve(width, 0.25, (40, 64))
        j = sol.grid.nz // 2
        first = int(np.argmax(sol.static_mask()[:, j]))
        y_cell = sol.operators.y_gauss.mean(axis=1).reshape(sol.grid.ny, sol.grid.nz)[first, j]
        depths.append((sol.grid.surface_height - y_cell) / width)
    assert abs(depths[1] / depths[0] - 1) < 0.02
