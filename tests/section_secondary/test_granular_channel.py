"""Validation 3: granular second-order fluid (Eq. 1, μ(I) of JFP 2005 glass beads [S2], constant
N2) in a shallow smooth parabolic channel, W/h = 40.

Reference (qualitative): McElwaine, Takagi & Huppert (2012) — surface highest at the centre in
the shallow limit for N2 < 0; Gadal, Johnson & Gray (JFM 2026) — two counter-rotating vortices
with central downwelling [not seen in full text]. N2 = 0: the rectilinear cross-section stress is
−p 1 exactly, so no secondary flow and a flat surface (exact identity). Mirror symmetry: exact.
"""

import numpy as np
import pytest

from camber.section import Parabola, SectionProblem, SolverOptions, solve_section
from camber.section.secondary import solve_secondary
from tests.laws import mu_i_law

pytestmark = pytest.mark.analytic

WIDTH, DEPTH = 0.4, 0.01


def _solve(n2, nz=128, ny=16, width=WIDTH):
    problem = SectionProblem(Parabola(width=width, depth=DEPTH), mu_i_law(n2=n2),
                             slope=np.radians(25.0), density=1500.0)
    base = solve_section(problem, nz=nz, ny=ny, options=SolverOptions(verbose=False))
    return base, solve_secondary(base)


@pytest.fixture(scope="module")
def negative_n2():
    return _solve(-0.1)


def test_two_counter_rotating_vortices(negative_n2):
    """Exactly two sign regions of ψ above 1 % of max|ψ| (also above 0.1 %), opposite
    strengths, mirror images; measured centres z = ±0.0813 m, y = 0.0074 m (0.74 h above the
    centre of the bed), strength ±1.109e-6 m² s⁻¹ (128 × 16)."""
    from camber.section.secondary import VORTEX_FRACTION

    _, sec = negative_n2
    assert VORTEX_FRACTION == 0.01  # docs §1: one definition everywhere
    vortices = sec.vortices()
    assert vortices == sec.vortices(threshold=0.01)
    assert len(vortices) == 2 and sec.weak_cells() == []
    left, right = vortices
    assert left["strength"] * right["strength"] < 0
    assert abs(left["strength"] + right["strength"]) <= 1e-10 * abs(left["strength"])
    assert abs(left["z"] + right["z"]) < 1e-12 and left["y"] == right["y"]


def test_central_downwelling_and_surface_highest_at_centre(negative_n2):
    """v < 0 (towards the bed) on the whole centre line between the bed and the surface,
    strongest at 0.69 h above the bed (measured on 128 × 16, 256 × 32, 512 × 64 and 128 × 64:
    no near-bed reversal; the reversal below 0.28 h that the earlier refined-velocity layout
    showed shrank from +0.28 to +0.05 |min v| when its n_z doubled: an artefact, docs §4)."""
    _, sec = negative_n2
    centre = sec.grid.nz // 2
    height = (sec.grid.y[:, centre] - sec.grid.y[-1, centre]) / DEPTH
    v_centre = sec.v[:, centre]
    assert np.all(v_centre[1:-1] < 0)
    assert 0.6 < height[np.argmin(v_centre)] < 0.8
    h = sec.surface_deflection
    assert np.argmax(h) == centre and h[centre] > 0
    # rises monotonically towards the centre on the pressure (even) nodes; the odd nodes may
    # carry an odd-even wiggle from the Q1-iso-Q2 reaction recovery (docs §4)
    assert np.all(np.diff(h[: centre + 1 : 2]) > 0)


def test_stream_function_convention(negative_n2):
    """ψ follows docs/theory/model.md §Conventions (as camber.thin_layer): ψ = ∫₀^y w dy′ from the
    bed, w = ∂ψ/∂y, v = −∂ψ/∂z. On the left half the surface flow goes towards the centre
    (w > 0) and the centre line goes down (v < 0), a clockwise cell (z right, y up), so ψ < 0
    there. Numerically, the trapezoidal ∫₀^y w dy′ up each column equals ψ within 0.5 % of
    max|ψ| (measured 1.5e-3: ∂ψ/∂y = w), and −∂ψ/∂z at constant y (central differences along
    the grid rows, ∂ψ/∂z|_y = ∂ψ/∂z|_row − w ∂y/∂z|_row) equals v within 5 % of max|v|
    (measured 2.1e-2, the O(h) of the difference on 16 rows; a flipped sign gives 200 %)."""
    _, sec = negative_n2
    g = sec.grid
    centre = g.nz // 2
    left = slice(1, centre)
    assert np.all(sec.w[0, left] > 0)
    assert np.all(sec.v[1:-1, centre] < 0)
    psi = sec.stream_function
    scale = np.abs(psi).max()
    # the left cell is ψ < 0 (its extremum is −max|ψ|); positive ψ there only in weak corner
    # cells below 1 % of max|ψ| (measured 3.7e-11 m² s⁻¹, 3e-5 of max|ψ|)
    assert psi[:, left].min() == pytest.approx(-scale, rel=1e-12)
    assert psi[:, left].max() < 1e-2 * scale
    vortex = sec.vortices()[0]
    assert vortex["z"] < 0 and vortex["strength"] < 0
    # ψ = ∫₀^y w dy′ along each column (row 0 is the surface, row −1 the bed)
    y, w = g.y[::-1], sec.w[::-1]
    integral = np.concatenate([np.zeros((1, g.nz + 1)),
                               np.cumsum(0.5 * np.diff(y, axis=0) * (w[1:] + w[:-1]), axis=0)])
    assert np.abs(integral - psi[::-1]).max() < 5e-3 * scale
    # v = −∂ψ/∂z at constant y on the interior nodes (the grid rows follow the bed)
    dz = g.z[:, 2:] - g.z[:, :-2]
    slope = (g.y[:, 2:] - g.y[:, :-2]) / dz
    v_from_psi = -((psi[:, 2:] - psi[:, :-2]) / dz - sec.w[:, 1:-1] * slope)
    assert np.abs(v_from_psi - sec.v[:, 1:-1]).max() < 5e-2 * np.abs(sec.v).max()


def test_zero_net_cross_flux_and_mirror_symmetry(negative_n2):
    """∫ w dA = 0 exactly for the discrete solution (z lies in the pressure space); mirror
    symmetry of v, w, δh to round-off."""
    base, sec = negative_n2
    wmax = np.abs(sec.w).max()
    assert wmax > 0
    assert abs(sec.net_cross_flux) <= 1e-10 * wmax * base.area  # measured 2e-15
    # round-off amplified by the sparse LU of the saddle-point matrix: measured 1.2e-12 max|w|
    assert np.abs(sec.w + sec.w[:, ::-1]).max() <= 1e-8 * wmax
    assert np.abs(sec.v - sec.v[:, ::-1]).max() <= 1e-8 * wmax
    h = sec.surface_deflection
    assert np.abs(h - h[::-1]).max() <= 1e-8 * np.abs(h).max()
    assert sec.residual < 1e-10


def test_no_normal_stress_difference_no_secondary_flow():
    """N2 = 0: S = σ_cs + P_lith 1 = 0 identically, so v = w = 0 and δh = 0 exactly."""
    _, sec = _solve(0.0, nz=32, ny=8)
    assert np.abs(sec.v).max() == 0 and np.abs(sec.w).max() == 0
    assert np.abs(sec.surface_deflection).max() == 0


def test_neglected_terms_are_measured(negative_n2):
    """The dropped O(amplitude²) terms, measured (docs §3) at N2 = −0.1 and −0.05 on the same
    128 × 16 grid: the π-coupling of the anisotropic stress is O(|N2|) relative, 0.0714 and
    0.0375 (ratio 1.90 for a ratio 2 in |N2|), the secondary shear max|A(v)|/max γ̇ 6.40e-3 and
    3.34e-3 (1.92); the down-slope advection 1.25e-3 and 3.32e-4 of ρ g sin θ and the inertia
    7.7e-6 and 2.0e-6 (ratios 3.8: quadratic, u itself grows with |N2| through μ = (1 − N2)
    tan θ); tension p0 + π < 0 at 9.8 % and 6.2 % of the Gauss points (near the shallow edges)."""
    _, sec = negative_n2
    _, half = _solve(-0.05)
    ratio = {key: sec.neglected[key] / half.neglected[key]
             for key in ("pressure_coupling", "shear_rate_change", "downslope_advection",
                         "inertia")}
    # proportional to |N2| (the deviation from 2 is itself O(N2))
    assert abs(ratio["pressure_coupling"] / 2 - 1) < 0.1, ratio
    assert abs(ratio["shear_rate_change"] / 2 - 1) < 0.1, ratio
    # at least in proportion to |N2|
    assert ratio["downslope_advection"] > 1.8 and ratio["inertia"] > 1.8, ratio
    assert 0.05 < sec.neglected["pressure_coupling"] < 0.1
    assert 0 < half.neglected["tension_fraction"] < sec.neglected["tension_fraction"] < 0.15


def test_dataset_carries_the_secondary_fields(tmp_path):
    """v, w, ψ, π, H(z) − H0 and the vortices are in the Dataset and survive NetCDF."""
    import xarray as xr

    from camber.section.secondary import secondary_dataset

    base, sec = _solve(-0.1, nz=32, ny=4)
    ds = secondary_dataset(base, sec)
    path = tmp_path / "s.nc"
    ds.to_netcdf(path, engine="h5netcdf")
    back = xr.load_dataset(path, engine="h5netcdf")
    np.testing.assert_array_equal(back["w"].values, sec.w)
    np.testing.assert_array_equal(back["surface_deflection"].values, sec.surface_deflection)
    assert back.sizes["vortex"] == len(sec.vortices())
    assert back["pressure_correction"].shape == base.velocity.shape
    assert back.attrs["neglected_pressure_coupling"] == sec.neglected["pressure_coupling"]
