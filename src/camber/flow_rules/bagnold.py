"""The steady uniform μ(I) flow down a rough incline (the Bagnold solution), with the paper's N2.

On a slope θ with the second normal stress difference N2 of the paper (Eq. 1), the leading-order
pressure is p = ρ g cos θ (h − y)/(1 − N2) (paper Eq. 10–11, ρ = φ ρ_s) while the shear stress is
σxy = ρ g sin θ (h − y). The stress ratio is therefore uniform,

    μ(I_θ) = (1 − N2) tan θ      (docs/theory/model.md, "The thin-layer theory"),

so the inertial number I = d |∂u/∂y| / sqrt(p/ρ_s) is uniform, I_θ = I_0 (μ − μ_s)/(μ_2 − μ)
with μ = (1 − N2) tan θ (the inverse of the μ(I) law of Jop, Forterre & Pouliquen 2006;
docs/references.md, "μ(I), the Bagnold solution and the side-wall problem"
[R, standard; S2 in a public Basilisk example]). Integrating ∂u/∂y with u = 0 on
the bed gives

    u(y) = (2/3) (I_θ/d) sqrt(φ g cos θ/(1 − N2)) [h^{3/2} − (h − y)^{3/2}],
    ū    = (2/5) (I_θ/d) sqrt(φ g cos θ/(1 − N2)) h^{3/2},   U = u(h) = (5/3) ū,

the power-law profile u = U (1 − s^α) of paper Eq. 18 with α = 3/2 (s = 1 − y/h). With N2 = 0
these are the formulas of the same section of docs/references.md. A steady uniform flow exists
only for μ_s < (1 − N2) tan θ < μ_2.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from camber.errors import InputError, check_positive
from camber.rheology import MuI

__all__ = ["BagnoldFlow", "BAGNOLD_SHAPE_EXPONENT", "STANDARD_GRAVITY"]

#: α of u = U (1 − s^α) for the Bagnold profile (paper Eq. 18; docs/references.md).
BAGNOLD_SHAPE_EXPONENT = 1.5
#: g (m s⁻²) used throughout camber.flow_rules and camber.channel unless given.
STANDARD_GRAVITY = 9.81


@dataclass(frozen=True)
class BagnoldFlow:
    """Steady uniform μ(I) flow of depth h on a slope θ (docs/references.md; docs/theory/model.md).

    Parameters
    ----------
    friction
        The μ(I) law, a :class:`camber.rheology.MuI` (dimensionless parameters).
    grain_diameter
        d (m).
    volume_fraction
        φ (dimensionless, 0 < φ < 1); ρ = φ ρ_s.
    slope
        θ (rad).
    second_normal_stress_difference
        N2 of the paper (dimensionless, N2 < 1); 0 gives the classical Bagnold flow.
    gravity
        g (m s⁻²).

    Raises
    ------
    InputError
        If (1 − N2) tan θ is not strictly between μ_s and μ_2: no steady uniform flow.

    Examples
    --------
    >>> law = MuI.from_angles(20.9, 32.76, 0.279)
    >>> flow = BagnoldFlow(law, grain_diameter=0.53e-3, volume_fraction=0.6,
    ...                    slope=np.radians(26.0))
    >>> round(flow.inertial_number, 3), round(float(flow.depth_averaged_velocity(5e-3)), 3)
    (0.19, 0.116)
    """

    friction: MuI
    grain_diameter: float
    volume_fraction: float
    slope: float
    second_normal_stress_difference: float = 0.0
    gravity: float = STANDARD_GRAVITY

    def __post_init__(self):
        if not isinstance(self.friction, MuI):
            raise InputError("friction", self.friction, "a camber.rheology.MuI law")
        check_positive("grain_diameter", self.grain_diameter, "m")
        check_positive("gravity", self.gravity, "m/s^2")
        if not (np.isfinite(self.volume_fraction) and 0 < self.volume_fraction < 1):
            raise InputError("volume_fraction", self.volume_fraction, "0 < phi < 1")
        if not (np.isfinite(self.slope) and 0 < self.slope < np.pi / 2):
            raise InputError("slope", self.slope, "0 < theta < pi/2 (rad)")
        n2 = self.second_normal_stress_difference
        if not (np.isfinite(n2) and n2 < 1):
            raise InputError("second_normal_stress_difference", n2, "a finite number < 1")
        mu = self.required_friction
        lo, hi = self.slope_range(self.friction, n2)
        if not (self.friction.mu_s < mu < self.friction.mu_2):
            raise InputError(
                "slope", f"{np.degrees(self.slope):.4g} deg",
                f"a slope with a steady uniform flow: mu_s < (1 - N2) tan(theta) < mu_2, "
                f"i.e. {np.degrees(lo):.4g} deg < theta < {np.degrees(hi):.4g} deg "
                f"(N2 = {n2:g})")

    @staticmethod
    def slope_range(friction: MuI, second_normal_stress_difference: float = 0.0
                    ) -> tuple[float, float]:
        """(θ_min, θ_max) in rad: the open interval of slopes with a steady uniform flow."""
        f = 1.0 - second_normal_stress_difference
        return float(np.arctan(friction.mu_s / f)), float(np.arctan(friction.mu_2 / f))

    @property
    def required_friction(self) -> float:
        """μ = (1 − N2) tan θ: the stress ratio σxy/p of the steady flow (dimensionless)."""
        return float((1.0 - self.second_normal_stress_difference) * np.tan(self.slope))

    @property
    def inertial_number(self) -> float:
        """I_θ = I_0 (μ − μ_s)/(μ_2 − μ), μ = (1 − N2) tan θ (dimensionless)."""
        return float(self.friction.inverse(self.required_friction))

    @property
    def shape_exponent(self) -> float:
        """α = 3/2 (paper Eq. 18)."""
        return BAGNOLD_SHAPE_EXPONENT

    def _prefactor(self) -> float:
        """(I_θ/d) sqrt(φ g cos θ/(1 − N2)) in m^{-1/2} s^{-1}."""
        return (self.inertial_number / self.grain_diameter) * np.sqrt(
            self.volume_fraction * self.gravity * np.cos(self.slope)
            / (1.0 - self.second_normal_stress_difference))

    def _check_depth(self, depth: Any) -> np.ndarray:
        h = np.asarray(depth, dtype=float)
        if np.any(~np.isfinite(h) | (h <= 0)):
            raise InputError("depth", depth, "finite and > 0 (m)")
        return h

    def pressure(self, y: Any, depth: float, grain_density: float) -> Any:
        """p = φ ρ_s g cos θ (h − y)/(1 − N2) (Pa), the paper's p (Eq. 10–11)."""
        h = self._check_depth(depth)
        check_positive("grain_density", grain_density, "kg/m^3")
        return (self.volume_fraction * grain_density * self.gravity * np.cos(self.slope)
                * (h - np.asarray(y, dtype=float)) / (1.0 - self.second_normal_stress_difference))

    def velocity(self, y: Any, depth: float) -> Any:
        """u(y) = (2/3)(I_θ/d) sqrt(φ g cos θ/(1 − N2)) [h^{3/2} − (h − y)^{3/2}] (m/s).

        0 <= y <= h.
        """
        h = self._check_depth(depth)
        yy = np.asarray(y, dtype=float)
        if np.any((yy < 0) | (yy > h)):
            raise InputError("y", y, f"0 <= y <= depth = {float(h)} m")
        return (2.0 / 3.0) * self._prefactor() * (h**1.5 - (h - yy) ** 1.5)

    def shear_rate(self, y: Any, depth: float) -> Any:
        """∂u/∂y = (I_θ/d) sqrt(φ g cos θ (h − y)/(1 − N2)) (s⁻¹)."""
        h = self._check_depth(depth)
        return self._prefactor() * np.sqrt(h - np.asarray(y, dtype=float))

    def depth_averaged_velocity(self, depth: Any) -> Any:
        """ū = (2/5)(I_θ/d) sqrt(φ g cos θ/(1 − N2)) h^{3/2} (m/s)."""
        h = self._check_depth(depth)
        return 0.4 * self._prefactor() * h**1.5

    def surface_velocity(self, depth: Any) -> Any:
        """U = u(h) = (5/3) ū (m/s)."""
        return (5.0 / 3.0) * self.depth_averaged_velocity(depth)

    def froude_number(self, depth: Any) -> Any:
        """Fr = ū/sqrt(g h cos θ) (dimensionless; the definition of Gray & Edwards 2014)."""
        h = self._check_depth(depth)
        return self.depth_averaged_velocity(h) / np.sqrt(self.gravity * h * np.cos(self.slope))

    def volume_flux_per_width(self, depth: Any) -> Any:
        """q = h ū (m² s⁻¹)."""
        h = self._check_depth(depth)
        return h * self.depth_averaged_velocity(h)

    def mass_flux_per_width(self, depth: Any, grain_density: float) -> Any:
        """ρ_s φ h ū (kg m⁻¹ s⁻¹)."""
        check_positive("grain_density", grain_density, "kg/m^3")
        return grain_density * self.volume_fraction * self.volume_flux_per_width(depth)

    def depth_from_froude_number(self, froude_number: Any) -> Any:
        """h with Fr(h) = Fr: Fr ∝ h, so h = (Fr/Fr(1 m)) × 1 m (m)."""
        fr = np.asarray(froude_number, dtype=float)
        if np.any(~np.isfinite(fr) | (fr <= 0)):
            raise InputError("froude_number", froude_number, "finite and > 0")
        return fr / self.froude_number(1.0)
