"""The table behind ``camber verify``: every derived equation against its printed counterpart.

:data:`CHECKS` is the table itself, one :class:`CheckRecord` per row, in the paper's order and
then the results beyond the paper: which printed entry (:mod:`~camber.symbolic.paper_equations`)
a row checks, how its derived side is obtained (:mod:`~camber.symbolic.expansion`,
:mod:`~camber.symbolic.momentum`, :mod:`~camber.symbolic.cross_flow`, all from the one Eq. 1),
which status a reading of the paper by hand expects (``"differs"`` for a known misprint, whose
note says what is printed and what follows) and how the comparison is made. The comparison
itself is :mod:`camber.symbolic.comparison`.
"""

from __future__ import annotations

import multiprocessing
import os
import queue
import threading
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from typing import Any

import sympy as sp

from camber.symbolic import cross_flow as cf
from camber.symbolic import expansion as ex
from camber.symbolic import momentum as mo
from camber.symbolic.comparison import (
    NUMERIC_TOLERANCE,
    Check,
    CheckSpec,
    compare,
    expand_derivatives,
    run_check,
    split_integrals,
)
from camber.symbolic.paper_equations import PrintedEquation, printed
from camber.symbolic.symbols import (
    F0,
    N2,
    H,
    U,
    Z,
    eps,
    g_y,
    lam,
    m,
    p,
    s,
    t,
    to_jets,
    to_plain,
    u,
    y,
)

__all__ = ["CHECKS", "CheckRecord", "Check", "CheckSpec", "check_specs", "run_check",
           "run_checks", "compare", "NUMERIC_TOLERANCE", "exponential_profile_moments"]


def _unchanged(expression):
    return expression


@dataclass(frozen=True)
class CheckRecord:
    """One row of the table.

    ``equation`` and ``quantity`` name the printed entry the row checks (``source="paper"``), or
    label a comparison of two derivations (``source="camber"``, no printed counterpart).
    ``derived()`` is the derived side; ``printed(x)`` the side it is compared with, from the
    entry's printed expression x (x itself unless stated; 0 for a derivation-only row).
    ``expected``, ``series`` (compare to O(ε²)), ``symbolic_fields()`` (function substitutions
    for the symbolic verdict only), ``numeric`` (a numeric verdict is possible) and
    ``derived_label`` are those of :class:`camber.symbolic.comparison.CheckSpec`.
    """

    equation: str
    quantity: str
    derived: Callable[[], Any]
    printed: Callable[[Any], Any] = _unchanged
    expected: str = "match"
    series: bool = False
    symbolic_fields: Callable[[], dict] | None = None
    numeric: bool = True
    derived_label: str = ""
    source: str = "paper"

    def spec(self) -> CheckSpec:
        """The row as the comparison engine runs it."""
        if self.source == "paper":
            entry = printed(self.equation, self.quantity)
        else:
            entry = _derived_entry(self.equation, self.quantity, self.source)
        return CheckSpec(entry, lambda: (self.derived(), self.printed(entry.expression)),
                         expected=self.expected, series=self.series,
                         symbolic_fields=self.symbolic_fields() if self.symbolic_fields else {},
                         numeric=self.numeric, derived_label=self.derived_label)


def _plain_power_law_shape(exponent) -> sp.Lambda:
    return sp.Lambda(t, 1 - t**exponent)


def _exponential_shape() -> tuple[sp.Lambda, sp.Symbol]:
    k = sp.Symbol("k", positive=True)
    return sp.Lambda(t, (sp.exp(-k * t) - sp.exp(-k)) / (1 - sp.exp(-k))), k


@cache
def exponential_profile_moments() -> tuple[sp.Expr, sp.Expr, sp.Symbol]:
    """(F0, m, k) for f = (e^{−ks} − e^{−k})/(1 − e^{−k}), integrated by SymPy."""
    shape, k = _exponential_shape()
    f0 = sp.simplify(sp.integrate(shape(s), (s, 0, 1)))
    m1 = sp.simplify(sp.integrate(s * shape(s), (s, 0, 1)))
    return f0, sp.simplify(m1 / f0), k


def _polynomial_field() -> dict:
    """u = Σ_{k=1..4} c_k(Z) y^k with undetermined c_k: enough for identities linear in u."""
    yy, zz = sp.symbols("yy zz", real=True)
    coefficients = [sp.Function(f"c_{k}")(zz) for k in range(1, 5)]
    return {u.func: sp.Lambda((yy, zz), sum(c * yy**k for k, c in enumerate(coefficients, 1)))}


def _polynomial_shape() -> sp.Lambda:
    c1, c2 = sp.symbols("c_1 c_2", real=True)
    return sp.Lambda(t, (1 - t) * (1 + c1 * t + c2 * t**2))


def _in_depth_variable(integral: sp.Integral) -> sp.Expr:
    """Do an integral over y′ in the variable t = 1 − y′/H, term by term (fast for s^α)."""
    (var, *_), = integral.limits
    transformed = integral.transform(var, (H * (1 - t), t))
    (_, lower, upper), = transformed.limits
    terms = sp.Add.make_args(sp.expand(sp.powsimp(sp.powdenest(transformed.function,
                                                                force=True), force=True)))
    return sp.Add(*(sp.integrate(term, (t, lower, upper)) for term in terms))


def _with_profile(expr: sp.Expr, velocity: sp.Expr) -> sp.Expr:
    """Substitute u = ``velocity`` (in y, Z) and do the y′-integrals in the depth variable."""
    e = expand_derivatives(expr.replace(u.func, sp.Lambda((y, Z), velocity)))
    return e.replace(lambda x: isinstance(x, sp.Integral), _in_depth_variable)


def _simple_shear_ratio():
    from camber.rheology.closure import shear_rate, strain_rate_tensor

    gamma = sp.Symbol("gamma", positive=True)
    lg = sp.zeros(3, 3)
    lg[0, 1] = gamma
    a = strain_rate_tensor(lg)
    return sp.simplify(a * a / shear_rate(a) ** 2)


def _incompressible_jets():
    return {to_jets(k): to_jets(val) for k, val in mo.incompressibility().items()}


@cache
def _mu_w_derived():
    """μ w from the derived Eq. 14 (with C = 0) integrated from the bed (Eq. 15)."""
    eq14 = mo.cross_shear_from_eq13(printed("13", "y-integral of Eq. 12 × (1 − N2)/g_y (= 0)")
                                    .expression)
    return mo.mu_w_from_eq14(eq14)


def _pressure_residual() -> sp.Expr:
    """Eq. 7–8 minus g_y with p = g_y (p⁽⁰⁾ + ε² p⁽²⁾) of the derived Eq. 10, to O(ε²).

    The balance is linear in p, L⁰[p] + ε² L²[p] = g_y, so to O(ε²) the residual is
    L⁰[p⁽⁰⁾ + ε² p⁽²⁾] + ε² L²[p⁽⁰⁾] − g_y.
    """
    balance, pressure = mo.y_momentum(), mo.pressure()
    p0, p2 = pressure.coeff(eps, 0), pressure.coeff(eps, 2)
    l0, l2 = balance.coeff(eps, 0), balance.coeff(eps, 2)
    return expand_derivatives(l0.subs(p, g_y * (p0 + eps**2 * p2))
                               + eps**2 * l2.subs(p, g_y * p0)) - g_y


def _derived_entry(equation: str, quantity: str, source: str) -> PrintedEquation:
    """A row that compares two derivations (no printed counterpart)."""
    return PrintedEquation(equation, quantity, sp.S.Zero, source=source)


def _expr(equation: str, quantity: str):
    """The printed expression of an entry."""
    return printed(equation, quantity).expression


def _kin(key: str, *definition: str):
    """The derived side ``key`` of :func:`camber.symbolic.expansion.kinematics`."""
    return lambda: ex.kinematics(*definition)[key]


def _sig():
    return ex.stress_over_pressure()


_EQ10 = ("10", "p/g_y to O(ε²)")
_EQ13 = ("13", "y-integral of Eq. 12 × (1 − N2)/g_y (= 0)")
_EQ14 = ("14", "μ w_y")
_EQ17 = ("17", "zero net cross-flow (middle form)")
_EQ18 = ("18", "u = U(Z)(1 − s^α): no slip at s = 1 and u = U at s = 0")
_EQ21 = ("21", "H = H0 (U/U0)^λ solves H_Z/H = λ U_Z/U")
_STRESS = {"σ_xx/p": (0, 0), "σ_yy/p": (1, 1), "σ_zz/p": (2, 2), "σ_xy/p": (0, 1),
           "σ_yz/p": (1, 2), "σ_xz/p": (0, 2)}
_R = CheckRecord

#: The rows of ``camber verify``, in the paper's order, then the results beyond the paper.
CHECKS: tuple[CheckRecord, ...] = (
    _R("2", "L_ij = ∂u_i/∂r_i (definition as printed) gives the A of Eq. 3",
       _kin("A", "as_printed"), lambda _: _expr("3", "A = L + Lᵀ to O(ε²)"),
       expected="differs", series=True),
    _R("3", "A = L + Lᵀ to O(ε²)", _kin("A"), series=True),
    _R("4", "A² to O(ε²)", _kin("A2"), series=True),
    _R("4", "|A|² = tr(A²)/2 to O(ε²)", _kin("|A|^2"), series=True),
    _R("after 4", "A²/|A|² in simple shear", lambda: _simple_shear_ratio()),
    _R("5", "|A| to O(ε²) (u_y > 0)", _kin("|A|"), series=True),
    _R("6", "B to O(ε²) (B_xy, B_yy, B_yz, B_zz printed; the rest zero)", _kin("B"),
       series=True),
    *(_R("after 6", label, lambda i=i, j=j: _sig()[i, j], series=True)
      for label, (i, j) in _STRESS.items()),
    _R("after 6", "tr σ/p", lambda: ex.truncate(_sig().trace()), series=True),
    _R("after 6", "tr σ/p with ∇·u = 0",
       lambda: ex.truncate(_sig().trace().subs(_incompressible_jets())), series=True),
    _R("after 6", "σ_xx − σ_yy at O(1), over p",
       lambda: (_sig()[0, 0] - _sig()[1, 1]).subs(eps, 0)),
    _R("after 6", "σ_yy − σ_zz at O(1), over p",
       lambda: (_sig()[1, 1] - _sig()[2, 2]).subs(eps, 0)),
    _R("7-8", "y-momentum balance, left side (right side g_y), v_y = −w_Z",
       lambda: mo.y_momentum(), series=True),
    _R("9", "surface condition on p at y = H(Z)",
       lambda: sp.diff(mo.leading_pressure(), y).subs(y, H), lambda _: 0, expected="differs",
       derived_label="the printed condition p_y(H) evaluated on the derived p (should be 0)"),
    _R(*_EQ10, lambda: mo.pressure(), expected="differs", series=True),
    _R("10", "derived − printed p/g_y = −2 × the printed ε² ∫_y^H term (its sign)",
       lambda: mo.pressure() - _expr(*_EQ10),
       lambda _: -2 * split_integrals(sp.expand(_expr(*_EQ10)))[1], series=True,
       source="camber"),
    _R("10", "derived p solves Eq. 7–8 with p(H) = 0 (residual to O(ε²))",
       lambda: sp.Matrix([_pressure_residual(), mo.pressure().subs(y, H)]),
       lambda _: sp.Matrix([0, 0]), series=True, source="camber"),
    _R("11", "σ_zz to O(ε)", lambda: mo.sigma_zz_leading()),
    _R("12", "z-momentum balance at O(ε), left side (= 0)", lambda: mo.z_momentum()),
    _R(*_EQ13, lambda: sp.diff(mo.z_momentum_integral(), y), lambda e: sp.diff(e, y),
       derived_label="∂_y of the derived integral (the two differ by a function of Z only, "
                     "absorbed in C(Z): C_paper = C − H H_Z)"),
    _R(*_EQ14, lambda: mo.cross_shear_from_eq13(_expr(*_EQ13))),
    _R("14", "C(Z) = 0 by regularity: 1/|C-term of μ w_y| at s → 0, α = 3/2 and 1 (0: diverges)",
       lambda: sp.Matrix([1 / sp.Abs(mo.surface_singular_term(_expr(*_EQ14), a))
                          for a in (sp.Rational(3, 2), 1)]),
       lambda e: sp.Matrix([e, e]), numeric=False),
    _R("15", "μ w (first form)", lambda: _mu_w_derived()),
    _R("15", "μ w (second form)", lambda: _mu_w_derived()),
    _R("15", "Eq. 15 as used by camber.symbolic.generated, power law",
       lambda: to_plain(cf.mu_w_in_depth_coordinate(_with_profile(_mu_w_derived(),
                                                                  cf.power_law_velocity()))),
       lambda _: cf.power_law_mu_w(),
       derived_label="Eq. 15 with u = U(1 − s^α), integrated directly", source="camber"),
    _R("15", "Eq. 15 as used by camber.symbolic.generated, f(s) = (1−s)(1+c₁s+c₂s²) (Leibniz "
       "form)",
       lambda: to_plain(_with_profile(_mu_w_derived(), U * _polynomial_shape()(1 - y / H))),
       lambda _: to_plain(cf.mu_w_eq15(cf.profile_velocity())
                          .replace(sp.Function("f"), _polynomial_shape()).doit()),
       source="camber"),
    _R("16", "v at y = H (middle form)", lambda: mo.surface_vertical_velocity()),
    _R("16", "v at y = H (right form)", lambda: mo.surface_vertical_velocity()),
    _R("after 16", "kinematic condition v|_H − H_Z w|_H (= 0)",
       lambda: mo.kinematic_condition(), lambda e: -e),
    _R(*_EQ17, lambda: mo.net_cross_flow_from_eq15(_mu_w_derived()), lambda e: -e),
    _R("17", "zero net cross-flow (right form = middle form)", lambda: _expr(*_EQ17),
       symbolic_fields=lambda: _polynomial_field()),
    _R(*_EQ18, lambda: sp.Matrix([_expr(*_EQ18).subs(s, 1), _expr(*_EQ18).subs(s, 0)]),
       lambda _: sp.Matrix([0, U])),
    _R("19", "μ w, power-law profile", lambda: cf.power_law_mu_w(),
       lambda e: to_plain(e.doit())),
    _R("20", "λ = (H_Z/H)/(U_Z/U), power-law profile", lambda: cf.power_law_height_exponent()),
    _R(*_EQ21, lambda: sp.diff(_expr(*_EQ21), Z) / _expr(*_EQ21),
       lambda _: lam * sp.diff(U, Z) / U),
    _R("22", "μ w|_{s=0} (first line)", lambda: cf.power_law_surface_mu_w(),
       lambda e: to_plain(e.doit())),
    _R("22", "μ w|_{s=0} with Eq. 20 (second line)",
       lambda: cf.surface_mu_w_eliminated(cf.power_law_surface_mu_w(),
                                          cf.power_law_height_exponent()),
       to_plain),
    # Beyond the paper.
    _R("λ[f]", "λ for u = U f(s), m = ∫s f ds/∫f ds", lambda: cf.profile_height_exponent()),
    _R("λ[f]", "λ[f] reduces to Eq. 20 for f = 1 − s^α: m",
       lambda: cf.profile_moments_of_power_law()[1]),
    _R("λ[f]", "λ[f] at m = (α+1)/(2(α+2)) equals the derived Eq. 20",
       lambda: cf.profile_height_exponent().subs(m, cf.profile_moments_of_power_law()[1]),
       lambda _: cf.power_law_height_exponent(), source="camber"),
    _R("w[f]", "μ w|_{s=0} for u = U f(s)", lambda: cf.profile_surface_mu_w(),
       lambda e: to_plain(e.doit())),
    _R("bound", "sup of λ[f] over N2 < 0", lambda: cf.height_exponent_bound()),
    _R("bound", "∂λ[f]/∂N2 (negative: λ[f] decreases with N2, so the sup is at N2 → −∞)",
       lambda: sp.diff(cf.profile_height_exponent(), N2)),
    _R("bound", "sup of λ over N2 < 0, power law",
       lambda: cf.height_exponent_bound().subs(m, cf.profile_moments_of_power_law()[1])),
    _R("inverse", "N2(λ, α), power law", lambda: cf.inverse_height_exponent("power_law")),
    _R("inverse", "N2(λ, m), any profile", lambda: cf.inverse_height_exponent("profile")),
    _R("drift", "α at which μ w|_{s=0} changes sign as N2 → 0",
       lambda: cf.drift_reversal_exponent()),
    _R("Bagnold", "λ for f = 1 − s^{3/2}: direct integration vs λ[f] with m = 5/14",
       lambda: cf.concrete_profile_height_exponent(_plain_power_law_shape(sp.Rational(3, 2)))),
    _R("Bagnold", "μ w|_{s=0} for f = 1 − s^{3/2}: direct vs general form with F0 = 3/5",
       lambda: cf.concrete_profile_surface_mu_w(_plain_power_law_shape(sp.Rational(3, 2))),
       lambda e: to_plain(e.doit())),
    _R("exponential", "λ for f = (e^{−ks} − e^{−k})/(1 − e^{−k}): direct integration vs λ[f] "
       "with m(k)",
       lambda: cf.concrete_profile_height_exponent(_exponential_shape()[0]),
       lambda _: cf.profile_height_exponent().subs(m, exponential_profile_moments()[1]),
       source="camber"),
    _R("exponential", "μ w|_{s=0} for the exponential profile: direct vs general form with F0(k)",
       lambda: cf.concrete_profile_surface_mu_w(_exponential_shape()[0]),
       lambda _: cf.profile_surface_mu_w().subs(F0, exponential_profile_moments()[0]),
       source="camber"),
)


def check_specs() -> list[CheckSpec]:
    """The rows of :data:`CHECKS` as the comparison engine runs them."""
    return [record.spec() for record in CHECKS]


def run_checks(progress: Callable[[Check], None] | None = None,
               parallel: bool | None = None) -> list[Check]:
    """Run every row of the table (~19 s of CPU); ``progress`` is called after each row.

    The rows are independent. With ``parallel`` (default: when this process may fork safely, i.e.
    it has one thread and is not itself a daemonic child, and 2 CPUs are available), the rows
    from Eq. 14
    on, which use no ε-expansion, run in a forked child while this process runs the rows before
    them, so that each shared derivation is done in one process; the rows come back in the
    table's order, equal to a serial run's. Rows the child did not deliver (it died) are run
    here.
    """
    specs = check_specs()
    split = _parallel_split(specs) if (parallel is None and _may_fork()) or parallel else None
    if split is None:
        return [_run_one(spec, progress) for spec in specs]
    ctx = multiprocessing.get_context("fork")
    results = ctx.Queue()
    child = ctx.Process(target=_run_block, args=(specs, split, len(specs), results),
                        daemon=True)
    child.start()
    rows: dict[int, Check] = {}
    try:
        for index in range(split):
            rows[index] = _run_one(specs[index], progress)
            _collect(results, rows, progress, block=False)
        while len(rows) < len(specs) and (child.is_alive() or not results.empty()):
            _collect(results, rows, progress, block=True)
    finally:
        child.join(1)
        if child.is_alive():
            child.terminate()
            child.join(5)
    for index in range(len(specs)):
        if index not in rows:
            rows[index] = _run_one(specs[index], progress)
    return [rows[index] for index in range(len(specs))]


_PARALLEL_MIN_ROWS = 8  # below this a child process costs more than it saves


def _may_fork() -> bool:
    try:
        cpus = len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return False
    return (cpus >= 2 and threading.active_count() == 1
            and not multiprocessing.current_process().daemon)


def _parallel_split(specs: list[CheckSpec]) -> int | None:
    """Index of the first row from Eq. 14 on (None: no split)."""
    if len(specs) < _PARALLEL_MIN_ROWS:
        return None
    for index, spec in enumerate(specs):
        if spec.entry.equation == "14":
            return index if 0 < index < len(specs) else None
    return None


def _run_one(spec: CheckSpec, progress: Callable[[Check], None] | None) -> Check:
    row = run_check(spec)
    if progress is not None:
        progress(row)
    return row


def _run_block(specs: list[CheckSpec], start: int, stop: int, results) -> None:
    """In the child: run rows ``start`` to ``stop`` and send each as (index, row)."""
    for index in range(start, stop):
        results.put((index, run_check(specs[index])))


def _collect(results, rows: dict[int, Check], progress, block: bool) -> None:
    """Move the rows the child has sent into ``rows`` (waiting up to 1 s for one if ``block``)."""
    while True:
        try:
            index, row = results.get(block=block, timeout=1.0 if block else None)
        except queue.Empty:
            return
        rows[index] = row
        if progress is not None:
            progress(row)
        block = False
