"""The paper's printed right-hand sides, transcribed once as SymPy data, with equation numbers.

Source: McElwaine, Takagi & Huppert (2012), Surface curvature of steady granular flows,
Granular Matter 14, 229–234, doi:10.1007/s10035-012-0339-y, §2. Each entry is the expression
as printed (a misprint stays a misprint; the ``note`` says what looks wrong and what the
derivation gives instead). Subscripts y and Z are
partial derivatives; Eq. 3–6 and the σ list are written in the jet symbols u_y, u_Z, v_y, ... of
:mod:`camber.symbolic.symbols`, the later equations in the functions u(y, Z), w(y, Z), p(y, Z),
H(Z), U(Z). Where the paper integrates over y with y also a limit, the integration variable is
written y′ here. Entries with ``source`` other than ``"paper"`` are statements beyond the paper
(docs/theory/model.md, "What camber adds beyond the paper"; docs/references.md, "The paper")
that camber checks the same way.

Nothing here is used to compute anything: :mod:`camber.symbolic.verification` compares these
expressions with the ones derived from Eq. 1.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from camber.citation import PAPER
from camber.symbolic.symbols import (
    F0,
    JETS,
    N1,
    N2,
    C,
    H,
    U,
    Z,
    alpha,
    eps,
    g_y,
    lam,
    m,
    mu,
    p,
    s,
    u,
    w,
    y,
)

__all__ = ["PrintedEquation", "printed_equations", "printed", "PAPER", "y_prime"]

y_prime = sp.Symbol("y'", real=True)


@dataclass(frozen=True)
class PrintedEquation:
    """One printed expression: equation number, what it is, the expression, source and note."""

    equation: str
    quantity: str
    expression: sp.Basic
    source: str = "paper"
    note: str = ""


def _jets() -> dict[str, sp.Symbol]:
    return {sym.name: sym for sym in JETS.values()}


@cache
def printed_equations() -> tuple[PrintedEquation, ...]:
    """All transcribed expressions, in the order of the paper."""
    j = _jets()
    u_y, u_Z, u_yy, u_yZ = j["u_y"], j["u_Z"], j["u_yy"], j["u_yZ"]
    v_, v_y = j["v"], j["v_y"]
    w_, w_y, w_Z = j["w"], j["w_y"], j["w_Z"]
    e = eps
    H_Z, U_Z = sp.diff(H, Z), sp.diff(U, Z)
    fu_y, fu_Z, fw_y, fw_Z = u.diff(y), u.diff(Z), w.diff(y), w.diff(Z)
    rows: list[PrintedEquation] = []

    def add(equation, quantity, expression, source="paper", note=""):
        rows.append(PrintedEquation(equation, quantity, expression, source, note))

    # §2, definition of L (before Eq. 1).
    add("2", "L_ij = ∂u_i/∂r_i (definition as printed) gives the A of Eq. 3",
        sp.Matrix([[0, u_y, e * u_Z], [u_y, 2 * e**2 * v_y, e * w_y],
                   [e * u_Z, e * w_y, 2 * e**2 * w_Z]]),
        note="Typo: the index j does not appear. Taken literally, L_ij = ∂u_i/∂r_i makes every "
             "column of L the same diagonal derivative, and A is not Eq. 3. camber uses "
             "L_ij = ∂u_i/∂r_j (docs/theory/model.md, Conventions), which gives Eq. 3 (row '3').")
    # Eq. 3.
    add("3", "A = L + Lᵀ to O(ε²)",
        sp.Matrix([[0, u_y, e * u_Z], [u_y, 2 * e**2 * v_y, e * w_y],
                   [e * u_Z, e * w_y, 2 * e**2 * w_Z]]))
    # Eq. 4 (A² is printed just above the label (4) of |A|²).
    add("4", "A² to O(ε²)",
        sp.Matrix([[u_y**2 + e**2 * u_Z**2, 2 * e**2 * u_y * v_y + e**2 * u_Z * w_y,
                    e * u_y * w_y],
                   [2 * e**2 * u_y * v_y + e**2 * u_Z * w_y, u_y**2 + e**2 * w_y**2,
                    e * u_y * u_Z],
                   [e * u_y * w_y, e * u_y * u_Z, e**2 * u_Z**2 + e**2 * w_y**2]]))
    add("4", "|A|² = tr(A²)/2 to O(ε²)", u_y**2 + e**2 * u_Z**2 + e**2 * w_y**2)
    add("after 4", "A²/|A|² in simple shear", sp.diag(1, 1, 0))
    # Eq. 5.
    add("5", "|A| to O(ε²) (u_y > 0)", u_y + e**2 / 2 * (u_Z**2 + w_y**2) / u_y)
    # Eq. 6: "The non-zero components of B are then" (the others are zero to O(ε²)).
    b_xy = e**2 * (v_ * u_yy + w_ * u_yZ + v_y * u_y + u_Z * w_y)
    add("6", "B to O(ε²) (B_xy, B_yy, B_yz, B_zz printed; the rest zero)",
        sp.Matrix([[0, b_xy, 0], [b_xy, 2 * u_y**2 + 2 * e**2 * w_y**2, 2 * e * u_y * u_Z],
                   [0, 2 * e * u_y * u_Z, 2 * e**2 * u_Z**2]]))
    # The stress list after Eq. 6.
    add("after 6", "σ_xx/p", -1 + N1 + N2 - e**2 * (N1 + N2) * w_y**2 / u_y**2)
    add("after 6", "σ_yy/p", -1 + N2 + e**2 * 2 * mu * v_y / u_y - e**2 * N2 * u_Z**2 / u_y**2)
    add("after 6", "σ_zz/p", -1 + 2 * e**2 * mu * w_Z / u_y + e**2 * (N1 + N2) * w_y**2 / u_y**2
        + e**2 * N2 * u_Z**2 / u_y**2)
    add("after 6", "σ_xy/p",
        mu + e**2 / 2 * (3 * N1 + 4 * N2) * v_y / u_y
        + e**2 / 2 * ((N1 + 2 * N2) * u_Z * w_y / u_y**2 - mu * (u_Z**2 + w_y**2) / u_y**2
                      - N1 * (v_ * u_yy + w_ * u_yZ) / u_y**2))
    add("after 6", "σ_yz/p", e * mu * w_y / u_y + e * N2 * u_Z / u_y)
    add("after 6", "σ_xz/p", e * (N1 + N2) * w_y / u_y + e * mu * u_Z / u_y)
    add("after 6", "tr σ/p", -3 + N1 + 2 * N2 + 2 * e**2 * mu * (v_y + w_Z) / u_y,
        note="Printed as 'Γσ/p' in the text file (an extraction artefact for Tr σ/p).")
    add("after 6", "tr σ/p with ∇·u = 0", -3 + N1 + 2 * N2)
    add("after 6", "σ_xx − σ_yy at O(1), over p", N1)
    add("after 6", "σ_yy − σ_zz at O(1), over p", N2)
    # Eq. 7–8: the y-momentum balance (left side; the right side is g_y).
    big_x = 2 * mu * fw_Z / fu_y + N2 * fu_Z**2 / fu_y**2
    big_y = mu * fw_y / fu_y + N2 * fu_Z / fu_y
    add("7-8", "y-momentum balance, left side (right side g_y), v_y = −w_Z",
        sp.diff(-p * (1 - N2) - p * e**2 * big_x, y) + e**2 * sp.diff(p * big_y, Z),
        note="The paper's g_y is ρ g cos θ > 0 (with g_y the y-component of g, Eq. 10 would "
             "give p < 0).")
    # Eq. 9.
    add("9", "surface condition on p at y = H(Z)", sp.diff(p, y).subs(y, H),
        note="Printed 'p_y(y = H(Z), Z)) = 0' (with an unbalanced parenthesis). The text before "
             "Eq. 7 and the solution Eq. 10 use p = 0 at y = H (zero stress); p_y = −g_y/(1−N2) "
             "≠ 0 there. Probably a misprint or extraction error for p(y = H(Z), Z) = 0.")
    # Eq. 10.
    p0_prime = (H - y_prime) / (1 - N2)
    integrand = sp.diff(p0_prime / (1 - N2) * big_y.subs(y, y_prime), Z)
    add("10", "p/g_y to O(ε²)",
        (H - y) / (1 - N2) - e**2 * (H - y) / (1 - N2)**2 * big_x
        + e**2 * sp.Integral(integrand, (y_prime, y, H)),
        note="The integration variable is written y′ (the paper writes y inside ∫_y^H). The "
             "sign of the last term: integrating Eq. 7–8 from y to H with p(H) = 0 gives "
             "−ε² ∫_y^H [...]_Z dy′. The O(ε²) pressure is not used later (Eq. 11 needs σ_zz to "
             "O(ε) only), so Eq. 11–22 are unaffected.")
    # Eq. 11.
    add("11", "σ_zz to O(ε)", -g_y * (H - y) / (1 - N2))
    # Eq. 12.
    add("12", "z-momentum balance at O(ε), left side (= 0)",
        sp.diff(-g_y * (H - y) / (1 - N2), Z) + g_y * sp.diff((H - y) / (1 - N2) * big_y, y))
    # Eq. 13.
    add("13", "y-integral of Eq. 12 × (1 − N2)/g_y (= 0)", (H - y) * (H_Z + big_y) + C)
    # Eq. 14.
    add("14", "μ w_y", -fu_y * H_Z - N2 * fu_Z - fu_y / (H - y) * C)
    add("14", "C(Z) = 0 by regularity: 1/|C-term of μ w_y| at s → 0, α = 3/2 and 1 (0: diverges)",
        sp.S.Zero,
        note="The paper argues that u_Z and w_Z are finite only if C(Z) = 0. Checked: the "
             "C-term of μ w_y diverges at s → 0 for the Bagnold (α = 3/2) and linear (α = 1) "
             "profiles.")
    # Eq. 15.
    add("15", "μ w (first form)", -u * H_Z - N2 * sp.Integral(u.diff(Z).subs(y, y_prime),
                                                              (y_prime, 0, y)))
    add("15", "μ w (second form)", -u * H_Z - N2 * sp.diff(
        sp.Integral(u.subs(y, y_prime), (y_prime, 0, y)), Z))
    # Eq. 16.
    add("16", "v at y = H (middle form)", -sp.Integral(fw_Z, (y, 0, H)))
    add("16", "v at y = H (right form)",
        -sp.diff(sp.Integral(w, (y, 0, H)), Z) + H_Z * w.subs(y, H))
    add("after 16", "kinematic condition v|_H − H_Z w|_H (= 0)",
        sp.diff(sp.Integral(w, (y, 0, H)), Z),
        note="Printed as [∫₀^H w dy]_Z = 0; the derived left side is −[∫₀^H w dy]_Z, so the "
             "row compares it with minus the printed expression.")
    # Eq. 17.
    add("17", "zero net cross-flow (middle form)",
        sp.Integral(u * H_Z + N2 * sp.Integral(u.diff(Z).subs(y, y_prime), (y_prime, 0, y)),
                    (y, 0, H)),
        note="Printed as ∫₀^H w dy = ∫₀^H [u H_Z + N2 ∫₀^y u_Z dy] dy: by Eq. 15 the right side "
             "is −μ ∫₀^H w dy, so the equality holds only because both vanish; the row compares "
             "μ ∫₀^H w dy with minus the printed integral.")
    add("17", "zero net cross-flow (right form = middle form)",
        sp.Integral(u * H_Z + N2 * (H - y) * u.diff(Z), (y, 0, H)))
    # Eq. 18–22.
    add("18", "u = U(Z)(1 − s^α): no slip at s = 1 and u = U at s = 0", U * (1 - s**alpha))
    hu_z = sp.diff(H * U, Z)
    add("19", "μ w, power-law profile",
        -(1 - N2) * (1 - s**alpha) * U * H_Z
        - N2 / (1 + alpha) * (alpha * (1 - s) * hu_z
                              - s * (1 - s**alpha) * (H * U_Z - alpha * U * H_Z)))
    add("20", "λ = (H_Z/H)/(U_Z/U), power-law profile",
        -N2 / 2 * (1 + alpha) / (2 + alpha - N2))
    h0, u0 = sp.symbols("H_0 U_0", positive=True)
    add("21", "H = H0 (U/U0)^λ solves H_Z/H = λ U_Z/U", h0 * (U / u0) ** lam)
    add("22", "μ w|_{s=0} (first line)", -(1 - N2) * U * H_Z - N2 * alpha / (1 + alpha) * hu_z)
    add("22", "μ w|_{s=0} with Eq. 20 (second line)",
        -N2 / 2 * H * U_Z * (1 / (2 + alpha - N2) + (alpha - 1) / (alpha + 1)))
    # Beyond the paper.
    add("λ[f]", "λ for u = U f(s), m = ∫s f ds/∫f ds", -N2 * m / (1 - N2 * (1 - 2 * m)),
        source="camber (docs/theory/model.md)")
    add("λ[f]", "λ[f] reduces to Eq. 20 for f = 1 − s^α: m", (alpha + 1) / (2 * (alpha + 2)),
        source="camber (docs/theory/model.md)")
    add("w[f]", "μ w|_{s=0} for u = U f(s)", -(1 - N2) * U * H_Z - N2 * F0 * hu_z,
        source="camber (docs/theory/model.md)")
    add("bound", "sup of λ[f] over N2 < 0", m / (1 - 2 * m),
        source="camber (docs/theory/model.md)")
    add("bound", "∂λ[f]/∂N2 (negative: λ[f] decreases with N2, so the sup is at N2 → −∞)",
        -m / (1 - N2 * (1 - 2 * m))**2, source="camber")
    add("bound", "sup of λ over N2 < 0, power law", (1 + alpha) / 2,
        source="camber (docs/theory/model.md)")
    add("inverse", "N2(λ, α), power law", lam * (2 + alpha) / (lam - (1 + alpha) / 2),
        source="camber (docs/theory/model.md)")
    add("inverse", "N2(λ, m), any profile", -lam / (m - lam * (1 - 2 * m)), source="camber")
    add("drift", "α at which μ w|_{s=0} changes sign as N2 → 0", sp.sqrt(2) - 1,
        source="docs/references.md, The paper [D]")
    add("Bagnold", "λ for f = 1 − s^{3/2}: direct integration vs λ[f] with m = 5/14",
        -N2 * sp.Rational(5, 14) / (1 - N2 * (1 - 2 * sp.Rational(5, 14))), source="camber")
    add("Bagnold", "μ w|_{s=0} for f = 1 − s^{3/2}: direct vs general form with F0 = 3/5",
        -(1 - N2) * U * H_Z - N2 * sp.Rational(3, 5) * hu_z, source="camber")
    return tuple(rows)


def printed(equation: str, quantity: str) -> PrintedEquation:
    """The entry with this equation number and quantity."""
    for row in printed_equations():
        if row.equation == equation and row.quantity == quantity:
            return row
    raise KeyError((equation, quantity))
