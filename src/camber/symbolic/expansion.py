"""The ε-expansion of Eq. 1 for the thin-layer ansatz (paper Eq. 3–6 and the σ list after Eq. 6).

The velocity is u = (u(y, Z), ε² v(y, Z), ε w(y, Z)) with Z = ε z and ∂/∂x = 0, so ∂/∂z = ε ∂/∂Z.
The velocity gradient L_ij = ∂u_i/∂r_j, the convected rate (u·∇)A and the tensors A, B, |A| and
σ/p come from the one definition of Eq. 1 in :mod:`camber.rheology.closure`, evaluated on SymPy
matrices; nothing of Eq. 1 is written here. Results are truncated after ε² and expressed in the
jet symbols of :mod:`camber.symbolic.symbols` (u_y, u_Z, v_y, w_y, ...), with u_y > 0 (Eq. 5).
μ, N1 and N2 are constants at this order (paper §2: I is constant up to O(ε²)).
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from camber.rheology.closure import (
    granular_second_order_stress,
    second_rivlin_ericksen_tensor,
    shear_rate,
    strain_rate_tensor,
)
from camber.symbolic.symbols import N1, N2, Z, eps, mu, to_jets, u, v, w, x, y

__all__ = [
    "ORDER",
    "velocity",
    "gradient",
    "velocity_gradient",
    "velocity_gradient_as_printed",
    "convected_derivative",
    "truncate",
    "truncate_polynomial",
    "taylor_coefficients",
    "kinematics",
    "stress_over_pressure",
]

ORDER = 2  # keep terms up to ε²


def velocity() -> sp.Matrix:
    """(u, ε² v, ε w) of the thin-layer ansatz (paper §2)."""
    return sp.Matrix([u, eps**2 * v, eps * w])


def gradient(expr: sp.Expr) -> sp.Matrix:
    """(∂_x, ∂_y, ∂_z) of a field of (y, Z), with ∂_z = ε ∂_Z."""
    return sp.Matrix([sp.diff(expr, x), sp.diff(expr, y), eps * sp.diff(expr, Z)])


def velocity_gradient() -> sp.Matrix:
    """L_ij = ∂u_i/∂r_j (docs/theory/model.md; the paper prints ∂u_i/∂r_i, a misprint)."""
    vel = velocity()
    return sp.Matrix(3, 3, lambda i, j: gradient(vel[i])[j])


def velocity_gradient_as_printed() -> sp.Matrix:
    """L_ij = ∂u_i/∂r_i, the definition as the paper prints it (the index j does not appear)."""
    vel = velocity()
    return sp.Matrix(3, 3, lambda i, j: gradient(vel[i])[i])


def convected_derivative(tensor: sp.Matrix) -> sp.Matrix:
    """(u·∇) applied to each entry of ``tensor``."""
    vel = velocity()
    return tensor.applyfunc(lambda e: (vel.T * gradient(e))[0])


def truncate_polynomial(expr: sp.Expr, order: int = ORDER) -> sp.Expr:
    """Keep the terms ε⁰ … ε^order of an expression polynomial in ε (no series needed)."""
    expanded = sp.expand(expr)
    return sp.Add(*(expanded.coeff(eps, k) * eps**k for k in range(order + 1)))


def truncate(expr, order: int = ORDER):
    """Taylor polynomial in ε up to ε^order of a scalar or matrix expression (in jets).

    An expression polynomial in ε is cut; otherwise the Taylor coefficients are formed by
    power-series arithmetic on the expression tree (:func:`taylor_coefficients`), each brought
    to one fraction (``cancel``) and expanded: the coefficients here are rational in the jets,
    where that is a canonical form.
    """
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(lambda e: truncate(e, order))
    expr = sp.expand(sp.sympify(expr))
    if expr.is_polynomial(eps):
        return truncate_polynomial(expr, order)
    return sp.expand(sp.Add(*(sp.expand(sp.cancel(c)) * eps**k
                              for k, c in enumerate(taylor_coefficients(expr, order)))))


def taylor_coefficients(expr: sp.Expr, order: int = ORDER) -> list[sp.Expr]:
    """[c₀, …, c_order] with expr = Σ c_k ε^k + O(ε^{order+1}), by power-series arithmetic.

    Sums add, products convolve, a power b^r of a series b = b₀(1 + x) (b₀ ≠ 0, x = O(ε)) is
    b₀^r Σ_j binom(r, j) x^j; any other ε-dependence is expanded by Taylor's formula,
    c_k = (d^k/dε^k expr)|_{ε=0} / k!.
    """
    zero = [sp.S.Zero] * (order + 1)
    if not expr.has(eps):
        return [expr] + zero[1:]
    if expr == eps:
        return [sp.S.Zero, sp.S.One] + zero[2:] if order >= 1 else zero
    if expr.is_Add:
        parts = [taylor_coefficients(a, order) for a in expr.args]
        return [sp.Add(*(c[k] for c in parts)) for k in range(order + 1)]
    if expr.is_Mul:
        result = [sp.S.One] + zero[1:]
        for factor in expr.args:
            result = _series_product(result, taylor_coefficients(factor, order), order)
        return result
    if expr.is_Pow and not expr.exp.has(eps):
        base = taylor_coefficients(expr.base, order)
        if base[0] != 0:
            x = [sp.S.Zero] + [b / base[0] for b in base[1:]]
            power, result = [sp.S.One] + zero[1:], zero[:]
            for j in range(order + 1):  # x^j = O(ε^j)
                coefficient = sp.binomial(expr.exp, j)
                result = [r + coefficient * q for r, q in zip(result, power, strict=True)]
                power = _series_product(power, x, order)
            return [base[0] ** expr.exp * r for r in result]
    coefficients, derivative = [], expr
    for k in range(order + 1):
        coefficients.append(derivative.subs(eps, 0) / sp.factorial(k))
        derivative = sp.diff(derivative, eps)
    return coefficients


def _series_product(a: list, b: list, order: int) -> list:
    return [sp.Add(*(a[i] * b[k - i] for i in range(k + 1))) for k in range(order + 1)]


@cache
def kinematics(velocity_gradient_key: str = "correct") -> dict[str, sp.Expr | sp.Matrix]:
    """A, A², |A|², |A| and B to O(ε²) (paper Eq. 3–6), in jets.

    ``velocity_gradient_key`` is ``"correct"`` (L_ij = ∂u_i/∂r_j) or ``"as_printed"``
    (L_ij = ∂u_i/∂r_i), to show what the printed definition would give.
    """
    lg = {"correct": velocity_gradient, "as_printed": velocity_gradient_as_printed}[
        velocity_gradient_key]()
    a = strain_rate_tensor(lg)
    b = second_rivlin_ericksen_tensor(lg, a, convected_derivative(a))
    gamma = shear_rate(a)
    a_j, b_j = to_jets(a), to_jets(b)
    return {
        "L": truncate(to_jets(lg)),
        "A": truncate(a_j),
        "A2": truncate(a_j * a_j),
        "|A|^2": truncate(to_jets(gamma**2)),
        "|A|": truncate(to_jets(gamma)),
        "B": truncate(b_j),
    }


@cache
def stress_over_pressure() -> sp.Matrix:
    """σ/p from Eq. 1 to O(ε²) (the list after Eq. 6), in jets; μ, N1, N2 constants.

    Eq. 1 is evaluated with A, B and |A| already expanded to O(ε²) (|A| = shear_rate(A), Eq. 5):
    the truncation error of the inputs is O(ε³) and so is that of σ/p.
    """
    kin = kinematics()
    sigma = granular_second_order_stress(kin["A"], kin["B"], kin["|A|"], 1, mu, N1, N2)
    return truncate(sigma)
