"""Coefficient laws of the rheology: μ(I), N1(I), N2(I) as small frozen parameter objects.

Every law is a function of the inertial number I (dimensionless) and follows one small protocol,
:class:`CoefficientLaw`: ``value(I)`` and ``derivative(I)`` (dvalue/dI), both vectorised over numpy
arrays, plus the flag ``depends_on_inertial_number``. Any object with that protocol can be passed
wherever camber accepts a law.

All arithmetic is plain (``+ - * /``), so the same methods evaluate on SymPy symbols: the symbolic
layer uses the one definition.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from camber.errors import InputError

__all__ = ["CoefficientLaw", "Constant", "LinearInI", "Saturating", "MuI", "as_law", "law_range",
           "check_second_normal_stress_difference"]


@runtime_checkable
class CoefficientLaw(Protocol):
    """What a coefficient law provides: value and derivative at the inertial number I."""

    depends_on_inertial_number: bool

    def value(self, inertial_number: Any) -> Any:  # pragma: no cover - protocol
        ...

    def derivative(self, inertial_number: Any) -> Any:  # pragma: no cover - protocol
        ...


def _check_inertial_number(inertial_number: Any) -> Any:
    """Reject negative or non-finite numeric I; leave symbolic input alone."""
    if isinstance(inertial_number, (int, float, np.ndarray, np.generic)):
        arr = np.asarray(inertial_number, dtype=float)
        if arr.size and not (arr.min() >= 0 and np.isfinite(arr.max())):
            bad = ~np.isfinite(arr) | (arr < 0)
            raise InputError("inertial_number", arr[bad].ravel()[0], "finite and >= 0")
    return inertial_number


def _check_finite(law: Any, names: tuple[str, ...]) -> None:
    """InputError for the first of the parameters ``names`` of ``law`` that is not finite."""
    for name in names:
        if not np.isfinite(getattr(law, name)):
            raise InputError(name, getattr(law, name), "a finite number")


class _SaturatingForm:
    """value and derivative of the saturating form c(I) = low + (high − low) I/(scale + I),
    shared by the laws written in it (:class:`Saturating`, :class:`MuI`); a law gives its
    (low, high, scale) by :meth:`_form`. Plain arithmetic: numbers, arrays or SymPy symbols."""

    depends_on_inertial_number = True

    def _form(self) -> tuple[Any, Any, Any]:  # pragma: no cover - given by each law
        raise NotImplementedError

    def value(self, inertial_number: Any) -> Any:
        """c(I) (dimensionless); I >= 0 (I = inf gives the high limit)."""
        _check_inertial_number(inertial_number)
        low, high, scale = self._form()
        return low + (high - low) * inertial_number / (scale + inertial_number)

    def derivative(self, inertial_number: Any) -> Any:
        """dc/dI = (high − low) scale / (scale + I)²."""
        _check_inertial_number(inertial_number)
        low, high, scale = self._form()
        return (high - low) * scale / (scale + inertial_number) ** 2

    def __call__(self, inertial_number: Any) -> Any:
        return self.value(inertial_number)


@dataclass(frozen=True)
class Constant:
    """A law that does not depend on I: μ, N1 or N2 = ``value``.

    Examples
    --------
    >>> Constant(-0.1).value(np.array([0.1, 0.5]))
    array([-0.1, -0.1])
    """

    value_: float

    depends_on_inertial_number = False

    def __init__(self, value: float):
        if not np.isfinite(value):
            raise InputError("value", value, "a finite number")
        object.__setattr__(self, "value_", float(value))

    def value(self, inertial_number: Any = None) -> Any:
        if inertial_number is None or not isinstance(inertial_number, np.ndarray):
            return self.value_
        return np.full(np.shape(inertial_number), self.value_)

    def derivative(self, inertial_number: Any = None) -> Any:
        if inertial_number is None or not isinstance(inertial_number, np.ndarray):
            return 0.0
        return np.zeros(np.shape(inertial_number))

    __call__ = value


@dataclass(frozen=True)
class LinearInI:
    """A law linear in the inertial number: ``a + b I`` (for N1(I), N2(I)).

    Examples
    --------
    >>> LinearInI(-0.05, -0.2).value(0.5)
    -0.15000000000000002
    """

    a: float
    b: float

    depends_on_inertial_number = True

    def __post_init__(self):
        _check_finite(self, ("a", "b"))

    def value(self, inertial_number: Any) -> Any:
        _check_inertial_number(inertial_number)
        return self.a + self.b * inertial_number

    def derivative(self, inertial_number: Any) -> Any:
        if isinstance(inertial_number, np.ndarray):
            return np.full(np.shape(inertial_number), float(self.b))
        return self.b

    __call__ = value


@dataclass(frozen=True)
class Saturating(_SaturatingForm):
    """A law saturating in the inertial number: c_0 + (c_∞ − c_0)/(I_c/I + 1).

    Written as c_0 + (c_∞ − c_0) I/(I_c + I) (finite at I = 0, → c_∞ as I → ∞), the form of μ(I)
    (Jop, Forterre & Pouliquen 2006) for φ(I), N1(I) or N2(I).

    Examples
    --------
    >>> Saturating(-0.1, -0.3, 0.5).value(0.5)
    -0.2
    """

    c_0: float
    c_inf: float
    i_c: float

    def __post_init__(self):
        _check_finite(self, ("c_0", "c_inf", "i_c"))
        if not self.i_c > 0:
            raise InputError("i_c", self.i_c, "i_c > 0")

    def _form(self) -> tuple[Any, Any, Any]:
        """(c_0, c_∞, I_c): c(I) = c_0 + (c_∞ − c_0) I/(I_c + I),
        dc/dI = (c_∞ − c_0) I_c/(I_c + I)²."""
        return self.c_0, self.c_inf, self.i_c


@dataclass(frozen=True)
class MuI(_SaturatingForm):
    """The μ(I) friction law of Jop, Forterre & Pouliquen (2006, Nature 441:727; docs/theory).

    μ(I) = μ_s + (μ_2 − μ_s) / (I_0/I + 1), written here as μ_s + (μ_2 − μ_s) I/(I_0 + I),
    which is the same and finite at I = 0 (μ(0) = μ_s) and as I → ∞ (μ → μ_2).

    Parameters
    ----------
    mu_s, mu_2
        Static and limiting friction coefficients (dimensionless), 0 <= mu_s < mu_2.
    i_0
        Inertial-number scale (dimensionless), > 0.

    Examples
    --------
    >>> law = MuI(mu_s=0.38, mu_2=0.64, i_0=0.28)
    >>> float(law.value(0.28))  # halfway between mu_s and mu_2 at I = I_0
    0.51
    >>> round(float(law.inverse(0.51)), 12)
    0.28
    """

    mu_s: float
    mu_2: float
    i_0: float

    def __post_init__(self):
        _check_finite(self, ("mu_s", "mu_2", "i_0"))
        if self.mu_s < 0:
            raise InputError("mu_s", self.mu_s, "mu_s >= 0")
        if not self.mu_2 > self.mu_s:
            raise InputError("mu_2", self.mu_2, f"mu_2 > mu_s = {self.mu_s}")
        if not self.i_0 > 0:
            raise InputError("i_0", self.i_0, "i_0 > 0")

    def _form(self) -> tuple[Any, Any, Any]:
        """(μ_s, μ_2, I_0): μ(I) for I >= 0 (I = inf gives μ_2), dμ/dI = (μ_2 − μ_s) I_0/(I_0 + I)²
        (dimensionless)."""
        return self.mu_s, self.mu_2, self.i_0

    def inverse(self, friction: Any) -> Any:
        """I(μ) = I_0 (μ − μ_s)/(μ_2 − μ), defined only for μ_s <= μ < μ_2.

        Raises
        ------
        InputError
            If any μ lies outside [μ_s, μ_2): there is no inertial number with that friction.
        """
        mu = np.asarray(friction, dtype=float)
        bad = ~np.isfinite(mu) | (mu < self.mu_s) | (mu >= self.mu_2)
        if np.any(bad):
            raise InputError(
                "friction", mu[bad].ravel()[0] if mu.ndim else float(mu),
                f"mu_s <= mu < mu_2, i.e. [{self.mu_s:.6g}, {self.mu_2:.6g}) for this law",
            )
        result = self.i_0 * (mu - self.mu_s) / (self.mu_2 - mu)
        return float(result) if result.ndim == 0 else result

    friction = _SaturatingForm.value

    @classmethod
    def from_angles(cls, static_angle_deg: float, limiting_angle_deg: float, i_0: float) -> MuI:
        """μ_s = tan(ζ_s), μ_2 = tan(ζ_2) from angles in degrees."""
        return cls(float(np.tan(np.radians(static_angle_deg))),
                   float(np.tan(np.radians(limiting_angle_deg))), float(i_0))


def as_law(law: Any, name: str) -> Any:
    """Accept a law object, or a plain number (made a :class:`Constant`)."""
    if isinstance(law, (int, float, np.floating, np.integer)) and not isinstance(law, bool):
        if not np.isfinite(law):  # named here: Constant alone would call it "value"
            raise InputError(name, float(law), "a finite number")
        return Constant(float(law))
    if not (hasattr(law, "value") and hasattr(law, "derivative")):
        raise InputError(name, law, "a number or a coefficient law with value(I) and derivative(I)")
    return law


def law_range(law: Any, samples: int = 201) -> tuple[float, float]:
    """(min, max) of a coefficient law on 0 <= I <= 1.

    Exact for a constant, a law linear in I and a saturating law (monotone: the ends); any other
    law is sampled at ``samples`` points.
    """
    if not law.depends_on_inertial_number:
        v = float(law.value(0.0))
        return v, v
    if isinstance(law, LinearInI | Saturating):
        ends = (float(law.value(0.0)), float(law.value(1.0)))
        return min(ends), max(ends)
    values = np.asarray(law.value(np.linspace(0.0, 1.0, samples)), dtype=float)
    return float(np.min(values)), float(np.max(values))


def check_second_normal_stress_difference(law: Any,
                                          field_name: str = "second_normal_stress_difference"
                                          ) -> None:
    """The one domain check of N2 every model shares: finite, N2(I) < 1 on 0 <= I <= 1.

    The leading-order pressure p = ρ g cos θ (H − y)/(1 − N2) (McElwaine, Takagi & Huppert 2012,
    Eq. 10–11) needs 1 − N2 > 0. ``law`` is a number or a coefficient law; the InputError names
    ``field_name``. Each model adds its own limit where its problem is built.
    """
    try:
        low, high = law_range(as_law(law, field_name))
    except InputError as exc:  # a non-finite number: Constant refuses it
        raise InputError(field_name, law, exc.allowed) from None
    if not (np.isfinite(low) and np.isfinite(high) and high < 1):
        shown = law if isinstance(law, int | float) else (
            law.value_ if isinstance(law, Constant) else law)
        raise InputError(field_name, shown, "N2 < 1 at every 0 <= I <= 1 (the leading-order "
                         "pressure p = rho g cos(theta) (H - y)/(1 - N2) needs 1 - N2 > 0)"
                         + ("" if low == high else f"; it reaches {high:.6g}"))
