"""Constitutive laws behind one interface: ``law.stress(velocity_gradient, pressure,
convected_strain_rate=None)`` -> σ (Pa), with ``velocity_gradient[..., i, j] = ∂u_i/∂r_j``.

- :class:`GranularSecondOrderFluid` — paper Eq. 1 (with μ(I) and N1 = N2 = 0 it is the μ(I) law
  of Jop, Forterre & Pouliquen 2006; ``pressure`` is the paper's p, *not* −tr σ/3).
- :class:`SecondOrderFluid` — the classical Rivlin–Ericksen second-order fluid
  σ = −P 1 + η A + α1 A² + α2 B (``pressure`` is P).
- :class:`NewtonianFluid` — σ = −P 1 + η A.

``convected_strain_rate`` is (u·∇)A (s⁻²); ``None`` means (u·∇)A = 0, which holds in any
rectilinear flow u = (u(y, z), 0, 0) and in homogeneous flows. Each law also gives its
viscometric functions in simple shear (shear stress and the two normal stress differences, Pa) and
their derivatives with respect to the shear rate: what a rectilinear-flow solver needs, without
ever branching on the law's type.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from camber.errors import InputError
from camber.rheology import closure
from camber.rheology.coefficients import Constant, as_law
from camber.rheology.fast_kernel import granular_stress_chunked
from camber.rheology.state import inertial_number
from camber.rheology.validation import (
    TRACE_TOLERANCE,
    check_convected,
    check_pressure,
    check_shear_rate,
    check_velocity_gradient,
)

__all__ = ["GranularSecondOrderFluid", "SecondOrderFluid", "NewtonianFluid", "Viscometric"]


class Viscometric(NamedTuple):
    """Stresses of a law in simple shear u = (γ̇ y, 0, 0), all in Pa."""

    shear_stress: Any  # σxy
    first_normal_stress_difference: Any  # σxx − σyy
    second_normal_stress_difference: Any  # σyy − σzz


class _KinematicsMixin:
    """A, |A|, B from L (s⁻¹, s⁻¹, s⁻²), shared by all laws."""

    trace_tolerance: float

    def strain_rate(self, velocity_gradient: Any) -> np.ndarray:
        """A = L + Lᵀ (s⁻¹)."""
        return closure.strain_rate_tensor(check_velocity_gradient(velocity_gradient,
                                                                  self.trace_tolerance))

    def shear_rate(self, velocity_gradient: Any) -> np.ndarray:
        """|A| = sqrt(tr(A²)/2) (s⁻¹)."""
        return closure.shear_rate(self.strain_rate(velocity_gradient))

    def rivlin_ericksen_2(self, velocity_gradient: Any, convected_strain_rate: Any = None
                          ) -> np.ndarray:
        """B = (u·∇)A + LᵀA + AL (s⁻²)."""
        lg = check_velocity_gradient(velocity_gradient, self.trace_tolerance)
        c = check_convected(convected_strain_rate, lg.shape)
        a = closure.strain_rate_tensor(lg)
        return closure.second_rivlin_ericksen_tensor(lg, a, 0.0 if c is None else c)

    def _prepare(self, velocity_gradient, pressure, convected_strain_rate):
        lg = check_velocity_gradient(velocity_gradient, self.trace_tolerance)
        lead = lg.shape[:-2]
        p = check_pressure(pressure, lead)
        c = check_convected(convected_strain_rate, lg.shape)
        return lg, p, c, lead


def _positive_or_none(name: str, value: float | None) -> float | None:
    if value is None:
        return None
    if not (np.isfinite(value) and value > 0):
        raise InputError(name, value, "a finite number > 0")
    return float(value)


@dataclass(frozen=True)
class GranularSecondOrderFluid(_KinematicsMixin):
    """The second-order granular fluid of McElwaine, Takagi & Huppert (2012), Eq. 1:

    σ = p [−1 + μ A/|A| + (N1 + N2) A²/|A|² − ½ N1 B/|A|²]

    with μ, N1, N2 coefficient laws of I = d |A| / sqrt(p/ρ_s) (or numbers, made constants).

    Parameters
    ----------
    friction, first_normal_stress_difference, second_normal_stress_difference
        Coefficient laws (:mod:`camber.rheology.coefficients`) or numbers. N1, N2 default to 0.
    grain_diameter
        d (m); required when a law depends on I.
    grain_density
        ρ_s (kg m⁻³); required when a law depends on I.
    shear_rate_regularisation
        δ (s⁻¹). ``None`` (default): |A| = 0 raises. δ > 0: |A| is replaced by
        sqrt(|A|² + δ²) everywhere in Eq. 1 and in I.

    Examples
    --------
    >>> law = GranularSecondOrderFluid(friction=0.5, first_normal_stress_difference=-0.1,
    ...                                second_normal_stress_difference=-0.05)
    >>> L = np.zeros((3, 3)); L[0, 1] = 2.0          # simple shear, γ̇ = 2 s⁻¹
    >>> s = law.stress(L, pressure=100.0)
    >>> [round(float(v), 12) for v in (s[0, 0] - s[1, 1], s[1, 1] - s[2, 2], s[0, 1])]
    [-10.0, -5.0, 50.0]
    """

    friction: Any
    first_normal_stress_difference: Any = field(default_factory=lambda: Constant(0.0))
    second_normal_stress_difference: Any = field(default_factory=lambda: Constant(0.0))
    grain_diameter: float | None = None
    grain_density: float | None = None
    shear_rate_regularisation: float | None = None
    trace_tolerance: float = TRACE_TOLERANCE

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "friction", as_law(self.friction, "friction"))
        set_(self, "first_normal_stress_difference",
             as_law(self.first_normal_stress_difference, "first_normal_stress_difference"))
        set_(self, "second_normal_stress_difference",
             as_law(self.second_normal_stress_difference, "second_normal_stress_difference"))
        set_(self, "grain_diameter", _positive_or_none("grain_diameter", self.grain_diameter))
        set_(self, "grain_density", _positive_or_none("grain_density", self.grain_density))
        set_(self, "shear_rate_regularisation",
             _positive_or_none("shear_rate_regularisation", self.shear_rate_regularisation))
        if self.depends_on_inertial_number and (self.grain_diameter is None
                                                or self.grain_density is None):
            missing = "grain_diameter" if self.grain_diameter is None else "grain_density"
            raise InputError(missing, None,
                             "a value (m or kg/m^3): a coefficient law depends on I")

    @property
    def depends_on_inertial_number(self) -> bool:
        return any(getattr(law, "depends_on_inertial_number", True) for law in (
            self.friction, self.first_normal_stress_difference,
            self.second_normal_stress_difference))

    # --- scalar parts -------------------------------------------------------------------
    def inertial_number(self, shear_rate: Any, pressure: Any) -> Any:
        """I = d |A| / sqrt(p/ρ_s) (dimensionless)."""
        if self.grain_diameter is None or self.grain_density is None:
            raise InputError("grain_diameter", self.grain_diameter,
                             "set grain_diameter and grain_density to compute I")
        return inertial_number(shear_rate, pressure, self.grain_diameter, self.grain_density)

    def coefficients(self, shear_rate: Any, pressure: Any) -> tuple[Any, Any, Any]:
        """(μ, N1, N2) at the given |A| (s⁻¹, already regularised) and p (Pa).

        Where p = 0 the stress vanishes whatever the coefficients; they are evaluated at I = 0
        there (a placeholder that keeps the arithmetic finite).
        """
        return self._coefficients_unchecked(np.asarray(shear_rate, dtype=float),
                                            np.asarray(pressure, dtype=float))

    def _coefficients_unchecked(self, shear_rate: np.ndarray, pressure: np.ndarray):
        if self.depends_on_inertial_number:
            with np.errstate(divide="ignore", invalid="ignore"):
                i = (self.grain_diameter * np.sqrt(self.grain_density)) * shear_rate / np.sqrt(
                    pressure)
            if not np.all(pressure):
                i = np.where(pressure > 0, i, 0.0)
        else:
            i = np.zeros(np.broadcast_shapes(np.shape(shear_rate), np.shape(pressure)))
        return (self.friction.value(i), self.first_normal_stress_difference.value(i),
                self.second_normal_stress_difference.value(i))

    # --- the stress ---------------------------------------------------------------------
    def stress(self, velocity_gradient: Any, pressure: Any, convected_strain_rate: Any = None
               ) -> np.ndarray:
        """σ of Eq. 1 (Pa), shape (..., 3, 3); fast chunked kernel (see :meth:`stress_reference`).

        ``pressure`` p (Pa) is a scalar or has the leading shape of ``velocity_gradient``.
        """
        lg = np.asarray(velocity_gradient, dtype=float)
        if lg.ndim < 2 or lg.shape[-2:] != (3, 3):
            check_velocity_gradient(lg)  # raises the shape error
        lead = lg.shape[:-2]
        p = check_pressure(pressure, lead)
        c = check_convected(convected_strain_rate, lg.shape)
        n = int(np.prod(lead, dtype=int))
        out = granular_stress_chunked(
            np.ascontiguousarray(lg).reshape(n, 3, 3), np.ascontiguousarray(p).reshape(n),
            None if c is None else np.ascontiguousarray(c).reshape(n, 3, 3),
            self._coefficients_unchecked, self.shear_rate_regularisation, self.trace_tolerance,
            lead)
        return out.reshape(lg.shape)

    def stress_reference(self, velocity_gradient: Any, pressure: Any,
                         convected_strain_rate: Any = None) -> np.ndarray:
        """σ of Eq. 1 (Pa) by plain broadcasting of :mod:`camber.rheology.closure`."""
        lg, p, c, _ = self._prepare(velocity_gradient, pressure, convected_strain_rate)
        a = closure.strain_rate_tensor(lg)
        g = check_shear_rate(closure.shear_rate(a), self.shear_rate_regularisation)
        b = closure.second_rivlin_ericksen_tensor(lg, a, 0.0 if c is None else c)
        mu, n1, n2 = self.coefficients(g, p)
        return closure.granular_second_order_stress(a, b, g, p, mu, n1, n2)

    def viscometric(self, shear_rate: Any, pressure: Any) -> Viscometric:
        """Simple shear at γ̇ (s⁻¹) and p (Pa): (μ p, N1 p, N2 p) in Pa."""
        g = np.asarray(shear_rate, dtype=float)
        p = np.asarray(pressure, dtype=float)
        if self.shear_rate_regularisation:
            g = np.sqrt(g**2 + self.shear_rate_regularisation**2)
        mu, n1, n2 = self.coefficients(g, p)
        return Viscometric(mu * p, n1 * p, n2 * p)

    def viscometric_derivative(self, shear_rate: Any, pressure: Any) -> Viscometric:
        """d/dγ̇ of :meth:`viscometric` at fixed p (Pa s): p × dcoefficient/dI × dI/dγ̇."""
        g = np.asarray(shear_rate, dtype=float)
        p = np.asarray(pressure, dtype=float)
        delta = self.shear_rate_regularisation or 0.0
        g_eff = np.sqrt(g**2 + delta**2)
        if not self.depends_on_inertial_number:
            zero = np.zeros(np.broadcast_shapes(g.shape, p.shape))
            return Viscometric(zero, zero, zero)
        with np.errstate(divide="ignore", invalid="ignore"):
            scale = np.where(p > 0, self.grain_diameter / np.sqrt(p / self.grain_density), 0.0)
            dgeff_dg = np.where(g_eff > 0, g / g_eff, 0.0)
        i = scale * g_eff
        di = scale * dgeff_dg
        return Viscometric(
            p * self.friction.derivative(i) * di,
            p * self.first_normal_stress_difference.derivative(i) * di,
            p * self.second_normal_stress_difference.derivative(i) * di,
        )


    def viscometric_pressure_derivative(self, shear_rate: Any, pressure: Any) -> Viscometric:
        """∂/∂p of :meth:`viscometric` at fixed γ̇ (dimensionless).

        Each viscometric stress is p c(I) with I = d γ̇_δ (ρ_s/p)^½, so ∂(p c)/∂p = c − ½ I c'(I)
        (c = μ, N1, N2). Where p = 0 the coefficients are taken at I = 0 (as in
        :meth:`coefficients`).
        """
        g = np.asarray(shear_rate, dtype=float)
        p = np.asarray(pressure, dtype=float)
        if self.shear_rate_regularisation:
            g = np.sqrt(g**2 + self.shear_rate_regularisation**2)
        mu, n1, n2 = self.coefficients(g, p)
        if not self.depends_on_inertial_number:
            shape = np.broadcast_shapes(g.shape, p.shape)
            return Viscometric(*(np.broadcast_to(np.asarray(c, dtype=float), shape).copy()
                                 for c in (mu, n1, n2)))
        with np.errstate(divide="ignore", invalid="ignore"):
            i = np.where(p > 0, self.grain_diameter * g / np.sqrt(np.where(p > 0, p, 1.0)
                                                                 / self.grain_density), 0.0)
        half_i = 0.5 * i
        return Viscometric(mu - half_i * self.friction.derivative(i),
                           n1 - half_i * self.first_normal_stress_difference.derivative(i),
                           n2 - half_i * self.second_normal_stress_difference.derivative(i))


def _finite(name: str, value: float) -> float:
    if not np.isfinite(value):
        raise InputError(name, value, "a finite number")
    return float(value)


@dataclass(frozen=True)
class SecondOrderFluid(_KinematicsMixin):
    """Classical second-order fluid σ = −P 1 + η A + α1 A² + α2 B (Rivlin & Ericksen 1955).

    η (Pa s) > 0, α1 and α2 (Pa s²). Simple shear: N1 = −2 α2 γ̇², N2 = (α1 + 2 α2) γ̇²
    (differences σxx − σyy and σyy − σzz, Pa). ``pressure`` is P (Pa).
    """

    viscosity: float
    alpha_1: float = 0.0
    alpha_2: float = 0.0
    trace_tolerance: float = TRACE_TOLERANCE

    def __post_init__(self):
        if not (np.isfinite(self.viscosity) and self.viscosity > 0):
            raise InputError("viscosity", self.viscosity, "a finite number > 0 (Pa s)")
        _finite("alpha_1", self.alpha_1)
        _finite("alpha_2", self.alpha_2)

    def stress(self, velocity_gradient: Any, pressure: Any, convected_strain_rate: Any = None
               ) -> np.ndarray:
        lg, p, c, _ = self._prepare(velocity_gradient, pressure, convected_strain_rate)
        a = closure.strain_rate_tensor(lg)
        b = closure.second_rivlin_ericksen_tensor(lg, a, 0.0 if c is None else c)
        return closure.classical_second_order_stress(a, b, p, self.viscosity, self.alpha_1,
                                                     self.alpha_2)

    stress_reference = stress

    def viscometric(self, shear_rate: Any, pressure: Any = 0.0) -> Viscometric:
        g = np.asarray(shear_rate, dtype=float)
        return Viscometric(self.viscosity * g, -2 * self.alpha_2 * g**2,
                           (self.alpha_1 + 2 * self.alpha_2) * g**2)

    def viscometric_derivative(self, shear_rate: Any, pressure: Any = 0.0) -> Viscometric:
        g = np.asarray(shear_rate, dtype=float)
        return Viscometric(self.viscosity * np.ones_like(g), -4 * self.alpha_2 * g,
                           2 * (self.alpha_1 + 2 * self.alpha_2) * g)

    def viscometric_pressure_derivative(self, shear_rate: Any, pressure: Any = 0.0
                                        ) -> Viscometric:
        """∂/∂p of :meth:`viscometric` at fixed γ̇: 0 (the stresses do not depend on P)."""
        zero = np.zeros(np.broadcast_shapes(np.shape(shear_rate), np.shape(pressure)))
        return Viscometric(zero, zero, zero)


@dataclass(frozen=True)
class NewtonianFluid(SecondOrderFluid):
    """Newtonian fluid σ = −P 1 + η A (η in Pa s): the second-order fluid with α1 = α2 = 0."""

    def __post_init__(self):
        super().__post_init__()
        if self.alpha_1 or self.alpha_2:
            raise InputError("alpha_1/alpha_2", (self.alpha_1, self.alpha_2),
                             "0 for a Newtonian fluid; use SecondOrderFluid")
