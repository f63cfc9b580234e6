"""The cross-section secondary flow (v, w), the pressure correction π and the free-surface
deflection δh(z), at first order in the secondary-flow amplitude
(docs/numerics/section_secondary.md).

Given a converged down-slope solution of part 1 (u on the Q1 nodes, p from the bed-normal
balance), the rectilinear cross-section stress is taken from the law object itself,

    S = σ_cs(L0, p0) + P_lith 1,      σ = law.stress(L0, p0),  L0 = ∇(u, 0, 0),

(the lithostatic part −P_lith 1 balances gravity exactly with a traction-free surface and is
removed analytically). Its divergence drives the linear Stokes problem, with the law's effective
viscosity η = τ(γ̇, p)/γ̇_δ (the exact first-order cross-section response of every camber law to
a cross-section perturbation, see the note),

    ∇·(η (∇v + ∇vᵀ)) − ∇π + ∇·S = 0,   ∇·v = 0,
    v = 0 on the rigid boundary,  v_y = 0 and σ_yz = 0 on the flat surface y = D,

and the surface deflects by δh = σ_yy^tot(D, z)/(−ρ g cos θ) (normal-stress balance linearised
about the flat surface), with the additive constant of π fixed by ∫ δh dz = 0 (the section's
area is conserved). Discretisation: Q1-iso-Q2 / Q1 (Bercovier & Pironneau 1979), velocity Q1 on
the part-1 grid itself (u and its gradient are used as computed), pressure Q1 on the part-1 grid
coarsened 2 × 2, in the computational coordinates (s, ζ) (so n_z and n_y must be even); one
sparse direct solve (scipy splu).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from camber.errors import ConvergenceError, InputError
from camber.section.discretisation import _QP, ElementOperators, _shape, effective_viscosity
from camber.section.geometry import SectionGrid, refine_nodal_values
from camber.section.pressure import pressure_from_bed_normal_balance

__all__ = ["SecondaryFlow", "solve_secondary", "secondary_dataset", "VORTEX_FRACTION",
           "WEAK_CELL_FRACTION", "centre_minus_edge", "check_even_cells"]

#: A vortex is a connected sign region of ψ where |ψ| > VORTEX_FRACTION · max|ψ| (docs §1): the
#: one definition used by :meth:`SecondaryFlow.vortices`, the Dataset, the command and the figure.
VORTEX_FRACTION = 0.01
#: Sign regions above this fraction of max|ψ| whose extremum stays below VORTEX_FRACTION are
#: reported separately as weak cells (:meth:`SecondaryFlow.weak_cells`), not as vortices.
WEAK_CELL_FRACTION = 1e-3


def check_even_cells(nz: int, ny: int, prefix: str = "", context: str = "for the secondary flow"
                     ) -> None:
    """The pressure grid is the part-1 grid coarsened 2 × 2: both cell counts must be even.

    Raises
    ------
    InputError
        Naming ``prefix + "nz"`` or ``prefix + "ny"`` (the first odd one), e.g. ``grid.nz`` for
        the TOML key; ``context`` says what needs the even count.

    Examples
    --------
    >>> check_even_cells(32, 8)
    >>> try:
    ...     check_even_cells(31, 8, prefix="grid.")
    ... except InputError as exc:
    ...     print(exc.field, exc.value)
    grid.nz 31
    """
    for name, count in (("nz", nz), ("ny", ny)):
        if count % 2:
            raise InputError(f"{prefix}{name}", count,
                             f"an even number {context}: its pressure lives on the part-1 grid "
                             "coarsened 2 x 2")


def centre_minus_edge(surface_deflection: np.ndarray) -> float:
    """Δh = δh(centre) − δh(edge) (m): the middle surface node minus the first (the channel is
    symmetric; δh has zero mean). The one definition behind
    :attr:`SecondaryFlow.deflection_range`, the Dataset attribute
    ``surface_deflection_centre_minus_edge_m`` and the printed Δh.

    >>> centre_minus_edge(np.array([-1.0, 0.5, 2.0, 0.5, -1.0]))
    3.0
    """
    h = np.asarray(surface_deflection)
    return float(h[h.size // 2] - h[0])


def _pressure_node_dofs(grid: SectionGrid) -> np.ndarray:
    """Pressure dof of every pressure node (the part-1 nodes (2i, 2j)), shape
    (n_y/2 + 1, n_z/2 + 1). A column where the bed meets the surface (b = 0) is one point: its
    nodes share one pressure dof."""
    ny, nz = grid.ny // 2, grid.nz // 2
    node_dof = np.arange((ny + 1) * (nz + 1)).reshape(ny + 1, nz + 1)
    b = grid.y[0, ::2] - grid.y[-1, ::2]
    for j in (0, nz):
        if b[j] <= 0:
            node_dof[:, j] = node_dof[0, j]
    _, inverse = np.unique(node_dof, return_inverse=True)
    return inverse.reshape(ny + 1, nz + 1)


def _pressure_basis(grid: SectionGrid) -> tuple[np.ndarray, np.ndarray, int]:
    """Q1 pressure basis of the 2 × 2-coarsened grid at the part-1 Gauss points: (dof indices
    (e, 4), values (e, q, 4), number of pressure dofs)."""
    node_dof = _pressure_node_dofs(grid)
    # part-1 element (I, J) = (2i + a, 2j + c) lies in pressure cell (i, j)
    fi, fj = np.meshgrid(np.arange(grid.ny), np.arange(grid.nz), indexing="ij")
    ci, cj = fi // 2, fj // 2
    a, c = fi % 2, fj % 2
    dofs = np.stack([node_dof[ci, cj], node_dof[ci, cj + 1], node_dof[ci + 1, cj + 1],
                     node_dof[ci + 1, cj]], axis=-1).reshape(-1, 4)
    xi = 0.5 * (_QP[None, :, 0] + (2 * c.reshape(-1, 1) - 1))
    eta = 0.5 * (_QP[None, :, 1] + (2 * a.reshape(-1, 1) - 1))
    values, _, _ = _shape(xi, eta)
    return dofs, values, int(node_dof.max()) + 1


@dataclass(frozen=True, eq=False)
class SecondaryFlow:
    """The first-order secondary flow of one down-slope solution.

    Attributes
    ----------
    grid
        The velocity grid: the part-1 grid itself.
    v, w
        Bed-normal and cross-slope secondary velocities (m s⁻¹) on the part-1 nodes, row 0
        the surface.
    stream_function
        ψ (m² s⁻¹) on the part-1 nodes, w = ∂ψ/∂y, v = −∂ψ/∂z (the convention of
        /work/shared/design/model.md and camber.thin_layer: ψ = ∫₀^y w dy′ from the bed) in the
        least-squares (Galerkin) sense, ψ = 0 on the whole boundary (the surface and the bed are
        streamlines).
    pressure_correction
        π (Pa) on the part-1 nodes (the Q1 field of the coarsened pressure grid, interpolated
        exactly), additive constant fixed by ∫ δh dz = 0.
    surface_z, surface_deflection
        Surface nodes z (m) and δh(z) = H(z) − H0 (m).
    residual
        |r|/|b| of the linear solve.
    unknowns
        Size of the saddle-point system (free velocity components + pressure dofs).
    neglected
        Measured sizes of the terms the first-order expansion drops (dimensionless), see
        :func:`solve_secondary`.
    """

    grid: SectionGrid
    v: np.ndarray = field(repr=False)
    w: np.ndarray = field(repr=False)
    stream_function: np.ndarray = field(repr=False)
    pressure_correction: np.ndarray = field(repr=False)
    surface_z: np.ndarray = field(repr=False)
    surface_deflection: np.ndarray = field(repr=False)
    net_cross_flux: float
    forcing_scale: float
    residual: float
    neglected: dict
    seconds: float
    unknowns: int = 0

    @property
    def deflection_range(self) -> float:
        """δh(centre) − δh(edge) (m) on the surface nodes (:func:`centre_minus_edge`)."""
        return centre_minus_edge(self.surface_deflection)

    def vortices(self, threshold: float = VORTEX_FRACTION) -> list[dict]:
        """Vortices: connected sign regions of ψ with |ψ| > threshold · max|ψ| (default
        :data:`VORTEX_FRACTION`, the definition of docs §1); for each its centre (z, y of the
        |ψ| extremum, m), strength ψ there (m² s⁻¹; ψ > 0 turns anticlockwise seen with z to
        the right and y up) and node count, sorted by z."""
        return self._sign_regions(threshold)

    def weak_cells(self) -> list[dict]:
        """Sign regions of ψ above :data:`WEAK_CELL_FRACTION` · max|ψ| whose extremum stays
        below :data:`VORTEX_FRACTION` · max|ψ| (not vortices), same fields as
        :meth:`vortices`."""
        scale = float(np.max(np.abs(self.stream_function)))
        return [r for r in self._sign_regions(WEAK_CELL_FRACTION)
                if abs(r["strength"]) <= VORTEX_FRACTION * scale]

    def _sign_regions(self, threshold: float) -> list[dict]:
        from scipy import ndimage

        psi = self.stream_function
        scale = float(np.max(np.abs(psi)))
        found = []
        if scale == 0:
            return found
        for sign in (1.0, -1.0):
            labels, n = ndimage.label(sign * psi > threshold * scale)
            for k in range(1, n + 1):
                mask = labels == k
                idx = np.argmax(np.where(mask, np.abs(psi), -1.0))
                i, j = np.unravel_index(idx, psi.shape)
                found.append({"z": float(self.grid.z[i, j]), "y": float(self.grid.y[i, j]),
                              "strength": float(psi[i, j]), "nodes": int(mask.sum())})
        return sorted(found, key=lambda d: d["z"])


def _velocity_dofs(grid: SectionGrid):
    """Free dof maps of v (y component) and w (z component): −1 where fixed."""
    n = grid.node_count
    fixed_w = grid.dirichlet.ravel().copy()
    fixed_v = fixed_w.copy()
    fixed_v[: grid.nz + 1] = True  # v_y = 0 on the flat surface (kinematic condition)
    index = np.full(2 * n, -1, dtype=np.int64)
    free = np.concatenate([~fixed_v, ~fixed_w])
    index[free] = np.arange(int(free.sum()))
    return index[:n], index[n:], int(free.sum())


def _scatter(rows, cols, vals, shape):
    keep = (rows >= 0) & (cols >= 0)
    return sp.coo_matrix((vals[keep], (rows[keep], cols[keep])), shape=shape).tocsr()


def solve_secondary(solution: Any) -> SecondaryFlow:
    """First-order secondary flow, pressure correction and surface deflection of a part-1
    :class:`camber.section.solution.SectionSolution` (any law; only ``law.stress`` and the
    viscometric functions are used).

    ``neglected`` holds the measured sizes of the dropped O(amplitude²) terms:
    ``inertia`` = max|ρ (v·∇)v| / max|∇·S| (Gauss-point estimate),
    ``pressure_coupling`` = max|T(p0 + π) − T(p0)| / max|T(p0)|, T = σ_cs + p 1 the anisotropic
    stress (how much the base anisotropy changes with the pressure correction),
    ``downslope_advection`` = max|ρ (v u_y + w u_z)| / (ρ g sin θ) (the O(amplitude) change of u,
    which feeds back at second order), ``shear_rate_change`` = max|A(v)|/max γ̇ (|A| changes at
    second order only, since A0:A(v) = 0), ``tension_fraction`` = the fraction of Gauss points
    where the corrected pressure p0 + π is negative (clipped at 0 for the π-coupling measure;
    near y = D wherever δh < 0, since π(D) ≈ ρ g cos θ δh there, docs §3).

    Raises
    ------
    InputError
        For Coulomb walls (not supported in part 2 yet), or an odd n_z or n_y (the pressure
        grid is the part-1 grid coarsened 2 × 2).
    ConvergenceError
        If the sparse solve fails or leaves a residual above 1e-8.
    """
    t0 = time.perf_counter()
    problem = solution.problem
    law = problem.law
    grid = solution.grid
    if grid.coulomb_walls:
        raise InputError("shape.wall_friction", problem.shape.wall_friction,
                         "None (no-slip walls): the secondary flow with Coulomb walls is not "
                         "implemented")
    check_even_cells(grid.nz, grid.ny)
    ops = solution.operators
    u = solution.velocity.ravel()
    gz, gy = ops.gradient(u)
    lith = problem.normal_weight * (grid.surface_height - ops.y_gauss)
    p0 = pressure_from_bed_normal_balance(law, gz, gy, lith)
    lg = np.zeros(gz.shape + (3, 3))
    lg[..., 0, 1] = gy
    lg[..., 0, 2] = gz
    sigma = np.asarray(law.stress(lg, p0), dtype=float)
    s_yy = sigma[..., 1, 1] + lith
    s_yz = sigma[..., 1, 2]
    s_zz = sigma[..., 2, 2] + lith
    rate = np.sqrt(gz**2 + gy**2)
    eta, _ = effective_viscosity(law, rate, p0, with_derivative=False)

    v, w, pi_dof, pvals, pdofs, fy, fz, unknowns, residual = _stokes(grid, ops, eta, s_yy, s_yz,
                                                                      s_zz)
    nodes = ops.element_nodes
    ny_, nz_ = ops.grad_y, ops.grad_z

    # surface normal traction from the reaction of the v_y = 0 constraint:
    # r_a = ∫ σ_yy^tot N_a dz over the surface nodes a (total stress, lithostatic part 0 there)
    gvz, gvy = ops.gradient(v)
    gwz, gwy = ops.gradient(w)
    pi_gauss = np.einsum("eqk,ek->eq", pvals, pi_dof[pdofs])
    t_yy = s_yy - pi_gauss + 2 * eta * gvy
    t_yz = s_yz + eta * (gvz + gwy)
    nn = grid.node_count
    reaction = np.zeros(nn)
    re = (np.einsum("eq,eqa->ea", ops.weight * t_yy, ny_)
          + np.einsum("eq,eqa->ea", ops.weight * t_yz, nz_))
    np.add.at(reaction, nodes.ravel(), re.ravel())
    zs = grid.z[0]
    h = np.diff(zs)
    # consistent surface mass on the interior surface nodes (r_a = Σ_b M_ab σ_b); the two corner
    # values (whose reactions also carry the wall/bed traction) are closed by quadratic
    # extrapolation from surface nodes k, 2k, 3k away, k = 2 max(2, ⌈n_z/32⌉): even (pressure
    # nodes, free of the odd-even wiggle) and >= 4, since the 3 nodes next to a corner where
    # the bed meets the surface carry a local error that does not shrink (docs §4)
    m = grid.nz + 1
    k = 2 * max(2, -(-grid.nz // 32))
    diag = np.r_[h, 0] / 3 + np.r_[0, h] / 3
    mass = sp.diags([diag, h / 6, h / 6], [0, 1, -1]).tolil()
    rhs_s = reaction[:m].copy()
    for end, inner in ((0, [k, 2 * k, 3 * k]), (m - 1, [m - 1 - k, m - 1 - 2 * k, m - 1 - 3 * k])):
        zi = zs[inner]
        weights = [np.prod([(zs[end] - zi[k]) / (zi[j] - zi[k]) for k in range(3) if k != j])
                   for j in range(3)]
        mass.rows[end], mass.data[end] = [], []
        mass[end, end] = 1.0
        for j, wgt in zip(inner, weights, strict=True):
            mass[end, j] = -wgt
        rhs_s[end] = 0.0
    sigma_surface = spla.spsolve(mass.tocsc(), rhs_s)
    weight_g = problem.normal_weight
    deflection = -sigma_surface / weight_g
    length = float(zs[-1] - zs[0])
    mean = float(np.sum(0.5 * h * (deflection[1:] + deflection[:-1]))) / length
    deflection = deflection - mean
    # shift π with it: δh = −σ_yy^tot/(ρ g cos θ) and σ_yy^tot ∋ −π,
    # so δh − mean ⇔ π − mean ρ g cos θ
    pi_dof = pi_dof - mean * weight_g
    pi_nodes = refine_nodal_values(pi_dof[_pressure_node_dofs(grid)])

    vv = v.reshape(grid.ny + 1, grid.nz + 1)
    ww = w.reshape(grid.ny + 1, grid.nz + 1)
    psi = _stream_function(grid, ops, v, w)
    net = ops.integrate(ops.values(w))

    # measured neglected terms
    vg, wg = ops.values(v), ops.values(w)
    adv_y = vg * gvy + wg * gvz
    adv_z = vg * gwy + wg * gwz
    area_e = ops.weight.sum(axis=1)[:, None]
    forcing_density = float(np.max(np.sqrt(fy**2 + fz**2) / area_e))
    inertia = float(problem.density * np.max(np.hypot(adv_y, adv_z)))
    # corrected pressure; where it is negative (tension: the expansion fails there) it is
    # clipped at 0 for the law and the fraction of such Gauss points is reported
    p1 = p0 + pi_gauss - mean * weight_g
    tension = float(np.mean(p1 < 0))
    p1 = np.maximum(p1, 0.0)
    sigma_p = np.asarray(law.stress(lg, p1), dtype=float)
    t0_ = sigma[..., 1:, 1:] + p0[..., None, None] * np.eye(2)
    t1_ = sigma_p[..., 1:, 1:] + p1[..., None, None] * np.eye(2)
    tscale = float(np.max(np.abs(t0_)))
    neglected = {
        "inertia": inertia / forcing_density if forcing_density > 0 else 0.0,
        "pressure_coupling": float(np.max(np.abs(t1_ - t0_))) / tscale if tscale > 0 else 0.0,
        "downslope_advection": float(problem.density * np.max(np.abs(vg * gy + wg * gz)))
        / problem.forcing,
        "shear_rate_change": float(np.max(np.sqrt(2 * gvy**2 + 2 * gwz**2
                                                  + (gvz + gwy)**2)) / max(rate.max(), 1e-300)),
        "tension_fraction": tension,
    }
    return SecondaryFlow(grid, vv, ww, psi, pi_nodes, zs.copy(), deflection, float(net),
                         forcing_density, residual, neglected, time.perf_counter() - t0,
                         unknowns)


def _stokes(grid, ops, eta, s_yy, s_yz, s_zz):
    """Solve ∇·(η A(v)) − ∇π + ∇·S = 0, ∇·v = 0 (weak form, Q1-iso-Q2/Q1) for the forcing
    stress S given at the Gauss points of the velocity grid ``grid`` (the part-1 grid, even cell
    counts); returns v, w (nodes), π dofs (pinned, constant arbitrary), the pressure basis, the
    element loads, the size of the saddle-point system and the relative residual."""
    iv, iw, nvel = _velocity_dofs(grid)
    pdofs, pvals, npres = _pressure_basis(grid)
    nodes = ops.element_nodes
    ny_, nz_ = ops.grad_y, ops.grad_z  # (e, q, a)
    we = ops.weight * eta
    kyy = np.einsum("eq,eqa,eqb->eab", we, ny_, ny_)
    kzz = np.einsum("eq,eqa,eqb->eab", we, nz_, nz_)
    kzy = np.einsum("eq,eqa,eqb->eab", we, nz_, ny_)  # ∫η ∂zNa ∂yNb
    lv, lw = iv[nodes], iw[nodes]

    def block(li, lj, ke):
        return (np.repeat(li, 4, axis=1).ravel(), np.tile(lj, (1, 4)).ravel(), ke.ravel())

    parts = [block(lv, lv, 2 * kyy + kzz), block(lv, lw, kzy), block(lw, lv,
             np.transpose(kzy, (0, 2, 1))), block(lw, lw, kyy + 2 * kzz)]
    # divergence: D_qa = −∫ Q_q ∂N_a
    dy = -np.einsum("eq,eqk,eqa->eka", ops.weight, pvals, ny_)
    dz = -np.einsum("eq,eqk,eqa->eka", ops.weight, pvals, nz_)
    prow = np.repeat(pdofs, 4, axis=1).ravel()
    for lcol, de in ((lv, dy), (lw, dz)):
        col = np.tile(lcol, (1, 4)).ravel()
        ok = col >= 0
        parts.append((col[ok], nvel + prow[ok], de.ravel()[ok]))
        parts.append((nvel + prow[ok], col[ok], de.ravel()[ok]))
    # pin the first pressure dof (the constant is fixed afterwards by ∫ δh dz = 0)
    rows = np.concatenate([p[0] for p in parts])
    cols = np.concatenate([p[1] for p in parts])
    vals = np.concatenate([p[2] for p in parts])
    pin = nvel
    keep = (rows >= 0) & (cols >= 0) & (rows != pin) & (cols != pin)
    n = nvel + npres
    rows = np.concatenate([rows[keep], [pin]])
    cols = np.concatenate([cols[keep], [pin]])
    vals = np.concatenate([vals[keep], [1.0]])
    matrix = sp.coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsc()
    # load: b = −∫ S:∇φ
    fy = -(np.einsum("eq,eqa->ea", ops.weight * s_yy, ny_)
           + np.einsum("eq,eqa->ea", ops.weight * s_yz, nz_))
    fz = -(np.einsum("eq,eqa->ea", ops.weight * s_yz, ny_)
           + np.einsum("eq,eqa->ea", ops.weight * s_zz, nz_))
    rhs = np.zeros(n)
    for loc, fe in ((lv, fy), (lw, fz)):
        ok = loc >= 0
        np.add.at(rhs, loc[ok], fe[ok])
    x, residual = _saddle_solve(matrix, rhs)
    nn = grid.node_count
    v = np.zeros(nn)
    w = np.zeros(nn)
    v[iv >= 0] = x[iv[iv >= 0]]
    w[iw >= 0] = x[iw[iw >= 0]]
    pi_dof = x[nvel:]
    return v, w, pi_dof, pvals, pdofs, fy, fz, n, residual


# (ordering, diagonal-pivot threshold, SuperLU SymmetricMode): the symmetric minimum-degree
# ordering with diagonal pivots first, then threshold partial pivoting with MMD_ATA (4× slower at
# 200 × 100, but needs no nonzero diagonal)
_SADDLE_FACTORISATIONS = (("MMD_AT_PLUS_A", 0.0, True), ("MMD_ATA", 1.0, False))


def _saddle_solve(matrix: sp.csc_matrix, rhs: np.ndarray, refinements: int = 3
                  ) -> tuple[np.ndarray, float]:
    """Solve the symmetric saddle-point system by sparse LU (SuperLU) with up to
    ``refinements`` steps of iterative refinement while |r|/|b| > 1e-12; returns x and |r|/|b|.

    The first factorisation orders A + Aᵀ by minimum degree and takes the diagonal pivots
    (SymmetricMode, threshold 0; SuperLU still pivots off the diagonal where a pivot is exactly
    0, as the zero pressure block can give), which keeps the fill of a symmetric ordering. Its
    stability is not guaranteed, so the residual decides: above 1e-10 after refinement, the
    system is refactorised with threshold partial pivoting (MMD_ATA ordering).

    Raises
    ------
    ConvergenceError
        If no factorisation reaches |r|/|b| <= 1e-8.
    """
    bnorm = float(np.linalg.norm(rhs)) or 1.0
    best = (None, np.inf)
    failure = ""
    for spec, threshold, symmetric in _SADDLE_FACTORISATIONS:
        try:
            lu = spla.splu(matrix, permc_spec=spec, diag_pivot_thresh=threshold,
                           options={"SymmetricMode": symmetric})
        except RuntimeError as exc:  # singular factor
            failure = f"sparse LU ({spec}) failed: {exc}"
            continue
        x = lu.solve(rhs)
        residual = np.inf
        for step in range(refinements + 1):
            r = rhs - matrix @ x
            residual = float(np.linalg.norm(r)) / bnorm
            if not np.isfinite(residual) or residual <= 1e-12 or step == refinements:
                break
            x = x + lu.solve(r)
        if residual < best[1]:
            best = (x, residual)
        if residual <= 1e-10:
            break
    x, residual = best
    if x is None or not residual <= 1e-8:
        raise ConvergenceError("secondary-flow Stokes solve", len(_SADDLE_FACTORISATIONS),
                               float(residual), 1e-8,
                               failure or "direct solve residual too large")
    return x, residual



def _stream_function(grid: SectionGrid, ops: ElementOperators, v: np.ndarray, w: np.ndarray
                     ) -> np.ndarray:
    """ψ (m² s⁻¹): ∫ ∇ψ·∇χ = ∫ (w ∂yχ − v ∂zχ) for all Q1 χ vanishing on the boundary, ψ = 0
    there (the Galerkin projection of (ψ_y, ψ_z) = (w, −v), model.md's convention)."""
    fixed = grid.dirichlet.ravel().copy()
    fixed[: grid.nz + 1] = True
    index = np.full(grid.node_count, -1, dtype=np.int64)
    index[~fixed] = np.arange(int((~fixed).sum()))
    loc = index[ops.element_nodes]
    ke = np.einsum("eq,eqk->ek", ops.weight, ops.gradient_products)
    rows, cols = np.repeat(loc, 4, axis=1).ravel(), np.tile(loc, (1, 4)).ravel()
    nfree = int((~fixed).sum())
    lap = _scatter(rows, cols, ke.ravel(), (nfree, nfree))
    vg, wg = ops.values(v), ops.values(w)
    fe = (np.einsum("eq,eqa->ea", ops.weight * wg, ops.grad_y)
          - np.einsum("eq,eqa->ea", ops.weight * vg, ops.grad_z))
    rhs = np.zeros(nfree)
    ok = loc >= 0
    np.add.at(rhs, loc[ok], fe[ok])
    psi = np.zeros(grid.node_count)
    # symmetric positive definite: symmetric minimum-degree ordering, diagonal pivots
    lu = spla.splu(lap.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    psi[~fixed] = lu.solve(rhs)
    return psi.reshape(grid.ny + 1, grid.nz + 1)


def secondary_dataset(solution: Any, flow: SecondaryFlow):
    """The part-1 Dataset of ``solution`` plus the secondary-flow fields of ``flow``: v, w, ψ and
    the pressure correction π on the part-1 nodes (dimensions ``s``, ``zeta``), the surface
    deflection H(z) − H0 (``zeta``), the vortex centres and strengths (dimension ``vortex``: the
    regions above :data:`VORTEX_FRACTION` of max|ψ|, stored as an attribute), the weak cells
    (dimension ``weak_cell``) and the measured neglected terms (attributes).
    ``z_fine``/``y_fine`` are the velocity-grid node positions; the velocity
    grid is the part-1 grid, so they equal ``z``/``y`` (kept for readers of the older layout,
    where the velocity grid was refined).
    """
    import xarray as xr

    ds = solution.to_dataset()
    g = flow.grid
    vortices = flow.vortices()
    weak = flow.weak_cells()
    nodes = ("s", "zeta")
    extra = xr.Dataset(
        data_vars=dict(
            v=(nodes, flow.v, {"units": "m s-1", "long_name": "bed-normal secondary velocity"}),
            w=(nodes, flow.w, {"units": "m s-1", "long_name": "cross-slope secondary velocity"}),
            stream_function=(nodes, flow.stream_function,
                             {"units": "m2 s-1", "long_name": "psi, w = dpsi/dy, v = -dpsi/dz "
                                                     "(psi > 0 anticlockwise, z right, y up)"}),
            z_fine=(nodes, g.z, {"units": "m", "long_name": "velocity-grid node z (= z)"}),
            y_fine=(nodes, g.y, {"units": "m", "long_name": "velocity-grid node y (= y)"}),
            pressure_correction=(nodes, flow.pressure_correction,
                                 {"units": "Pa", "long_name": "pressure correction pi "
                                                              "(first order in amplitude)"}),
            surface_deflection=(("zeta",), flow.surface_deflection,
                                {"units": "m", "long_name": "H(z) - H0, zero mean"}),
            vortex_z=(("vortex",), np.array([v["z"] for v in vortices]), {"units": "m"}),
            vortex_y=(("vortex",), np.array([v["y"] for v in vortices]), {"units": "m"}),
            vortex_strength=(("vortex",), np.array([v["strength"] for v in vortices]),
                             {"units": "m2 s-1", "long_name": "psi at the vortex centre"}),
            weak_cell_z=(("weak_cell",), np.array([c["z"] for c in weak]), {"units": "m"}),
            weak_cell_y=(("weak_cell",), np.array([c["y"] for c in weak]), {"units": "m"}),
            weak_cell_strength=(("weak_cell",), np.array([c["strength"] for c in weak]),
                                {"units": "m2 s-1",
                                 "long_name": "psi at the centre of a weak cell (not a vortex)"}),
        ),
    )
    ds = ds.merge(extra)
    ds.attrs["title"] = "camber cross-section flow with first-order secondary flow (part 2)"
    ds.attrs["secondary_formulation"] = ("first order in the secondary-flow amplitude, "
                                         "Q1-iso-Q2/Q1 Stokes (velocity on the part-1 grid, "
                                         "pressure on it coarsened 2 x 2); "
                                         "docs/numerics/section_secondary.md")
    ds.attrs["vortex_threshold_fraction_of_max_psi"] = VORTEX_FRACTION
    ds.attrs["weak_cell_threshold_fraction_of_max_psi"] = WEAK_CELL_FRACTION
    ds.attrs["surface_deflection_centre_minus_edge_m"] = flow.deflection_range
    ds.attrs["secondary_net_cross_flux_m3_s"] = flow.net_cross_flux
    ds.attrs["secondary_relative_residual"] = flow.residual
    for key, value in flow.neglected.items():
        ds.attrs[f"neglected_{key}"] = float(value)
    return ds
