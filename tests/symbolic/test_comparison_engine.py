"""The exact steps the verification engine takes to be fast, each against an independent result.

The ε-truncation by power-series arithmetic (``expansion.taylor_coefficients``) against SymPy's
``series``; the linear solve for H_z (``cross_flow.height_exponent_from_constraint``) against
``solve``; the numeric verdict on integrals (exact antiderivatives of polynomial integrands,
quadrature otherwise) on identities with a known answer.
"""

from __future__ import annotations

import pytest
import sympy as sp

from camber.symbolic import cross_flow as cf
from camber.symbolic import expansion as ex
from camber.symbolic.comparison import compare
from camber.symbolic.symbols import JETS, N2, H_s, H_z, U_s, U_z, Z, eps, m, y

pytestmark = pytest.mark.analytic

_U_Y, _U_Z, _W_Y = (next(s for s in JETS.values() if s.name == n) for n in ("u_y", "u_Z", "w_y"))


@pytest.mark.parametrize("expr", [
    1 / (_U_Y + eps**2 * _U_Z**2 / _U_Y),
    sp.sqrt(_U_Y**2 + eps**2 * (_U_Z**2 + _W_Y**2)),
    (_U_Y + eps * _W_Y) ** sp.Rational(-3, 2) * (1 + eps * _U_Z),
    (N2 + eps**2 * _U_Z) / (_U_Y + eps * _W_Y) ** 2 + sp.exp(eps * _U_Z),
])
def test_taylor_coefficients_agree_with_sympy_series(expr):
    series = sp.series(expr, eps, 0, 3).removeO()
    coefficients = ex.taylor_coefficients(expr, 2)
    for k in range(3):
        assert sp.simplify(coefficients[k] - series.coeff(eps, k)) == 0, k


def test_truncate_drops_exactly_the_higher_orders():
    expr = 1 / (_U_Y + eps**2 * _U_Z)
    assert sp.simplify(ex.truncate(expr) - (1 / _U_Y - eps**2 * _U_Z / _U_Y**2)) == 0


def test_height_exponent_from_constraint_equals_solve():
    a, b = sp.symbols("a b", positive=True)
    net = a * H_z * U_s + N2 * b * U_z * H_s + m * H_z
    (h_z,) = sp.solve(sp.Eq(net, 0), H_z)
    expected = sp.factor(sp.cancel(h_z * U_s / (H_s * U_z)))
    assert sp.simplify(cf.height_exponent_from_constraint(net) - expected) == 0


def test_height_exponent_from_constraint_refuses_a_nonlinear_constraint():
    with pytest.raises(ValueError, match="not linear in H_z"):
        cf.height_exponent_from_constraint(H_z**2 - U_z)


def _yp():
    return sp.Symbol("y'", real=True)


def test_polynomial_integral_is_exact():
    """A polynomial integrand (the random fields are polynomials in y) is integrated by its
    antiderivative: the numeric residual of a true identity is exactly 0; a wrong one differs."""
    yp = _yp()
    integral = sp.Integral(yp**3 + Z * yp, (yp, 0, y))
    closed = y**4 / 4 + Z * y**2 / 2
    assert compare(integral, closed)[::3] == ("match", "0.0e+00")
    assert compare(integral, closed + y / 10**6)[0] == "differs"


def test_non_polynomial_integral_by_quadrature():
    """∫_0^y dy′/(1 + y′²) = atan y (not a polynomial integrand: quadrature), and a wrong
    antiderivative differs."""
    yp = _yp()
    integral = sp.Integral(1 / (1 + yp**2), (yp, 0, y))
    assert compare(integral, sp.atan(y))[:2] == ("match", "0")
    assert compare(integral, sp.atan(y) + y**3 / 100)[0] == "differs"


def test_integrals_over_one_range_summed_before_quadrature():
    """Terms c·∫f over the same range are one quadrature; the sum must still be right."""
    yp = _yp()
    first = sp.Integral(1 / (1 + yp**2), (yp, 0, y))
    second = sp.Integral(yp / (1 + yp**2), (yp, 0, y))
    assert compare(3 * first - Z * second, 3 * sp.atan(y) - Z * sp.log(1 + y**2) / 2)[0] \
        == "match"
