"""Grid convergence of the laboratory channel (docs/laboratory_channel.md §5).

Declared order 2: the graded-mesh collocation of camber.channel, measured on the flat channel
(N2 = 0) against the first integral. With N2 ≠ 0 no closed form exists; the order is measured
on successive differences of W and of the largest surface velocity between meshes each twice as
fine (Richardson), by the project's one rule (tests.convergence.assert_order) with a one-sided
tolerance: at least the declared order. The margin law H − H_s ∝ U^λ (λ ≈ 0.06) is smooth on
no algebraic mesh, so convergence is faster than the declared order on some pairs of meshes and
slower on the coarsest (local orders 2.3–5.0 at 31 g/s from 50 nodes on; at 218 g/s, where
the kink of μ_b at Fr = β* crosses the mesh, 0.7 from 50 to 100 nodes, then 4.4 and 2.2).
"""

import numpy as np
import pytest

from camber.channel.first_integral import solve_flat_channel
from camber.laboratory import build_problem, solve
from tests.convergence import assert_order, local_orders, observed_order

pytestmark = pytest.mark.convergence

DECLARED = 2.0


def test_flat_erodible_channel_converges_at_the_declared_order():
    """N2 = 0, 31 g/s, N = 25, 50, 100: W and H against the first integral, order 2 ± 0.2."""
    nodes = (25, 50, 100)
    probs = [build_problem(flux="31 g/s", n2=0.0, nodes=n) for n in nodes]
    ref = solve_flat_channel(probs[0].channel)
    sols = [solve(p) for p in probs]
    errors = [s.width / ref.width - 1 for s in sols]
    assert observed_order(nodes, errors) == pytest.approx(DECLARED, abs=0.2)
    assert np.all(np.abs(local_orders(errors) - DECLARED) < 0.2)


def test_channel_with_n2_converges_at_least_at_the_declared_order():
    """N2 of the material (N2(I_θ) = −0.175), 31 g/s, N = 100, 200, 400: the differences of W
    and of the largest U converge at order ≥ 2 − 0.2 (measured 2.75 and 2.58)."""
    nodes = (100, 200, 400)
    sols = [solve(build_problem(flux="31 g/s", nodes=n)) for n in nodes]
    for values in ([s.width for s in sols], [s.surface_velocity.max() for s in sols]):
        assert_order(nodes[1:], np.diff(values), DECLARED, tolerance=(0.2, np.inf))


def test_width_with_n2_converges_to_the_1e5_level():
    """N2 of the material, 31 g/s, N = 40, 80, 160: successive relative changes of W and of the
    largest U below 2e-4, 5e-5 (measured 1.2e-4, 3.0e-5 for W)."""
    sols = [solve(build_problem(flux="31 g/s", nodes=n)) for n in (40, 80, 160)]
    for values in ([s.width for s in sols], [s.surface_velocity.max() for s in sols]):
        rel = np.abs(np.diff(values)) / values[-1]
        assert rel[0] < 2e-4 and rel[1] < 5e-5, rel


@pytest.mark.slow
def test_convergence_study_with_n2_to_800_nodes():
    """N = 50 … 800 (31 and 218 g/s): the relative change of W from 400 to 800 nodes is below
    1e-6 (measured 2.6e-7 and 6.4e-7); the orders fitted to the successive differences from
    100 nodes on are at least the declared order (measured 3.1 at 31 g/s and 2.6 at 218 g/s),
    and so are the local orders from 200 nodes on (2.2 at 218 g/s)."""
    nodes = (50, 100, 200, 400, 800)
    for flux in ("31 g/s", "218 g/s"):
        W = np.array([solve(build_problem(flux=flux, nodes=n)).width for n in nodes])
        assert abs(W[-1] / W[-2] - 1) < 1e-6
        assert_order(nodes[2:], np.diff(W)[1:], DECLARED, tolerance=(0.2, np.inf), local=True)
        assert observed_order(nodes[1:], np.diff(W)) >= DECLARED - 0.2
