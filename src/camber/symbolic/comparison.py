"""The engine of ``camber verify``: a derived expression compared with the printed one.

For each row of the table (:mod:`camber.symbolic.verification`) the derivation
(:mod:`~camber.symbolic.expansion`, :mod:`~camber.symbolic.momentum`,
:mod:`~camber.symbolic.cross_flow`, all from the one Eq. 1) gives an expression and
:mod:`~camber.symbolic.paper_equations` the printed one; :func:`compare` forms two independent
verdicts:

* symbolic — the difference (ε-truncated where the paper works to O(ε²)) is simplified, with
  integrals over the same range combined, and tested for being identically zero;
* numeric — the difference is evaluated at three random points, with random smooth fields for
  u, v, w, p, H, U, C, f (u_y > 0, 0 < y < H), and is zero if its size is below 1e-12 of the
  size of the two sides. Values and fields are rational, so the evaluation is exact up to a
  final 30 significant digits, integrals of polynomial integrands included (done by their
  antiderivative); the other integrals by mpmath quadrature at 20 digits, one per range.

The status is ``"match"`` when both say zero, ``"differs"`` when both say non-zero, and
``"error"`` when they disagree or a step raises. Each row also states the status *expected* from
a reading of the paper by hand: a row whose printed expression is a known misprint (its note
says what is printed and what follows) is expected to differ.
"""

from __future__ import annotations

import time
import zlib
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import mpmath
import numpy as np
import sympy as sp

from camber.symbolic import expansion as ex
from camber.symbolic.paper_equations import PrintedEquation
from camber.symbolic.symbols import JETS, C, H, U, p, to_jets, u, v, w

__all__ = ["Check", "CheckSpec", "compare", "run_check", "NUMERIC_TOLERANCE",
           "expand_derivatives", "split_integrals", "combine_integrals"]

NUMERIC_TOLERANCE = 1e-12
_DIGITS = 30
_DIGITS_QUADRATURE = 20  # for integrals done by mpmath quadrature (enough for 1e-12)
_POINTS = 3


@dataclass(frozen=True)
class Check:
    """One row of ``camber verify``.

    ``status`` is ``"match"``, ``"differs"`` or ``"error"``; ``difference`` is the simplified
    difference derived − printed (``"0"`` on a match, the error message on an error).
    """

    equation: str
    quantity: str
    status: str
    difference: str
    expected: str = "match"
    symbolic: str = ""
    numeric: str = ""
    derived: str = ""
    printed: str = ""
    derived_latex: str = ""
    printed_latex: str = ""
    source: str = "paper"
    note: str = ""
    seconds: float = 0.0

    @property
    def as_expected(self) -> bool:
        return self.status == self.expected

    def as_dict(self) -> dict:
        return {**asdict(self), "as_expected": self.as_expected}


@dataclass(frozen=True)
class CheckSpec:
    """How to build one row: ``build()`` returns (derived, printed) SymPy expressions.

    ``series``: compare after truncation in ε to O(ε²). ``symbolic_fields``: function
    substitutions made for the symbolic verdict only (e.g. a polynomial field with arbitrary
    Z-dependent coefficients, where an identity linear in u is beyond SymPy for an undetermined
    u). ``numeric``: whether a numeric verdict is possible (not for limits).
    """

    entry: PrintedEquation
    build: Callable[[], tuple[sp.Basic, sp.Basic]]
    expected: str = "match"
    series: bool = False
    symbolic_fields: dict = field(default_factory=dict)
    numeric: bool = True
    derived_label: str = ""


def _entries(expr) -> list[sp.Expr]:
    if isinstance(expr, sp.MatrixBase):
        return list(expr)
    return [sp.sympify(expr)]


def combine_integrals(expr: sp.Expr) -> sp.Expr:
    """Sum the integrands of terms c·∫ f over the same range (c free of the variable)."""
    return _grouped_integrals(sp.expand(expr),
                              lambda integrand: sp.factor_terms(_simplify_zero(integrand)))


def _grouped_integrals(expr: sp.Expr, integrand: Callable[[sp.Expr], sp.Expr]) -> sp.Expr:
    """The terms c·∫ f of a sum over one range as one integral ∫ integrand(Σ c f) (linearity)."""
    groups: dict[tuple, list[sp.Expr]] = {}
    rest = []
    for term in sp.Add.make_args(expr):
        coeff, integrals = sp.S.One, []
        for factor in sp.Mul.make_args(term):
            if isinstance(factor, sp.Integral):
                integrals.append(factor)
            else:
                coeff = coeff * factor
        if len(integrals) == 1 and len(integrals[0].limits) == 1:
            (integral,) = integrals
            var = integral.limits[0][0]
            if not coeff.has(var):
                groups.setdefault(integral.limits[0], []).append(coeff * integral.function)
                continue
        rest.append(term)
    combined = [sp.Integral(integrand(sp.Add(*fs)), limits)
                for limits, fs in groups.items()]
    combined = [c for c in combined
                if c.function != 0 and not (len(c.limits[0]) == 3
                                            and c.limits[0][1] == c.limits[0][2])]
    return sp.Add(*rest, *combined)


def _unchanged(expr: sp.Expr) -> sp.Expr:
    return expr


def split_integrals(expr: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """(terms without integrals, terms with integrals) of a sum."""
    with_i = [a for a in sp.Add.make_args(expr) if a.has(sp.Integral)]
    without = [a for a in sp.Add.make_args(expr) if not a.has(sp.Integral)]
    return sp.Add(*without), sp.Add(*with_i)


def _simplify_zero(expr: sp.Expr) -> sp.Expr:
    """Simplify towards zero: expand, power rules, cancel, then simplify (if SymPy can)."""
    expr = sp.expand(expr)
    if expr == 0:
        return sp.S.Zero
    if _has_powers_to_combine(expr):
        expr = sp.expand(sp.powsimp(sp.powdenest(expr, force=True), force=True))
        if expr == 0:
            return sp.S.Zero
    try:
        expr = sp.cancel(sp.together(expr))
        return expr if expr == 0 else sp.simplify(expr)
    except (NotImplementedError, sp.PolynomialError):
        return expr


def _has_powers_to_combine(expr: sp.Expr) -> bool:
    """True if ``expr`` has a power with a non-integer exponent or an exponential: the cases in
    which the power rules can make an expanded expression shorter (x^a x^b, (x^a)^b, e^a e^b)."""
    return expr.has(sp.exp) or any(not power.exp.is_Integer for power in expr.atoms(sp.Pow))


def expand_derivatives(expr: sp.Expr) -> sp.Expr:
    """Evaluate Derivative and Subs nodes (Leibniz's rule for integrals), doing no integral."""
    if not expr.has(sp.Derivative, sp.Subs):
        return expr
    expr = expr.replace(lambda e: isinstance(e, sp.Derivative),
                        lambda e: sp.diff(e.expr, *e.variable_count))
    return expr.replace(lambda e: isinstance(e, sp.Subs), lambda e: e.doit(deep=False))


def _symbolic_difference(difference: sp.Expr) -> sp.Expr:
    e = expand_derivatives(sp.sympify(difference))
    e = e.replace(lambda x: isinstance(x, sp.Integral),
                  lambda x: sp.Integral(sp.expand(expand_derivatives(x.function)), *x.limits))
    e = combine_integrals(e)
    if e.has(sp.Integral) and _integrable(e):
        e = combine_integrals(e.doit())
    plain, integrals = split_integrals(e)
    return _simplify_zero(plain) + integrals


def _integrable(expr: sp.Expr) -> bool:
    """False if an integrand has an undetermined function of the integration variable."""
    for integral in expr.atoms(sp.Integral):
        variables = {limit[0] for limit in integral.limits}
        for fn in integral.function.atoms(sp.core.function.AppliedUndef):
            if fn.free_symbols & variables:
                return False
    return True


def _random_fields(rng: np.random.Generator) -> dict:
    """Concrete smooth fields (rationals) for the undetermined functions, u_y > 0."""

    def r(lo, hi):
        return sp.Rational(int(rng.integers(int(lo * 1000), int(hi * 1000))), 1000)

    yy, zz, ss = sp.symbols("yy zz ss", real=True)
    return {
        u.func: sp.Lambda((yy, zz), yy * (r(1, 2) + r(-0.3, 0.3) * zz + r(-0.3, 0.3) * zz**2)
                          + r(-0.2, 0.2) * yy**2 + r(-0.1, 0.1) * yy**3 * sp.exp(zz / 3)),
        v.func: sp.Lambda((yy, zz), yy * (r(-1, 1) + r(-1, 1) * zz) + r(-1, 1) * yy**2),
        w.func: sp.Lambda((yy, zz), yy * (r(-1, 1) + r(-1, 1) * zz + r(-1, 1) * yy)
                          * sp.cos(zz / 2)),
        p.func: sp.Lambda((yy, zz), (r(1, 2) - yy) * (r(1, 2) + r(-0.5, 0.5) * zz)),
        H.func: sp.Lambda(zz, r(1, 1.5) + r(-0.3, 0.3) * zz + r(-0.2, 0.2) * zz**2),
        U.func: sp.Lambda(zz, r(0.5, 2) + r(-0.5, 0.5) * zz + r(-0.2, 0.2) * zz**2),
        C.func: sp.Lambda(zz, r(-1, 1) + r(-1, 1) * zz),
        sp.Function("f"): sp.Lambda(ss, (1 - ss) * (1 + r(-0.5, 0.5) * ss + r(-0.3, 0.3) * ss**2)),
    }


_RANGES = {
    "u_y": (0.5, 2.0), "N_1": (-0.3, 0.3), "N_2": (-0.5, -0.01), "mu": (0.3, 0.8),
    "alpha": (0.3, 4.0), "m": (0.26, 0.45), "F_0": (0.3, 0.9), "lambda": (0.01, 0.1),
    "epsilon": (0.05, 0.5), "g_y": (5.0, 10.0), "s": (0.05, 0.95), "y": (0.05, 0.8),
    "Z": (-0.3, 0.3), "H": (0.5, 2.0), "U": (0.5, 2.0), "H_0": (0.5, 2.0), "U_0": (0.5, 2.0),
    "k": (0.5, 3.0), "gamma": (0.1, 5.0),
}


def _random_values(symbols, point: int) -> dict:
    """A random value for each symbol, fixed by the point number and the symbol's name alone.

    (So both sides of a comparison see the same value of a symbol, whatever other symbols
    either side contains.)
    """
    values = {}
    for sym in symbols:
        lo, hi = _RANGES.get(sym.name, (-1.0, 1.0))
        rng = np.random.default_rng([point, zlib.crc32(sym.name.encode())])
        values[sym] = sp.Rational(int(rng.integers(int(lo * 10**6), int(hi * 10**6))), 10**6)
    return values


def _with_fields(expr: sp.Expr, fields: dict) -> sp.Expr:
    """Put the concrete fields in for the undetermined functions and differentiate.

    A derivative of a field (∂u/∂y at any point) is the derivative of the concrete field, taken
    where it stands; each pass replaces every such node at once, and a field evaluated at another
    field (w at y = H(Z)) takes a second pass. Derivatives of compound expressions are left to
    :func:`expand_derivatives` at the end.
    """
    e = sp.sympify(expr)

    def is_field(node) -> bool:
        return isinstance(node, sp.core.function.AppliedUndef) and node.func in fields

    while True:
        derivatives = {d: sp.diff(fields[d.expr.func](*d.expr.args), *d.variable_count)
                       for d in e.atoms(sp.Derivative) if is_field(d.expr)}
        if derivatives:
            e = e.xreplace(derivatives)
        applied = {fn: fields[fn.func](*fn.args) for fn in e.atoms(sp.core.function.AppliedUndef)
                   if is_field(fn)}
        if not applied:
            return expand_derivatives(e)
        e = e.xreplace(applied)


def _integrate_polynomials(expr: sp.Expr) -> sp.Expr:
    """Do exactly (by the antiderivative of a polynomial) every integral whose integrand is a
    polynomial in its variable, innermost first; other integrals stay for quadrature."""

    def exact(integral: sp.Integral) -> sp.Expr:
        ((var, lower, upper),) = integral.limits
        antiderivative = sp.Poly(integral.function, var).integrate().as_expr()
        return antiderivative.subs(var, upper) - antiderivative.subs(var, lower)

    return expr.replace(
        lambda e: (isinstance(e, sp.Integral) and len(e.limits) == 1 and len(e.limits[0]) == 3
                   and not e.function.has(sp.Integral)
                   and e.function.is_polynomial(e.limits[0][0])),
        exact)


def _integral_terms(expr: sp.Expr) -> list[sp.Expr]:
    """The terms of ``expr`` as a sum, products distributed over sums that hold an integral."""
    if expr.is_Add:
        return [term for arg in expr.args for term in _integral_terms(arg)]
    if expr.is_Mul:
        for k, factor in enumerate(expr.args):
            if factor.is_Add and factor.has(sp.Integral):
                rest = sp.Mul(*expr.args[:k], *expr.args[k + 1:])
                return [term for arg in factor.args for term in _integral_terms(rest * arg)]
    return [expr]


def _evaluate(expr: sp.Expr, fields: dict, point: int) -> tuple[complex, dict]:
    """The value of ``expr`` with the concrete ``fields`` at random point number ``point``.

    Exact where possible: rational values and fields, integrals of polynomials by their
    antiderivative, then 30 significant digits; the other integrals by mpmath quadrature at 20
    digits, one per range (the integrands over a range summed first).
    """
    e = sp.sympify(expr)
    if e.has(sp.Integral):
        e = _grouped_integrals(sp.Add(*_integral_terms(e)), _unchanged)
    e = _integrate_polynomials(_with_fields(e, fields))
    symbols = sorted(e.free_symbols, key=str)
    values = _random_values(symbols, point)
    e = e.xreplace(values)
    if any(i.function.has(sp.Integral) for i in e.atoms(sp.Integral)):
        raise NotImplementedError("numeric verdict for nested integrals of non-polynomials")
    with mpmath.workdps(_DIGITS_QUADRATURE):
        quadratures = {i: sp.Float(_quadrature(i), _DIGITS_QUADRATURE)
                       for i in e.atoms(sp.Integral)}
    return complex(sp.N(e.xreplace(quadratures), _DIGITS)), values


def _quadrature(integral: sp.Integral) -> mpmath.mpf:
    """An integral of one variable with numeric limits by mpmath quadrature."""
    ((var, lower, upper),) = integral.limits
    if lower == upper:
        return mpmath.mpf(0)
    dummy = sp.Dummy("t")
    integrand = sp.N(integral.function.xreplace({var: dummy}), _DIGITS)  # numbers folded
    function = sp.lambdify(dummy, integrand, modules="mpmath")
    return mpmath.quad(function, [sp.N(lower, _DIGITS_QUADRATURE), sp.N(upper, _DIGITS_QUADRATURE)])


def _numeric_residual(derived, printed_expr, rng: np.random.Generator) -> float:
    worst = 0.0
    for _ in range(_POINTS):
        fields = _random_fields(rng)
        point = int(rng.integers(2**31))
        for d, q in zip(_entries(derived), _entries(printed_expr), strict=True):
            a, _ = _evaluate(d, fields, point)
            b, _ = _evaluate(q, fields, point)
            # The random fields and values are O(1), so are the two sides unless they vanish.
            worst = max(worst, abs(a - b) / max(abs(a), abs(b), 1.0))
    return worst


def compare(derived, printed_expr, *, series: bool = False, symbolic_fields: dict | None = None,
            numeric: bool = True, seed: int = 20120101) -> tuple[str, str, str, str]:
    """Compare two expressions; returns (status, difference, symbolic verdict, numeric verdict).

    Examples
    --------
    >>> import sympy as sp
    >>> a = sp.Symbol("a")
    >>> compare((a + 1)**2, a**2 + 2*a + 1)[:2]
    ('match', '0')
    >>> compare((a + 1)**2, a**2 + 1)[:2]
    ('differs', '2*a')
    """
    derived_list, printed_list = _entries(derived), _entries(printed_expr)
    if len(derived_list) != len(printed_list):
        return "error", "shapes differ", "", ""
    differences = []
    for d, q in zip(derived_list, printed_list, strict=True):
        diff = d - q
        if series:
            diff = ex.truncate(sp.expand(expand_derivatives(diff)))
        for fn, concrete in (symbolic_fields or {}).items():
            diff = diff.replace(fn, concrete)
        differences.append(_symbolic_difference(diff))
    symbolic_zero = all(dd == 0 for dd in differences)
    if isinstance(derived, sp.MatrixBase):
        difference = sp.Matrix(derived.shape[0], derived.shape[1], differences)
        difference_text = "0" if symbolic_zero else sp.sstr(difference)
    else:
        difference_text = sp.sstr(differences[0])
    symbolic_text = "zero" if symbolic_zero else "non-zero"
    if not numeric:
        return ("match" if symbolic_zero else "differs"), difference_text, symbolic_text, "n/a"
    if series:  # compare the O(ε²)-truncated sides numerically, ε random
        derived, printed_expr = (_truncate_entries(derived), _truncate_entries(printed_expr))
    residual = _numeric_residual(derived, printed_expr, np.random.default_rng(seed))
    numeric_zero = residual <= NUMERIC_TOLERANCE
    numeric_text = f"{residual:.1e}"
    if symbolic_zero and numeric_zero:
        return "match", difference_text, symbolic_text, numeric_text
    if not symbolic_zero and not numeric_zero:
        return "differs", difference_text, symbolic_text, numeric_text
    return ("error", f"symbolic ({symbolic_text}) and numeric ({numeric_text}) verdicts disagree; "
            f"difference {difference_text}", symbolic_text, numeric_text)


def _truncate_entries(expr):
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(lambda e: ex.truncate(sp.expand(expand_derivatives(e))))
    return ex.truncate(sp.expand(expand_derivatives(expr)))


def run_check(spec: CheckSpec) -> Check:
    """Build, compare and time one row; any exception becomes an ``"error"`` row."""
    start = time.perf_counter()
    entry = spec.entry
    try:
        derived, printed_expr = spec.build()
        status, difference, symbolic, numeric = compare(
            derived, printed_expr, series=spec.series, symbolic_fields=spec.symbolic_fields,
            numeric=spec.numeric)
        derived_text, printed_text = sp.sstr(derived), sp.sstr(printed_expr)
        derived_tex, printed_tex = _latex(derived), _latex(printed_expr)
    except Exception as exc:  # a failed derivation is reported, never hidden
        status, difference, symbolic, numeric = "error", f"{type(exc).__name__}: {exc}", "", ""
        derived_text = printed_text = derived_tex = printed_tex = ""
    return Check(equation=entry.equation, quantity=entry.quantity, status=status,
                 difference=difference, expected=spec.expected, symbolic=symbolic,
                 numeric=numeric, derived=derived_text, printed=printed_text,
                 derived_latex=derived_tex, printed_latex=printed_tex, source=entry.source,
                 note=entry.note + (f" Derived side: {spec.derived_label}."
                                    if spec.derived_label else ""),
                 seconds=time.perf_counter() - start)


_LATEX_LIMIT = 4000  # characters of sstr beyond which an expression is not typeset


def _latex(expr) -> str:
    if len(sp.sstr(expr)) > _LATEX_LIMIT:
        return r"\text{(long expression; see the JSON output)}"
    return sp.latex(_display(_tidy(expr)))


def _tidy(expr):
    """A readable form for display: plain terms factored, integrals over one range combined
    (their integrands differentiated out and brought to one fraction)."""
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(_tidy)
    expr = sp.sympify(expr)
    try:
        plain, integrals = split_integrals(
            _grouped_integrals(sp.expand(expr), _display_integrand) if expr.has(sp.Integral)
            else sp.expand(expr))
        return sp.factor_terms(sp.factor(sp.together(plain))) + integrals
    except (NotImplementedError, sp.PolynomialError):
        return expr


def _display_integrand(integrand: sp.Expr) -> sp.Expr:
    return sp.factor_terms(sp.cancel(sp.together(sp.expand(expand_derivatives(integrand)))))


def _display(expr):
    """Jets and plain symbols for display (u_y rather than ∂u/∂y)."""
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(_display)
    return to_jets(sp.sympify(expr)) if sp.sympify(expr).has(*JETS) else expr
