"""The JFP glass-bead rheology and the laws built from it (docs/references.md), shared by the
rheology, section and section_secondary tests."""

import numpy as np

from camber.rheology import (
    Constant,
    GranularSecondOrderFluid,
    LinearInI,
    MuI,
    NewtonianFluid,
    SecondOrderFluid,
)

# Jop, Forterre & Pouliquen (2005) glass beads [S2, docs/references.md]; d, phi [R], rho_s assumed
MU_S, MU_2, I_0 = 0.3819, 0.6435, 0.279
GRAIN_DIAMETER = 0.53e-3
GRAIN_DENSITY = 2500.0
PACKING = 0.6
JFP = MuI(MU_S, MU_2, I_0)


def mu_i_law(delta=1e-3, n1=0.0, n2=0.0):
    """μ(I) (N1 = N2 = 0 by default) as the granular second-order fluid."""
    return GranularSecondOrderFluid(friction=JFP, grain_diameter=GRAIN_DIAMETER,
                                    grain_density=GRAIN_DENSITY, shear_rate_regularisation=delta,
                                    first_normal_stress_difference=n1,
                                    second_normal_stress_difference=n2)


def every_law():
    """One of each camber law (ids for parametrisation)."""
    return {
        "newtonian": NewtonianFluid(viscosity=0.8),
        "second_order_fluid": SecondOrderFluid(viscosity=0.8, alpha_1=0.01, alpha_2=-0.004),
        "mu_i": mu_i_law(),
        "granular_second_order": mu_i_law(n1=Constant(-0.1), n2=Constant(-0.05)),
        "granular_N2_of_I": mu_i_law(n1=LinearInI(-0.05, -0.2), n2=LinearInI(-0.02, -0.3)),
    }


def bagnold_profile(y, depth, slope):
    """Bagnold velocity u(y) of μ(I) on slope θ (docs/references.md, [R] standard formula):
    I_θ = I_0 (tanθ − μ_s)/(μ_2 − tanθ), u = (2/3) I_θ sqrt(φ g cosθ) [h^{3/2} − (h − y)^{3/2}]/d.
    """
    i_theta = I_0 * (np.tan(slope) - MU_S) / (MU_2 - np.tan(slope))
    return (2 / 3 * i_theta * np.sqrt(PACKING * 9.81 * np.cos(slope)) / GRAIN_DIAMETER
            * (depth**1.5 - (depth - y) ** 1.5))
