"""Static zones stay static: the secondary flow in the static zones of part 1.

Reference (exact limit): in a static zone the regularised law has η = μ p/δ_eff with the shear
rate below the regularisation δ, so any motion there, down-slope creep or secondary flow, is of
the order of the regularisation and vanishes with it. Measured here: a no-slip rectangle
(50 × 10 mm) of the granular second-order fluid (JFP 2005 glass beads [S2], N2 = −0.1) at
θ = 22°, whose bed corners are static (part 1's stress ratio below μ_s), on 64 × 32 cells.
The largest secondary speed |(v, w)| on a static cell, over the largest anywhere, measured
1.6e-3, 2.6e-4, 1.9e-5 for δ = 1e-2, 1e-3, 1e-4 s⁻¹ (the down-slope creep there: 7.2e-4,
1.1e-4, 1.3e-5 of max u): factors 6.1 and 13.5 per decade, i.e. it falls like δ^0.79 then
δ^1.13 (local exponents). The test asserts each local exponent > 0.7 and the ratio < 5e-4 at
δ = 1e-3: the speed vanishes with δ, roughly in proportion to it on the finer decade, a little
slower on the coarser one.
"""

import numpy as np
import pytest

from camber.section import Rectangle, SectionProblem, SolverOptions, solve_section
from camber.section.secondary import solve_secondary
from tests.convergence import assert_order
from tests.laws import mu_i_law

pytestmark = pytest.mark.convergence


def _cell_max(nodal):
    return np.maximum.reduce([nodal[:-1, :-1], nodal[1:, :-1], nodal[:-1, 1:], nodal[1:, 1:]])


def _static_fraction(delta):
    law = mu_i_law(delta=delta, n2=-0.1)
    problem = SectionProblem(Rectangle(width=0.05, depth=0.01), law, slope=np.radians(22.0),
                             density=1500.0)
    base = solve_section(problem, 64, 32, SolverOptions(verbose=False))
    flow = solve_secondary(base)
    static = base.static_mask()
    speed = np.hypot(flow.v, flow.w)
    return static, float(_cell_max(speed)[static].max() / speed.max())


@pytest.fixture(scope="module")
def study():
    return {delta: _static_fraction(delta) for delta in (1e-2, 1e-3, 1e-4)}


def test_the_case_has_static_zones_and_a_flowing_core(study):
    for static, _ in study.values():
        assert 0 < static.sum() < 0.1 * static.size


def test_secondary_speed_in_static_zones_vanishes_with_the_regularisation(study):
    ratios = np.array([study[d][1] for d in (1e-2, 1e-3, 1e-4)])
    assert ratios[1] < 5e-4
    # local exponents d log(ratio)/d log(δ) per decade: measured 0.79 and 1.13; declared 1
    # (in proportion to δ), each at least 0.7: looser than the project rule below, faster allowed
    assert_order([1e2, 1e3, 1e4], ratios, 1.0, tolerance=(0.3, np.inf), local=True)
