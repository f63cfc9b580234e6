"""h_stop(θ), the flow rules and the basal friction laws of depth-averaged granular flow.

All angles in rad, depths in m; the Froude number is Fr = ū/sqrt(g h cos θ) (dimensionless).

- h_stop(θ) = L (tan ζ2 − tan θ)/(tan θ − tan ζ1), i.e. tan ζ_stop(h) = tan ζ1 + (tan ζ2 −
  tan ζ1)/(1 + h/L): the rational form of Pouliquen & Forterre (2002, JFM 453) used by Gray &
  Edwards (2014) (docs/references.md, "Flow rules, levées and the channel"
  [R form; S2 as used by G&E]).
- Flow rule Fr = β h/h_stop(θ) (Pouliquen 1999, Phys. Fluids 11:542; docs/references.md [R]) and
  its extension Fr = β h/h_stop(θ) − Γ (Edwards, Viroulet, Kokelaar & Gray 2017, "Formation
  of levees, troughs and elevated channels by avalanches on erodible slopes", JFM 823,
  278–315 [S1 title/abstract]; the form itself [R], docs/references.md).
- Dynamic basal friction (Gray & Edwards 2014, docs/references.md [S2]; with Γ as Edwards et
  al. 2017 [R]): μ_D(h, Fr) = tan ζ1 + (tan ζ2 − tan ζ1)/(1 + β h/(L (Fr + Γ))). It is the
  friction for which the flow rule is a steady uniform state: μ_D(h, Fr) = tan θ ⇔ Fr = β
  h/h_stop(θ) − Γ.
- Hysteretic friction (Edwards et al. 2017, JFM 823, as used by Rocha, Johnson & Gray 2019;
  modified by Edwards, Russell, Johnson & Gray 2019, "Frictional hysteresis and particle
  deposition in granular free-surface flows", JFM; docs/references.md [R]): static
  μ_S(h) = tan ζ3 + (tan ζ2 − tan ζ1)/(1 + h/L) at Fr = 0, intermediate
  μ = (Fr/β*)^κ (μ_D(h, β*) − μ_S(h)) + μ_S(h) for 0 < Fr < β*, dynamic μ_D for Fr >= β*. No
  carborundum value of those papers is built in (they were not recovered); the glass-bead
  material uses the quoted β* = β, κ = 10⁻³ [R] and an assumed ζ3.
- Consistency with μ(I) (docs/flow_rules.md [R mapping, D value]): matching ū of the Bagnold flow
  to the flow rule with μ_s = tan ζ1, μ_2 = tan ζ2 gives I_0 = 5 β d/(2 L sqrt(φ)). This holds
  for Γ = 0 only: the Bagnold flow has Fr ∝ h/h_stop with no offset, so a flow rule with Γ ≠ 0
  has no μ(I) equivalent (:func:`inertial_number_scale_from_flow_rule` refuses it).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from camber.errors import InputError, check_positive

__all__ = ["FlowRule", "HystereticFriction", "inertial_number_scale_from_flow_rule"]


def inertial_number_scale_from_flow_rule(beta: float, length: float, grain_diameter: float,
                                         volume_fraction: float, gamma: float = 0.0) -> float:
    """I_0 = 5 β d/(2 L sqrt(φ)) (dimensionless): the μ(I) scale implied by a flow rule.

    Matching the Bagnold depth-averaged velocity ū = (2/5)(I_θ/d) sqrt(φ g cos θ) h^{3/2}
    (:class:`camber.flow_rules.BagnoldFlow`) to Fr = β h/h_stop(θ) with μ_s = tan ζ1 and
    μ_2 = tan ζ2 (docs/flow_rules.md, mapping [R], re-derived in the tests with SymPy [D]).

    Parameters
    ----------
    beta
        β of the flow rule (dimensionless).
    length
        L of h_stop(θ) (m).
    grain_diameter
        d (m).
    volume_fraction
        φ (dimensionless).
    gamma
        Γ of the extended rule; must be 0 (the Bagnold flow has no offset Γ, so no I_0
        reproduces Fr = β h/h_stop − Γ with Γ ≠ 0).

    Raises
    ------
    InputError
        If Γ ≠ 0.

    Examples
    --------
    >>> round(float(inertial_number_scale_from_flow_rule(0.136, 0.825e-3, 0.53e-3, 0.6)), 3)
    0.282
    """
    if gamma != 0:
        raise InputError("gamma", gamma, "0: I_0 = 5 beta d/(2 L sqrt(phi)) maps the Pouliquen "
                         "rule Fr = beta h/h_stop only; Fr = beta h/h_stop - Gamma with "
                         "Gamma != 0 has no mu(I) (Bagnold) equivalent")
    check_positive("beta", beta, "dimensionless")
    check_positive("length", length, "m")
    check_positive("grain_diameter", grain_diameter, "m")
    if not (np.isfinite(volume_fraction) and 0 < volume_fraction < 1):
        raise InputError("volume_fraction", volume_fraction, "0 < phi < 1")
    return 5.0 * beta * grain_diameter / (2.0 * length * np.sqrt(volume_fraction))


@dataclass(frozen=True)
class FlowRule:
    """h_stop(θ), the (extended) Pouliquen flow rule and the dynamic basal friction μ_D(h, Fr).

    Parameters
    ----------
    static_angle
        ζ1 (rad): h_stop → ∞ as θ → ζ1.
    limiting_angle
        ζ2 (rad): h_stop → 0 as θ → ζ2; ζ1 < ζ2.
    beta
        β (dimensionless) of Fr = β h/h_stop − Γ.
    length
        L (m) of h_stop(θ).
    gamma
        Γ (dimensionless) of the extended rule (Edwards et al. 2017, JFM 823); 0 is Pouliquen
        (1999). The μ(I) mapping of I_0 and the viscosity ν(θ) assume Γ = 0
        (:class:`camber.flow_rules.DepthAveragedViscosity` warns otherwise).

    Examples
    --------
    >>> rule = FlowRule(np.radians(20.9), np.radians(32.76), beta=0.136, length=0.825e-3)
    >>> round(float(rule.h_stop(np.radians(29.0))) * 1e3, 3)     # mm; [D] from the formula
    0.427
    >>> bool(abs(rule.basal_friction(3.199e-3, 1.02) - np.tan(np.radians(29))) < 1e-3)
    True
    """

    static_angle: float
    limiting_angle: float
    beta: float
    length: float
    gamma: float = 0.0

    def __post_init__(self):
        for name in ("static_angle", "limiting_angle"):
            v = getattr(self, name)
            if not (np.isfinite(v) and 0 < v < np.pi / 2):
                raise InputError(name, v, "0 < angle < pi/2 (rad)")
        if not self.limiting_angle > self.static_angle:
            raise InputError("limiting_angle", self.limiting_angle,
                             f"> static_angle = {self.static_angle} rad (zeta2 > zeta1)")
        check_positive("beta", self.beta, "dimensionless")
        check_positive("length", self.length, "m")
        if not (np.isfinite(self.gamma) and self.gamma >= 0):
            raise InputError("gamma", self.gamma, "a finite number >= 0")

    # --- h_stop ----------------------------------------------------------------------------
    @property
    def tan_static(self) -> float:
        """tan ζ1."""
        return float(np.tan(self.static_angle))

    @property
    def tan_limiting(self) -> float:
        """tan ζ2."""
        return float(np.tan(self.limiting_angle))

    def check_slope(self, slope: Any) -> np.ndarray:
        """Reject slopes outside (ζ1, ζ2), where no steady uniform flow exists."""
        th = np.asarray(slope, dtype=float)
        bad = ~np.isfinite(th) | (th <= self.static_angle) | (th >= self.limiting_angle)
        if np.any(bad):
            raise InputError(
                "slope", f"{np.degrees(th[bad].ravel()[0] if th.ndim else th):.4g} deg",
                f"zeta1 < theta < zeta2 = ({np.degrees(self.static_angle):.4g}, "
                f"{np.degrees(self.limiting_angle):.4g}) deg: steady uniform flow")
        return th

    def h_stop(self, slope: Any) -> Any:
        """h_stop(θ) = L (tan ζ2 − tan θ)/(tan θ − tan ζ1) (m), ζ1 < θ < ζ2."""
        t = np.tan(self.check_slope(slope))
        return self.length * (self.tan_limiting - t) / (t - self.tan_static)

    def stopping_angle(self, depth: Any) -> Any:
        """ζ_stop(h): tan ζ_stop = tan ζ1 + (tan ζ2 − tan ζ1)/(1 + h/L) (rad), h > 0."""
        h = np.asarray(depth, dtype=float)
        if np.any(~np.isfinite(h) | (h <= 0)):
            raise InputError("depth", depth, "finite and > 0 (m)")
        return np.arctan(self.tan_static + (self.tan_limiting - self.tan_static)
                         / (1.0 + h / self.length))

    # --- the flow rule -----------------------------------------------------------------------
    def froude_number(self, depth: Any, slope: Any) -> Any:
        """Steady uniform Fr = β h/h_stop(θ) − Γ (dimensionless; may be <= 0: no flow)."""
        return self.beta * np.asarray(depth, dtype=float) / self.h_stop(slope) - self.gamma

    def depth(self, froude_number: Any, slope: Any) -> Any:
        """Inverse of the flow rule: h = (Fr + Γ) h_stop(θ)/β (m)."""
        fr = np.asarray(froude_number, dtype=float)
        return (fr + self.gamma) * self.h_stop(slope) / self.beta

    def depth_averaged_velocity(self, depth: Any, slope: Any, gravity: float = 9.81) -> Any:
        """Steady uniform ū = Fr sqrt(g h cos θ) (m/s)."""
        h = np.asarray(depth, dtype=float)
        return self.froude_number(h, slope) * np.sqrt(gravity * h * np.cos(slope))

    def basal_friction(self, depth: Any, froude_number: Any) -> Any:
        """μ_D(h, Fr) = tan ζ1 + (tan ζ2 − tan ζ1)/(1 + β h/(L (Fr + Γ))) (dimensionless).

        Gray & Edwards (2014) with Γ = 0 (docs/references.md [S2]); tan ζ1 where Fr + Γ <= 0.
        """
        h = np.asarray(depth, dtype=float)
        f = np.asarray(froude_number, dtype=float) + self.gamma
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(f > 0, f / (f + self.beta * h / self.length), 0.0)
        return self.tan_static + (self.tan_limiting - self.tan_static) * ratio

    def basal_friction_derivative(self, depth: Any, froude_number: Any) -> Any:
        """∂μ_D/∂Fr at fixed h (dimensionless)."""
        h = np.asarray(depth, dtype=float)
        f = np.asarray(froude_number, dtype=float) + self.gamma
        b = self.beta * h / self.length
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.where(f > 0, b / (f + b) ** 2, 0.0)
        return (self.tan_limiting - self.tan_static) * d


@dataclass(frozen=True)
class HystereticFriction:
    """The hysteretic basal friction of Edwards et al. (2017, JFM 823, 278–315) [R].

    μ(h, Fr) = μ_D(h, Fr) for Fr >= β*; (Fr/β*)^κ (μ_D(h, β*) − μ_S(h)) + μ_S(h) for
    0 < Fr < β*; μ_S(h) = tan ζ3 + (tan ζ2 − tan ζ1)/(1 + h/L) at Fr = 0 (the largest friction
    a layer at rest can mobilise). μ_D from the :class:`FlowRule` (with its Γ).

    Parameters
    ----------
    flow_rule
        ζ1, ζ2, β, L, Γ.
    start_angle
        ζ3 (rad) > ζ1: h_start(θ) → ∞ as θ → ζ3.
    intermediate_froude_number
        β* (dimensionless) > 0, where the dynamic branch starts.
    exponent
        κ (dimensionless) > 0 of the intermediate branch.

    Examples
    --------
    >>> rule = FlowRule(np.radians(20.9), np.radians(32.76), beta=0.136, length=0.825e-3)
    >>> mu = HystereticFriction(rule, np.radians(22.0), 0.136, 1e-3)
    >>> h = 1e-3
    >>> bool(mu.value(h, 0.0) == mu.static(h))
    True
    >>> bool(mu.value(h, 0.5) == rule.basal_friction(h, 0.5))
    True
    """

    flow_rule: FlowRule
    start_angle: float
    intermediate_froude_number: float
    exponent: float

    def __post_init__(self):
        if not isinstance(self.flow_rule, FlowRule):
            raise InputError("flow_rule", self.flow_rule, "a FlowRule")
        z1 = self.flow_rule.static_angle
        if not (np.isfinite(self.start_angle) and z1 < self.start_angle < np.pi / 2):
            raise InputError("start_angle", self.start_angle,
                             f"zeta1 = {z1:.6g} rad < zeta3 < pi/2 (static friction above dynamic)")
        check_positive("intermediate_froude_number", self.intermediate_froude_number,
                         "dimensionless")
        check_positive("exponent", self.exponent, "dimensionless")

    def static(self, depth: Any) -> Any:
        """μ_S(h) = tan ζ3 + (tan ζ2 − tan ζ1)/(1 + h/L) (dimensionless)."""
        r = self.flow_rule
        return np.tan(self.start_angle) + (r.tan_limiting - r.tan_static) / (
            1.0 + np.asarray(depth, dtype=float) / r.length)

    def h_start(self, slope: Any) -> Any:
        """h_start(θ): μ_S(h_start) = tan θ (m); ∞ for θ <= ζ3, 0 where even h → 0 slides."""
        r = self.flow_rule
        t = np.tan(np.asarray(slope, dtype=float))
        excess = t - np.tan(self.start_angle)
        with np.errstate(divide="ignore", invalid="ignore"):
            h = r.length * ((r.tan_limiting - r.tan_static) / excess - 1.0)
        return np.where(excess <= 0, np.inf, np.maximum(h, 0.0))

    def value(self, depth: Any, froude_number: Any) -> Any:
        """μ(h, Fr) (dimensionless); Fr <= 0 gives μ_S(h) (the friction at rest)."""
        h = np.asarray(depth, dtype=float)
        fr = np.asarray(froude_number, dtype=float)
        bs = self.intermediate_froude_number
        mu_s = self.static(h)
        mu_d_star = self.flow_rule.basal_friction(h, bs)
        x = np.clip(fr / bs, 0.0, 1.0)
        intermediate = x**self.exponent * (mu_d_star - mu_s) + mu_s
        dynamic = self.flow_rule.basal_friction(h, np.maximum(fr, bs))
        return np.where(fr >= bs, dynamic, intermediate)

    __call__ = value

    def derivative(self, depth: Any, froude_number: Any) -> Any:
        """∂μ/∂Fr at fixed h (dimensionless); at Fr <= 0 the one-sided limit of Fr > 0."""
        h = np.asarray(depth, dtype=float)
        fr = np.asarray(froude_number, dtype=float)
        bs = self.intermediate_froude_number
        k = self.exponent
        mu_s = self.static(h)
        mu_d_star = self.flow_rule.basal_friction(h, bs)
        x = np.clip(fr / bs, 1e-300, 1.0)
        intermediate = k * x ** (k - 1.0) * (mu_d_star - mu_s) / bs
        return np.where(fr >= bs, self.flow_rule.basal_friction_derivative(h, fr), intermediate)
