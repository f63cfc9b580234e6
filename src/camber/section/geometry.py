"""Channel cross-sections and the mapped structured grid of the section solver.

A cross-section is the region between a flat free surface y = D (part 1; part 2 deflects it) and a
rigid rough boundary: the bed y = D − b(z) for |z| <= W/2, with b(z) >= 0 the local depth, plus
vertical side walls at z = ±W/2 wherever b(±W/2) > 0 (the model's axes: y bed-normal, z across; the
deepest bed point is y = 0).

The grid is terrain-following: node (i, j) sits at z_j and y_ij = D − s_i b(z_j), with
s_i = i/n_y (s = 0 on the surface, s = 1 on the bed, the model's depth coordinate). Every shape
gives its own column positions z_j (uniform, or uniform in angle for the semicircle so that the bed
nodes are evenly spaced along the arc) as a map z(ζ) of the computational coordinate ζ ∈ [0, 1].

A :class:`Grading` replaces the uniform s_i = i/n_y and ζ_j = j/n_z by power maps that cluster
nodes at the free surface (s = t^β_s) and at both ends of the section, where the side walls (or
the bed) meet the surface (ζ = ½ (2t)^β_w, mirrored). The maps are fixed functions of t = i/n,
so the grid with half the cells is nested in the full one and the grid sequence is unchanged;
docs/numerics/section.md §3 gives the singularities they resolve and the orders measured.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from camber.errors import InputError, check_positive

__all__ = ["Rectangle", "Semicircle", "Parabola", "Tabulated", "Grading", "SectionGrid",
           "refine_nodal_values"]


@dataclass(frozen=True)
class _WidthAndDepth:
    """A shape given by its width W and its largest depth D (m), both > 0, with the columns
    spaced uniformly across W (z from −W/2 to W/2): the common part of :class:`Rectangle` and
    :class:`Parabola`."""

    width: float
    depth: float

    def __post_init__(self):
        check_positive("width", self.width)
        check_positive("depth", self.depth)

    @property
    def max_depth(self) -> float:
        return float(self.depth)

    def column_map(self, zeta: Any) -> np.ndarray:
        """z(ζ) (m) of the computational coordinate ζ ∈ [0, 1]: uniform."""
        return self.width * (np.asarray(zeta, dtype=float) - 0.5)

    def column_positions(self, nz: int) -> np.ndarray:
        return np.linspace(-self.width / 2, self.width / 2, nz + 1)


@dataclass(frozen=True)
class Rectangle(_WidthAndDepth):
    """Rectangular open channel: bed y = 0, walls z = ±W/2, surface y = D.

    Parameters
    ----------
    width
        W (m).
    depth
        D (m), the flow depth.
    wall_friction
        μ_w (dimensionless): ``None`` (default) for no-slip walls, a number >= 0 for Coulomb wall
        friction (wall shear stress μ_w p opposing the slip, as in Jop, Forterre & Pouliquen 2005).
    """

    wall_friction: float | None = None

    def __post_init__(self):
        super().__post_init__()
        if self.wall_friction is not None and not (np.isfinite(self.wall_friction)
                                                   and self.wall_friction >= 0):
            raise InputError("wall_friction", self.wall_friction, "None or a number >= 0")

    def bed_depth(self, z: Any) -> np.ndarray:
        """b(z) (m)."""
        return np.full(np.shape(z), float(self.depth))


@dataclass(frozen=True)
class Semicircle:
    """The classical tilted trough: b(z) = sqrt(R² − z²), width 2R, no side walls.

    ``column_spacing``: ``"arc"`` (default) puts the bed nodes evenly along the arc
    (z_j = R sin φ_j, φ_j uniform), which resolves the bed near its vertical tangents and gives
    second order (tests/section/test_newtonian.py); the edge cells are then slivers of aspect
    ratio ~ n_z. ``"uniform"`` spaces the columns evenly in z: cells of aspect ~ sqrt(n_z), a
    better conditioned Newton for μ(I) on fine grids, but the bilinear bed loses area near the
    edges (flux order ≈ 1.5 for a Newtonian fluid).
    """

    radius: float
    wall_friction: None = None
    column_spacing: str = "arc"

    def __post_init__(self):
        check_positive("radius", self.radius)
        if self.column_spacing not in ("arc", "uniform"):
            raise InputError("column_spacing", self.column_spacing, "'arc' or 'uniform'")

    @property
    def width(self) -> float:
        return 2 * float(self.radius)

    @property
    def max_depth(self) -> float:
        return float(self.radius)

    def bed_depth(self, z: Any) -> np.ndarray:
        z = np.asarray(z, dtype=float)
        return np.sqrt(np.clip(self.radius**2 - z**2, 0.0, None))

    def column_map(self, zeta: Any) -> np.ndarray:
        """z(ζ) (m): uniform in z, or in the polar angle (``"arc"``)."""
        zeta = np.asarray(zeta, dtype=float)
        if self.column_spacing == "uniform":
            return self.radius * (2 * zeta - 1)
        return self.radius * np.sin(np.pi * (zeta - 0.5))

    def column_positions(self, nz: int) -> np.ndarray:
        if self.column_spacing == "uniform":
            z = np.linspace(-self.radius, self.radius, nz + 1)
        else:
            z = self.radius * np.sin(np.linspace(-np.pi / 2, np.pi / 2, nz + 1))
            z[0], z[-1] = -self.radius, self.radius
        return 0.5 * (z - z[::-1])  # exactly mirror-symmetric


@dataclass(frozen=True)
class Parabola(_WidthAndDepth):
    """Parabolic channel: b(z) = D (1 − (2z/W)²), no side walls (width W, depth D in m)."""

    wall_friction: None = None

    def bed_depth(self, z: Any) -> np.ndarray:
        z = np.asarray(z, dtype=float)
        return np.clip(self.depth * (1 - (2 * z / self.width) ** 2), 0.0, None)


@dataclass(frozen=True)
class Tabulated:
    """A tabulated bed b(z) (m), interpolated by a shape-preserving cubic (PCHIP).

    ``z`` must be increasing and span the channel, ``bed_depth`` >= 0; side walls stand where the
    end values are > 0. The channel is z ∈ [z[0], z[-1]]; it is centred (z shifted to be
    symmetric) only if the table is.
    """

    z: tuple
    depth: tuple
    wall_friction: None = None
    _interpolant: Any = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        from scipy.interpolate import PchipInterpolator

        z = np.asarray(self.z, dtype=float)
        b = np.asarray(self.depth, dtype=float)
        if z.ndim != 1 or z.size < 3 or z.shape != b.shape:
            raise InputError("z/depth", (z.shape, b.shape), "two 1-D tables of equal length >= 3")
        if not np.all(np.isfinite(z)) or not np.all(np.diff(z) > 0):
            raise InputError("z", self.z, "finite and strictly increasing")
        if not np.all(np.isfinite(b)) or np.any(b < 0) or not b.max() > 0:
            raise InputError("depth", self.depth, "finite, >= 0, with a positive maximum")
        object.__setattr__(self, "z", tuple(z))
        object.__setattr__(self, "depth", tuple(b))
        object.__setattr__(self, "_interpolant", PchipInterpolator(z, b))

    @property
    def width(self) -> float:
        return float(self.z[-1] - self.z[0])

    @property
    def max_depth(self) -> float:
        zz = np.linspace(self.z[0], self.z[-1], 2001)
        return float(max(np.max(self.bed_depth(zz)), max(self.depth)))

    def bed_depth(self, z: Any) -> np.ndarray:
        return np.clip(self._interpolant(np.asarray(z, dtype=float)), 0.0, None)

    def column_map(self, zeta: Any) -> np.ndarray:
        """z(ζ) (m): uniform over the table's span."""
        return self.z[0] + (self.z[-1] - self.z[0]) * np.asarray(zeta, dtype=float)

    def column_positions(self, nz: int) -> np.ndarray:
        return np.linspace(self.z[0], self.z[-1], nz + 1)


@dataclass(frozen=True)
class Grading:
    """Power-law node grading of the mapped grid (dimensionless; exponents >= 1).

    With t = i/n_y and t = j/n_z the uniform computational coordinates, the graded ones are

        s(t) = t^β_s                          (depth: fine at the free surface s = 0),

    and, across, ζ(t) on each half t ∈ [0, ½] (mirrored on the other), with the band
    t_b = ``wall_band`` of the columns next to each end graded and the rest uniform:

        ζ'(t) = c (t/t_b)^(β_w − 1) for t < t_b,   ζ'(t) = c for t_b <= t <= ½,

    c = ½ / (½ − t_b (1 − 1/β_w)) so that ζ(½) = ½ (a C¹ map). The cells at the surface have
    depth ∝ n_y^(−β_s), those at the ends width ∝ n_z^(−β_w); the middle cells are c times, the
    bed cells β_s times, wider than on the uniform grid. ``wall_band = 0.5`` grades the whole
    half-width; ``surface = walls = 1`` is the uniform grid. Both maps are fixed functions of t,
    so coarsening by two keeps every other node (the grid sequence stays nested).

    Why: for μ(I) the pressure vanishes at the surface, u − U ∝ (depth)^{3/2} there (Bagnold), and
    where a no-slip wall meets the surface U(z) jumps to a finite value within a layer that
    shrinks with the cells; uniform Q1 cells converge at order ≈ 1.5 (U) and ≈ 1.2 (flux) on
    such sections (docs/numerics/section.md §3 gives the measured orders with and without
    grading).
    """

    surface: float = 1.0
    walls: float = 1.0
    wall_band: float = 0.5

    def __post_init__(self):
        for name in ("surface", "walls"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float, np.floating)) and np.isfinite(value)
                    and 1.0 <= value <= 4.0):
                raise InputError(f"grading.{name}", value, "a number from 1 to 4 (1: uniform)")
        band = self.wall_band
        if not (isinstance(band, (int, float, np.floating)) and 0 < band <= 0.5):
            raise InputError("grading.wall_band", band, "a number in (0, 0.5]")

    @property
    def uniform(self) -> bool:
        return self.surface == 1.0 and self.walls == 1.0

    def depth_coordinate(self, ny: int) -> np.ndarray:
        """s_i, i = 0..n_y (0 at the surface, 1 at the bed)."""
        return np.linspace(0.0, 1.0, ny + 1) ** self.surface

    def cross_coordinate(self, nz: int) -> np.ndarray:
        """ζ_j, j = 0..n_z, mirror-symmetric: ζ_j + ζ_(n_z − j) = 1 to round-off."""
        beta, band = float(self.walls), float(self.wall_band)
        t = np.linspace(0.0, 1.0, nz + 1)
        near = np.minimum(t, 1 - t)
        c = 0.5 / (0.5 - band * (1 - 1 / beta))
        half = np.where(near < band, c * band * (near / band) ** beta / beta,
                        c * (band / beta + near - band))
        zeta = np.where(t <= 0.5, half, 1 - half)
        return 0.5 * (zeta + 1 - zeta[::-1])


@dataclass(frozen=True, eq=False)
class SectionGrid:
    """Mapped structured grid of nodes (i, j), i = 0..n_y (surface to bed), j = 0..n_z.

    Attributes
    ----------
    z, y
        Node coordinates (m), shape (n_y + 1, n_z + 1).
    s, zeta
        Computational coordinates: s_i = i/n_y and ζ_j = j/n_z, or their graded values
        (:class:`Grading`).
    dirichlet
        Boolean (n_y + 1, n_z + 1): nodes on the rigid no-slip boundary (u = 0).
    coulomb_walls
        True when the vertical walls carry Coulomb friction instead of no slip.
    """

    shape: Any
    nz: int
    ny: int
    z: np.ndarray = field(repr=False)
    y: np.ndarray = field(repr=False)
    s: np.ndarray = field(repr=False)
    zeta: np.ndarray = field(repr=False)
    dirichlet: np.ndarray = field(repr=False)
    surface_height: float = 0.0
    grading: Grading | None = None

    @classmethod
    def build(cls, shape: Any, nz: int, ny: int, grading: Grading | None = None) -> SectionGrid:
        """The grid of ``shape`` with ``nz`` × ``ny`` cells (n_z across, n_y in depth);
        ``grading`` None (or uniform) keeps the shape's own column positions and s_i = i/n_y."""
        for name, n in (("nz", nz), ("ny", ny)):
            if not (isinstance(n, (int, np.integer)) and n >= 2):
                raise InputError(name, n, "an integer >= 2")
        if grading is not None and grading.uniform:
            grading = None
        if grading is None:
            zc = np.asarray(shape.column_positions(int(nz)), dtype=float)
            s = np.linspace(0.0, 1.0, int(ny) + 1)
            zeta = np.linspace(0.0, 1.0, int(nz) + 1)
        else:
            zeta = grading.cross_coordinate(int(nz))
            zc = np.asarray(shape.column_map(zeta), dtype=float)
            s = grading.depth_coordinate(int(ny))
        b = shape.bed_depth(zc)
        top = float(shape.max_depth)
        z = np.broadcast_to(zc, (ny + 1, nz + 1)).copy()
        y = top - s[:, None] * b[None, :]
        dirichlet = np.zeros((ny + 1, nz + 1), dtype=bool)
        dirichlet[-1, :] = True  # the bed
        walls_slip = getattr(shape, "wall_friction", None) is not None
        for j in (0, nz):
            if b[j] <= 0 or not walls_slip:
                dirichlet[:, j] = True  # a no-slip wall, or the bed meeting the surface
        return cls(shape, int(nz), int(ny), z, y, s, zeta, dirichlet, top, grading)

    @property
    def coulomb_walls(self) -> bool:
        return getattr(self.shape, "wall_friction", None) is not None

    @property
    def node_count(self) -> int:
        return (self.ny + 1) * (self.nz + 1)

    @property
    def unknown_count(self) -> int:
        return int(np.count_nonzero(~self.dirichlet))

    def coarsened(self) -> SectionGrid | None:
        """The nested grid with half the cells each way, or None if n_z or n_y is odd or < 8.

        (Non-nested halving of odd counts was tried: at 566 × 283 the Newton solve from the
        interpolated 283 × 142 solution failed, so odd counts end the sequence.)"""
        if self.nz % 2 or self.ny % 2 or self.nz < 8 or self.ny < 8:
            return None
        return SectionGrid.build(self.shape, self.nz // 2, self.ny // 2, self.grading)


def refine_nodal_values(values: np.ndarray) -> np.ndarray:
    """Bilinear interpolation, in the computational coordinates (s, ζ), of nodal values
    (m_y + 1, m_z + 1) onto the nested grid with twice the cells each way, (2 m_y + 1,
    2 m_z + 1) (:meth:`SectionGrid.coarsened` is its inverse). Exact for fields bilinear in
    (s, ζ) on each coarse cell.

    >>> refine_nodal_values(np.array([[0.0, 2.0], [4.0, 6.0]]))
    array([[0., 1., 2.],
           [2., 3., 4.],
           [4., 5., 6.]])
    """
    ny, nz = values.shape[0] - 1, values.shape[1] - 1
    out = np.empty((2 * ny + 1, 2 * nz + 1))
    out[::2, ::2] = values
    out[::2, 1::2] = 0.5 * (values[:, 1:] + values[:, :-1])
    out[1::2, ::2] = 0.5 * (values[1:] + values[:-1])
    out[1::2, 1::2] = 0.25 * (values[1:, 1:] + values[1:, :-1] + values[:-1, 1:]
                              + values[:-1, :-1])
    return out
