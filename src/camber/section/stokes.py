"""The Q1-iso-Q2 / Q1 Stokes problem of the secondary flow and its saddle-point solve.

Weak form of ∇·(η (∇v + ∇vᵀ)) − ∇π + ∇·S = 0, ∇·v = 0 for a forcing stress S given at the
Gauss points, v = 0 on the rigid boundary, v_y = 0 on the flat surface (Bercovier & Pironneau
1979): velocity Q1 on the part-1 grid, pressure Q1 on that grid coarsened 2 × 2, in the
computational coordinates (s, ζ); one sparse direct solve (SuperLU) with iterative refinement
(docs/numerics/section_secondary.md §2).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from camber.errors import ConvergenceError
from camber.section.discretisation import GAUSS_POINTS, bilinear_shape
from camber.section.geometry import SectionGrid

__all__ = ["stokes_solve", "saddle_solve", "pressure_node_dofs", "pressure_basis",
           "velocity_dofs", "SADDLE_FACTORISATIONS"]


def pressure_node_dofs(grid: SectionGrid) -> np.ndarray:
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


def pressure_basis(grid: SectionGrid) -> tuple[np.ndarray, np.ndarray, int]:
    """Q1 pressure basis of the 2 × 2-coarsened grid at the part-1 Gauss points: (dof indices
    (e, 4), values (e, q, 4), number of pressure dofs)."""
    node_dof = pressure_node_dofs(grid)
    # part-1 element (I, J) = (2i + a, 2j + c) lies in pressure cell (i, j)
    fi, fj = np.meshgrid(np.arange(grid.ny), np.arange(grid.nz), indexing="ij")
    ci, cj = fi // 2, fj // 2
    a, c = fi % 2, fj % 2
    dofs = np.stack([node_dof[ci, cj], node_dof[ci, cj + 1], node_dof[ci + 1, cj + 1],
                     node_dof[ci + 1, cj]], axis=-1).reshape(-1, 4)
    xi = 0.5 * (GAUSS_POINTS[None, :, 0] + (2 * c.reshape(-1, 1) - 1))
    eta = 0.5 * (GAUSS_POINTS[None, :, 1] + (2 * a.reshape(-1, 1) - 1))
    values, _, _ = bilinear_shape(xi, eta)
    return dofs, values, int(node_dof.max()) + 1


def velocity_dofs(grid: SectionGrid):
    """Free dof maps of v (y component) and w (z component): −1 where fixed."""
    n = grid.node_count
    fixed_w = grid.dirichlet.ravel().copy()
    fixed_v = fixed_w.copy()
    fixed_v[: grid.nz + 1] = True  # v_y = 0 on the flat surface (kinematic condition)
    index = np.full(2 * n, -1, dtype=np.int64)
    free = np.concatenate([~fixed_v, ~fixed_w])
    index[free] = np.arange(int(free.sum()))
    return index[:n], index[n:], int(free.sum())


def stokes_solve(grid, ops, eta, s_yy, s_yz, s_zz):
    """Solve ∇·(η A(v)) − ∇π + ∇·S = 0, ∇·v = 0 (weak form, Q1-iso-Q2/Q1) for the forcing
    stress S given at the Gauss points of the velocity grid ``grid`` (the part-1 grid, even cell
    counts); returns v, w (nodes), π dofs (pinned, constant arbitrary), the pressure basis, the
    element loads, the size of the saddle-point system and the relative residual."""
    iv, iw, nvel = velocity_dofs(grid)
    pdofs, pvals, npres = pressure_basis(grid)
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
    x, residual = saddle_solve(matrix, rhs)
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
SADDLE_FACTORISATIONS = (("MMD_AT_PLUS_A", 0.0, True), ("MMD_ATA", 1.0, False))


def saddle_solve(matrix: sp.csc_matrix, rhs: np.ndarray, refinements: int = 3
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
    for spec, threshold, symmetric in SADDLE_FACTORISATIONS:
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
        raise ConvergenceError("secondary-flow Stokes solve", len(SADDLE_FACTORISATIONS),
                               float(residual), 1e-8,
                               failure or "direct solve residual too large")
    return x, residual
