"""Galerkin bilinear (Q1) finite elements on the mapped structured grid, and the exact Newton
linearisation of the down-slope balance for any rheology.

Weak form of ∇·q + f = 0 (f = ρ g sin θ, q = (σxy, σxz)) with u = 0 on the rigid no-slip
boundary, q·n = 0 on the free surface and, on Coulomb walls, q·n = −μ_w p u/sqrt(u² + u_ε²)::

    R_a(u) = Σ_e Σ_q w_q |J| [ η(γ̇) ∇u·∇N_a − f N_a ] + Σ_wall Σ_q w_q |J_1| μ_w p ŝ(u) N_a = 0

with q = η(γ̇) ∇u, η = τ(γ̇, p)/γ̇_δ, γ̇ = |∇u|, γ̇_δ = sqrt(γ̇² + δ²), τ the law's viscometric
shear stress and δ its shear-rate regularisation (0 if it has none). The exact Jacobian is

    K_ab = Σ w |J| [ η ∇N_a·∇N_b + κ (∇u·∇N_a)(∇u·∇N_b) ] + Σ_wall w |J_1| μ_w p ŝ'(u) N_a N_b,
    κ = (dη/dγ̇)/γ̇ = (τ' γ̇_δ² − τ γ̇) / (γ̇ γ̇_δ³),   τ' = dτ/dγ̇ at fixed p,

symmetric, and positive definite wherever τ is increasing (see docs/numerics/section.md).

The primal–dual tangent (Chan, Golub & Mulet 1999, for total variation; see
:mod:`camber.section.primal_dual`) replaces one factor ∇u/γ̇_δ of the κ term by a separate
direction field w at the Gauss points (|w| <= 1)::

    K^pd_ab = Σ w |J| [ η ∇N_a·∇N_b + κ γ̇_δ (w·∇N_a)(∇u·∇N_b) ] + (wall term),

the exact Jacobian of the (u, w) system after w is eliminated; K^pd = K when w = ∇u/γ̇_δ.
Quadrature: 2 × 2 Gauss points per element, 2 per wall edge. Everything is vectorised over
elements; the sparse pattern and the scatter map into CSR storage are built once per grid.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp

from camber.section.geometry import SectionGrid
from camber.section.pressure import pressure_sensitivity, viscometric_pressure_derivative

__all__ = ["ElementOperators", "effective_viscosity"]

_G = 1.0 / np.sqrt(3.0)
_QP = np.array([[-_G, -_G], [_G, -_G], [_G, _G], [-_G, _G]])  # (ξ, η) Gauss points
# local node order: 0 (i, j), 1 (i, j+1), 2 (i+1, j+1), 3 (i+1, j); ξ along j, η along i
_XI = np.array([-1.0, 1.0, 1.0, -1.0])
_ETA = np.array([-1.0, -1.0, 1.0, 1.0])


def _shape(xi: np.ndarray, eta: np.ndarray):
    """Bilinear shape functions and their reference derivatives at points (ξ, η)."""
    xi = np.asarray(xi)[..., None]
    eta = np.asarray(eta)[..., None]
    n = 0.25 * (1 + _XI * xi) * (1 + _ETA * eta)
    dxi = 0.25 * _XI * (1 + _ETA * eta)
    deta = 0.25 * _ETA * (1 + _XI * xi)
    return n, dxi, deta


def effective_viscosity(law: Any, shear_rate: np.ndarray, pressure: np.ndarray,
                        with_derivative: bool = True, shear_stress: np.ndarray | None = None):
    """η = τ/γ̇_δ (Pa s) and κ = (dη/dγ̇)/γ̇ (Pa s³) from the law's viscometric functions.

    Uses only ``law.viscometric(γ̇, p)``, ``law.viscometric_derivative(γ̇, p)`` and the law's
    ``shear_rate_regularisation`` δ (s⁻¹; absent or None means 0): the solver never asks what
    law it is. Where γ̇_δ = 0 (δ = 0 and no shear), η is the limit dτ/dγ̇ and κ is set to 0 (it
    multiplies ∇u∇uᵀ = 0 there). ``shear_stress``: τ(γ̇, p) if the caller already has it.
    """
    delta = float(getattr(law, "shear_rate_regularisation", None) or 0.0)
    g = np.asarray(shear_rate, dtype=float)
    if shear_stress is None:
        shear_stress = law.viscometric(g, pressure).shear_stress
    tau = np.broadcast_to(np.asarray(shear_stress, dtype=float), g.shape)
    g_delta = np.sqrt(g**2 + delta**2)
    positive = g_delta > 0
    safe = np.where(positive, g_delta, 1.0)
    if not with_derivative and np.all(positive):
        return tau / safe, None
    dtau = np.asarray(law.viscometric_derivative(g, pressure).shear_stress, dtype=float)
    dtau = np.broadcast_to(dtau, g.shape)
    eta = np.where(positive, tau / safe, dtau)
    if not with_derivative:
        return eta, None
    sheared = g > 0
    g_safe = np.where(sheared, g, 1.0)
    with np.errstate(over="ignore", invalid="ignore"):  # a wild trial step: inf, rejected
        kappa = np.where(sheared, (dtau * safe**2 - tau * g) / (g_safe * safe**3), 0.0)
    return eta, kappa


def _stencil_pattern(grid: SectionGrid, free_index: np.ndarray, nodes_t: np.ndarray):
    """CSR pattern of the Q1 matrices on the structured grid, and the scatter map.

    Free node (i, j) couples with the free nodes (i + di, j + dj), di, dj ∈ {−1, 0, 1} (all
    share an element). Slot (di + 1)·3 + (dj + 1) of row r orders its columns, since the free
    nodes are numbered row by row. The element entry (a, b, e) goes to the slot fixed by the
    offset between local nodes a and b. Returns (pattern, scatter, keep), ``scatter`` in
    (a, b, e) order with entries that touch a Dirichlet node sent to one extra bin
    (``pattern.nnz``), ``keep`` marking the others.
    """
    ny, nz = grid.ny, grid.nz
    free2 = (free_index >= 0).reshape(ny + 1, nz + 1)
    padded = np.zeros((ny + 3, nz + 3), dtype=bool)
    padded[1:-1, 1:-1] = free2
    rows_i, rows_j = np.nonzero(free2)  # row-major: the free numbering
    present = np.stack([padded[rows_i + 1 + di, rows_j + 1 + dj]
                        for di in (-1, 0, 1) for dj in (-1, 0, 1)], axis=1)  # (nfree, 9)
    counts = present.sum(axis=1)
    indptr = np.zeros(present.shape[0] + 1, dtype=np.int64)
    np.cumsum(counts, out=indptr[1:])
    position = np.cumsum(present.ravel()).reshape(present.shape) - 1
    ncols = nz + 1
    columns = []
    for k, (di, dj) in enumerate((di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1)):
        take = present[:, k]
        columns.append((position[take, k],
                        free_index[(rows_i[take] + di) * ncols + rows_j[take] + dj]))
    indices = np.empty(int(indptr[-1]), dtype=np.int32)
    for pos, col in columns:
        indices[pos] = col
    pattern = sp.csr_matrix((np.zeros(indices.size), indices, indptr.astype(np.int32)),
                            shape=(present.shape[0], present.shape[0]))
    loc = free_index[nodes_t]  # (a, e)
    # local node offsets (di, dj) in the element: 0 (0, 0), 1 (0, 1), 2 (1, 1), 3 (1, 0)
    off_i, off_j = np.array([0, 0, 1, 1]), np.array([0, 1, 1, 0])
    slot = (off_i[None, :] - off_i[:, None] + 1) * 3 + (off_j[None, :] - off_j[:, None] + 1)
    free_e = loc >= 0
    safe = np.where(free_e, loc, 0)
    scatter = np.empty((4, 4, loc.shape[1]), dtype=np.int64)
    keep = np.empty((4, 4, loc.shape[1]), dtype=bool)
    for a in range(4):
        for b in range(4):
            np.logical_and(free_e[a], free_e[b], out=keep[a, b])
            scatter[a, b] = np.where(keep[a, b], position[safe[a], slot[a, b]], indices.size)
    return pattern, scatter.reshape(-1), keep.reshape(-1)


@dataclass(frozen=True, eq=False)
class ElementOperators:
    """Precomputed geometry of the Q1 discretisation on one grid.

    Attributes (e elements, q = 4 Gauss points, a = 4 local nodes)
    ----------
    grad_z, grad_y
        ∂N_a/∂z, ∂N_a/∂y at the Gauss points (m⁻¹), shape (e, q, a).
    weight
        w_q |J| (m²), shape (e, q).
    shape_values
        N_a at the Gauss points, shape (q, a).
    y_gauss, z_gauss
        Coordinates of the Gauss points (m), shape (e, q).
    scatter
        Position in the CSR data of K of every element-matrix entry, in (a, b, e) order.

    The (e, …) arrays are transposed views of element-index-last storage (see :meth:`build`).
    """

    grid: SectionGrid
    element_nodes: np.ndarray = field(repr=False)
    grad_z: np.ndarray = field(repr=False)
    grad_y: np.ndarray = field(repr=False)
    weight: np.ndarray = field(repr=False)
    shape_values: np.ndarray = field(repr=False)
    y_gauss: np.ndarray = field(repr=False)
    z_gauss: np.ndarray = field(repr=False)
    free_index: np.ndarray = field(repr=False)
    free_nodes: np.ndarray = field(repr=False)
    pattern: sp.csr_matrix = field(repr=False)
    scatter: np.ndarray = field(repr=False)
    scatter_keep: np.ndarray = field(repr=False)
    wall: dict | None = field(repr=False, default=None)

    @classmethod
    def build(cls, grid: SectionGrid) -> ElementOperators:
        """Geometry of ``grid``. The (e, …) arrays are stored element-index-last ((q, a, e),
        (q, e), contiguous in e) and exposed as transposed views of shape (e, q, a) and (e, q):
        the assembly then works on long contiguous rows, and nothing is stored twice."""
        ny, nz = grid.ny, grid.nz
        ncols = nz + 1
        ii, jj = np.meshgrid(np.arange(ny), np.arange(nz), indexing="ij")
        base = (ii * ncols + jj).ravel()
        nodes_t = np.stack([base, base + 1, base + ncols + 1, base + ncols])  # (4, e)
        zn = grid.z.ravel()[nodes_t]  # (a, e)
        yn = grid.y.ravel()[nodes_t]
        n, dxi, deta = _shape(_QP[:, 0], _QP[:, 1])  # (q, a)
        z_xi = np.einsum("qa,ae->qe", dxi, zn)  # (q, e)
        z_eta = np.einsum("qa,ae->qe", deta, zn)
        y_xi = np.einsum("qa,ae->qe", dxi, yn)
        y_eta = np.einsum("qa,ae->qe", deta, yn)
        det = z_xi * y_eta - z_eta * y_xi
        # inverse-transpose map of reference gradients to (∂/∂z, ∂/∂y), (q, a, e)
        with np.errstate(divide="ignore", invalid="ignore"):
            gz = ((y_eta[:, None] * dxi[:, :, None] - y_xi[:, None] * deta[:, :, None])
                  / det[:, None])
            gy = ((-z_eta[:, None] * dxi[:, :, None] + z_xi[:, None] * deta[:, :, None])
                  / det[:, None])
        weight = np.abs(det)  # Gauss weights are 1 for 2 × 2
        free = ~grid.dirichlet.ravel()
        free_index = np.full(grid.node_count, -1, dtype=np.int64)
        free_nodes = np.flatnonzero(free)
        free_index[free_nodes] = np.arange(free_nodes.size)
        pattern, scatter, keep = _stencil_pattern(grid, free_index, nodes_t)
        wall = cls._wall_edges(grid, free_index, pattern) if grid.coulomb_walls else None
        return cls(grid, nodes_t.T, gz.transpose(2, 0, 1), gy.transpose(2, 0, 1), weight.T, n,
                   np.einsum("qa,ae->qe", n, yn).T, np.einsum("qa,ae->qe", n, zn).T,
                   free_index, free_nodes, pattern, scatter, keep, wall)

    @staticmethod
    def _wall_edges(grid: SectionGrid, free_index: np.ndarray, pattern: sp.csr_matrix) -> dict:
        """Wall edges (vertical walls at j = 0 and j = n_z): 2 Gauss points each, and the
        position in K's CSR data of every free–free entry of their 2 × 2 edge matrices (the
        edge couplings are in the 9-point pattern, so K keeps the grid's fixed pattern)."""
        ncols = grid.nz + 1
        i = np.arange(grid.ny)
        nodes = []
        for j in (0, grid.nz):
            nodes.append(np.stack([i * ncols + j, (i + 1) * ncols + j], axis=1))
        nodes = np.concatenate(nodes)  # (edges, 2)
        ya = grid.y.ravel()[nodes]
        length = np.abs(ya[:, 1] - ya[:, 0])
        t = np.array([-_G, _G])
        n = np.stack([(1 - t) / 2, (1 + t) / 2], axis=1)  # (q, 2)
        loc = free_index[nodes]
        rows = np.repeat(loc, 2, axis=1).ravel()  # entry (edge, a, b) in C order
        cols = np.tile(loc, (1, 2)).ravel()
        ok = (rows >= 0) & (cols >= 0)
        nfree = pattern.shape[0]
        keys = (np.repeat(np.arange(nfree, dtype=np.int64), np.diff(pattern.indptr)) * nfree
                + pattern.indices)  # sorted: rows ascending, columns sorted within a row
        wanted = rows[ok].astype(np.int64) * nfree + cols[ok]
        position = np.searchsorted(keys, wanted)
        if not np.array_equal(keys[np.minimum(position, keys.size - 1)], wanted):
            raise AssertionError("a wall-edge coupling is outside the 9-point pattern")
        return {"nodes": nodes, "loc": loc, "shape": n,
                "weight": 0.5 * length[:, None] * np.ones((1, 2)), "y": ya @ n.T,
                "matrix_entries": ok, "matrix_position": position}

    @property
    def gradient_products(self) -> np.ndarray:
        """∇N_a·∇N_b at the Gauss points (m⁻²), shape (e, q, 16); computed once, cached.
        (For part 2's stream function; the down-slope assembly does not use it.)"""
        cached = self.__dict__.get("_gradient_products")
        if cached is None:
            gz, gy = self.grad_z, self.grad_y
            cached = (gz[..., :, None] * gz[..., None, :]
                      + gy[..., :, None] * gy[..., None, :]).reshape(gz.shape[0], 4, 16)
            self.__dict__["_gradient_products"] = cached
        return cached

    # --- fields at the Gauss points -----------------------------------------------------------
    def full_field(self, free_values: np.ndarray) -> np.ndarray:
        u = np.zeros(self.grid.node_count)
        u[self.free_nodes] = free_values
        return u

    def gradient(self, u_nodes: np.ndarray):
        """(∂u/∂z, ∂u/∂y) at the Gauss points (s⁻¹), each (e, q) (a view of a (q, e) array)."""
        ue = u_nodes[self.element_nodes.T]  # (a, e)
        gz, gy = self.grad_z.transpose(1, 2, 0), self.grad_y.transpose(1, 2, 0)  # (q, a, e)
        return (np.einsum("qae,ae->qe", gz, ue).T, np.einsum("qae,ae->qe", gy, ue).T)

    def values(self, u_nodes: np.ndarray) -> np.ndarray:
        """u at the Gauss points, (e, q)."""
        return np.einsum("qa,ae->qe", self.shape_values, u_nodes[self.element_nodes.T]).T

    # --- residual and Jacobian ----------------------------------------------------------------
    @property
    def load_shape(self) -> np.ndarray:
        """Σ_q w_q |J| N_a per element (m²), shape (e, a); geometry only, computed once."""
        cached = self.__dict__.get("_load_shape")
        if cached is None:
            cached = np.einsum("qe,qa->ae", self.weight.T, self.shape_values).T
            self.__dict__["_load_shape"] = cached
        return cached

    def assemble(self, law: Any, u_free: np.ndarray, pressure: np.ndarray, forcing: float,
                 wall_pressure: np.ndarray | None = None, wall_friction: float = 0.0,
                 slip_regularisation: float = 1.0, jacobian: bool = True,
                 picard: bool = False, gradient: tuple | None = None,
                 direction: tuple | None = None, shear_stress: np.ndarray | None = None,
                 pressure_tangent: bool = False):
        """Residual R (N) and, if asked, the Jacobian K (CSR, N m⁻¹ per unit length).

        ``pressure`` is p at the Gauss points (Pa, (e, q)); ``forcing`` f = ρ g sin θ (Pa m⁻¹).
        ``picard=True`` gives the Kačanov (secant) matrix instead: κ = 0 and the wall term
        μ_w p/sqrt(u² + u_ε²), symmetric positive definite for any iterate. ``gradient``:
        (∂u/∂z, ∂u/∂y) at the Gauss points if already computed. ``direction``: the dual
        field (w_z, w_y) at the Gauss points ((e, q) each, dimensionless); K is then the
        primal–dual tangent K^pd of the module docstring (not symmetric unless
        w = ∇u/γ̇_δ). The residual does not depend on it. ``shear_stress``: τ(γ̇, p) at the
        Gauss points if already computed
        (:func:`camber.section.pressure.pressure_and_shear_stress`). ``pressure_tangent``:
        K is the derivative of R(u, p(u)) with p from the bed-normal balance, i.e. D gains
        (∂η/∂p) ∇u (∂p/∂∇u)ᵀ (:func:`camber.section.pressure.pressure_sensitivity`; not
        symmetric; nothing is added for a law with N2 ≡ 0); else K is the tangent at fixed p.

        The element matrices are K_e,ab = Σ_q w_q |J| ∇N_a·D_q ∇N_b with the 2 × 2 tangent
        D = η 1 + κ ∇u ∇uᵀ, built from elementwise products, one Gauss point at a time (no
        BLAS call on 4 × 4 blocks, which a multithreaded BLAS makes slower; no (e, q, 16) array).
        """
        u = self.full_field(u_free)
        gz, gy = self.gradient(u) if gradient is None else gradient
        rate = np.sqrt(gz**2 + gy**2)
        eta, kappa = effective_viscosity(law, rate, pressure, with_derivative=jacobian,
                                         shear_stress=shear_stress)
        sensitivity = None
        if jacobian and pressure_tangent and not picard:
            sensitivity = self._pressure_terms(law, gz, gy, rate, pressure)
        # (q, e) / (q, a, e) layout: contiguous in e (views when the inputs came from gradient())
        gz, gy = gz.T, gy.T
        weta = (self.weight * eta).T
        grad_z, grad_y = self.grad_z.transpose(1, 2, 0), self.grad_y.transpose(1, 2, 0)
        # element residual Σ_q w η ∇u·∇N_a − f Σ_q w N_a, shape (a, e)
        re = -forcing * self.load_shape.T
        for q in range(gz.shape[0]):
            re += (weta[q] * gz[q]) * grad_z[q] + (weta[q] * gy[q]) * grad_y[q]
        residual = self._scatter_vector(re.T)
        k = None
        if jacobian:
            ke = np.zeros((4, 4, gz.shape[1]))
            wkappa = None if picard else (self.weight * kappa).T
            # the vector that multiplies κ (∇u·∇N_b): ∇u (exact), or γ̇_δ w (primal–dual)
            if wkappa is None or direction is None:
                vz, vy = gz, gy
            else:
                delta = float(getattr(law, "shear_rate_regularisation", None) or 0.0)
                g_delta = np.sqrt(rate**2 + delta**2).T
                vz, vy = g_delta * direction[0].T, g_delta * direction[1].T
            for q in range(gz.shape[0]):
                nz_, ny_ = grad_z[q], grad_y[q]  # (a, e)
                if wkappa is None:
                    az = weta[q] * nz_
                    ay = weta[q] * ny_
                else:
                    # D ∇N_b = η ∇N_b + κ (∇u·∇N_b) v, v = ∇u or γ̇_δ w
                    wk = wkappa[q] * (gz[q] * nz_ + gy[q] * ny_)
                    az = weta[q] * nz_ + vz[q] * wk
                    ay = weta[q] * ny_ + vy[q] * wk
                if sensitivity is not None:
                    # + (∂η/∂p) ∇u (∂p/∂∇u · ∇N_b)
                    wp = sensitivity[0][q] * nz_ + sensitivity[1][q] * ny_
                    az = az + gz[q] * wp
                    ay = ay + gy[q] * wp
                ke += nz_[:, None] * az[None, :]
                ke += ny_[:, None] * ay[None, :]
            data = np.bincount(self.scatter, weights=ke.reshape(-1),
                               minlength=self.pattern.nnz + 1)[:-1]
            del ke
            k = sp.csr_matrix((data, self.pattern.indices, self.pattern.indptr),
                              shape=self.pattern.shape)
        if self.wall is not None and wall_friction > 0:
            rw, kw = self._wall_terms(u, wall_pressure, wall_friction, slip_regularisation,
                                      jacobian, picard)
            residual += rw
            if jacobian:  # into K's own data: its pattern stays the grid's fixed one
                k.data += np.bincount(self.wall["matrix_position"], weights=kw,
                                      minlength=k.nnz)
        return residual, k

    def _pressure_terms(self, law, gz, gy, rate, pressure):
        """w (∂η/∂p) ∂p/∂u_z and w (∂η/∂p) ∂p/∂u_y at the Gauss points, (q, e) each, or None
        for a law with N2 ≡ 0 (η = τ/γ̇_δ, ∂η/∂p = (∂τ/∂p)/γ̇_δ)."""
        sens = pressure_sensitivity(law, gz, gy, pressure)
        if sens is None:
            return None
        delta = float(getattr(law, "shear_rate_regularisation", None) or 0.0)
        g_delta = np.sqrt(rate**2 + delta**2)
        dtau_dp = np.asarray(viscometric_pressure_derivative(law, rate, pressure).shear_stress,
                             dtype=float)
        positive = g_delta > 0
        eta_p = np.where(positive, dtau_dp / np.where(positive, g_delta, 1.0), 0.0)
        scale = self.weight * eta_p
        return (scale * sens[0]).T, (scale * sens[1]).T

    def _scatter_vector(self, element_vector: np.ndarray) -> np.ndarray:
        """Σ over elements of an (e, a) array into the free nodes (Dirichlet entries dropped)."""
        loc = self.__dict__.get("_vector_scatter")
        if loc is None:  # (a, e) order; Dirichlet nodes go to one extra bin
            loc = self.free_index[self.element_nodes.T].ravel()
            loc = np.where(loc >= 0, loc, self.free_nodes.size)
            self.__dict__["_vector_scatter"] = loc
        return np.bincount(loc, weights=element_vector.T.ravel(),
                           minlength=self.free_nodes.size + 1)[:-1]

    def _wall_terms(self, u, wall_pressure, wall_friction, eps, jacobian, picard=False):
        w = self.wall
        uq = u[w["nodes"]] @ w["shape"].T  # (edges, q)
        root = np.sqrt(uq**2 + eps**2)
        slip = uq / root
        fw = w["weight"] * wall_friction * wall_pressure
        re = (fw * slip) @ w["shape"]  # (edges, 2)
        loc = w["loc"].ravel()
        keep = loc >= 0
        rw = np.bincount(loc[keep], weights=re.ravel()[keep], minlength=self.free_nodes.size)
        kw = None
        if jacobian:  # the free–free entries of the edge matrices, in wall["matrix_position"]
            ds = 1.0 / root if picard else eps**2 / root**3
            ke = np.einsum("eq,qa,qb->eab", fw * ds, w["shape"], w["shape"])
            kw = ke.ravel()[w["matrix_entries"]]
        return rw, kw

    def load_norm(self, forcing: float) -> float:
        """|F| of the body-force load vector (N), the scale of the relative residual."""
        return float(np.linalg.norm(self._scatter_vector(forcing * self.load_shape)))

    def integrate(self, values_gauss: np.ndarray) -> float:
        """∫ v dA (m² × units of v) by the element quadrature."""
        return float(np.sum(self.weight * values_gauss))
