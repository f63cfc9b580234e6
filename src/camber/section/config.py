"""The TOML configuration of ``camber section``, validated by pydantic, units parsed by pint.

Keys::

    [geometry]
    shape = "rectangle"        # rectangle | semicircle | parabola | tabulated
    width = "50 mm"            # rectangle, parabola
    depth = "10 mm"            # rectangle, parabola: depth; semicircle: the radius
    wall_friction = 0.3        # optional, rectangle only: Coulomb side walls (μ_w)
    z = ["-25 mm", ...]        # tabulated only: cross-slope positions
    bed_depth = ["0 mm", ...]  # tabulated only: local depth b(z)
    column_spacing = "arc"     # semicircle only: arc (default) | uniform
    [flow]
    slope = "25 deg"
    gravity = "9.81 m/s^2"     # optional
    [rheology]
    law = "newtonian"          # newtonian | mu_i | granular_second_order | second_order_fluid
    viscosity = "1 Pa s"       # newtonian and second_order_fluid
    alpha_1 = "0 Pa s^2"       # second_order_fluid (optional)
    alpha_2 = "0 Pa s^2"       # second_order_fluid (optional)
    density = "1000 kg/m^3"    # bulk density (optional with a material: phi rho_s)
    material = "glass-beads"   # mu_i, granular_second_order (optional): a material name or a
                               # camber-material/1 file (docs/material_format.md) supplying
                               # mu(I), N1(I), N2(I), d and rho_s; then leave out mu_s, mu_2,
                               # i_0, grain_diameter, grain_density (n1, n2 override the
                               # material's)
    mu_s = 0.3819              # mu_i, granular_second_order
    mu_2 = 0.6435
    i_0 = 0.279
    grain_diameter = "0.53 mm"
    grain_density = "2500 kg/m^3"
    n1 = -0.1                  # granular_second_order (optional, constants)
    n2 = -0.05
    shear_rate_regularisation = "1e-3 1/s"   # granular laws (optional, default 1e-3 1/s)
    [grid]
    nz = 200
    ny = 100
    grading = "uniform"        # optional: uniform (default) | surface | surface_and_walls, or
                               # { surface = 2.0, walls = 2.0, wall_band = 0.2 }
                               # (camber.section.geometry.Grading)
    [solver]                   # optional
    tolerance = 1e-10
    linear_solver = "auto"     # auto | lu | amg
    max_iterations = 80        # Newton steps per grid
    error_estimate = true      # estimate the discretisation error of the flux and max U from
                               # the last three grids (camber.section.error_estimate)
    [secondary]                # optional (part 2)
    enabled = false            # also solve the secondary flow (camber.section.secondary);
                               # --secondary on the command line turns it on too (logical OR)

Every error is an :class:`camber.errors.InputError` naming the field (``section.key``). N2 is
checked where the problem is built, before any work: N2(I) < 1 (the check every model shares,
:func:`camber.rheology.coefficients.check_second_normal_stress_difference`) and the limit of the
bed-normal pressure fixed point of this model (:func:`check_pressure_fixed_point`).
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path
from types import SimpleNamespace
from typing import Annotated, Any, ClassVar, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    StrictBool,
    ValidationError,
    model_validator,
)

from camber.errors import InputError
from camber.models.contract import integer_at_least
from camber.rheology.coefficients import as_law, check_second_normal_stress_difference
from camber.units import parse_quantity

__all__ = ["SectionConfig", "load_config", "quantity", "check_pressure_fixed_point",
           "PRESSURE_FIXED_POINT_LIMIT", "GLASS_BEADS_RHEOLOGY"]

#: The ``[rheology]`` keys of the glass beads of camber's benchmarks, examples and tests, to follow
#: a ``law = "mu_i"`` or ``law = "granular_second_order"`` line: μ(I) of Jop, Forterre & Pouliquen
#: (2005) as μ_s = tan 20.9°, μ_2 = tan 32.76° (four places), I_0 = 0.279, d = 0.53 mm; grain
#: density 2500 kg/m³ (typical of glass) and bulk density 1500 kg/m³ (illustrative, φ ρ_s with
#: φ = 0.6).
GLASS_BEADS_RHEOLOGY = """density = "1500 kg/m^3"
mu_s = 0.3819
mu_2 = 0.6435
i_0 = 0.279
grain_diameter = "0.53 mm"
grain_density = "2500 kg/m^3"
"""

#: The bed-normal pressure p − n_y² N2(I) p = P_lith is solved by the fixed point
#: p ← P_lith + n_y² N2(I) p (:func:`camber.section.pressure.pressure_and_shear_stress`: at most
#: 100 steps to a relative change of 1e-14). Its contraction factor is n_y² |d(N2 p)/dp| =
#: n_y² |N2 − ½ I dN2/dI| (I ∝ p^(−1/2)), n_y² <= 1, so 100 steps reach 1e-14 only for a factor
#: below 1e-14^(1/100) = 0.7244. Measured (rectangle 50 x 10 mm, 25 deg, mu(I) glass beads,
#: 24 x 12): N2 = −0.7 passes the fixed point, N2 = −0.75 fails it.
PRESSURE_FIXED_POINT_LIMIT = 1e-14 ** (1 / 100)


def check_pressure_fixed_point(law, field: str) -> None:
    """Refuse an N2(I) whose pressure fixed point cannot converge: max over 0 <= I <= 1 of
    |N2(I) − ½ I dN2/dI| must be below :data:`PRESSURE_FIXED_POINT_LIMIT` (InputError naming
    ``field``)."""
    import numpy as np

    law = as_law(law, field)
    i = np.linspace(0.0, 1.0, 201)
    factor = np.abs(np.asarray(law.value(i), dtype=float)
                    - 0.5 * i * np.asarray(law.derivative(i), dtype=float))
    worst = float(np.max(factor))
    if not worst < PRESSURE_FIXED_POINT_LIMIT:
        shown = getattr(law, "value_", law)
        raise InputError(field, shown, f"|N2 - I/2 dN2/dI| < {PRESSURE_FIXED_POINT_LIMIT:.4f} on "
                         "0 <= I <= 1 for the section's bed-normal pressure fixed point "
                         f"(it reaches {worst:.4g}), i.e. -0.724 < N2 < 0.724 for a constant N2")


#: the fields the library objects name in their errors -> the configuration key behind each
_KEY_OF_LIBRARY_FIELD = {
    "width": "geometry.width", "depth": "geometry.depth", "radius": "geometry.depth",
    "wall_friction": "geometry.wall_friction", "column_spacing": "geometry.column_spacing",
    "z": "geometry.z", "z/depth": "geometry.z/bed_depth", "slope": "flow.slope",
    "gravity": "flow.gravity", "density": "rheology.density", "viscosity": "rheology.viscosity",
    "alpha_1/alpha_2": "rheology.alpha_1/alpha_2", "mu_s": "rheology.mu_s",
    "mu_2": "rheology.mu_2", "i_0": "rheology.i_0", "grain_diameter": "rheology.grain_diameter",
    "grain_density": "rheology.grain_density",
    "shear_rate_regularisation": "rheology.shear_rate_regularisation",
    "tolerance": "solver.tolerance", "linear_solver": "solver.linear_solver",
    "newton": "solver.newton", "max_iterations": "solver.max_iterations",
}


@contextmanager
def _config_keys(config: Any, **keys: str):
    """Re-raise a library InputError as the configuration key (``geometry.width``) with the value
    as the user wrote it (``"-50 mm"``) instead of the library's field and SI value. ``keys``
    overrides the table for this call (e.g. ``depth="geometry.bed_depth"`` for a tabulated
    bed)."""
    try:
        yield
    except InputError as exc:
        key = keys.get(exc.field.replace("/", "_"), _KEY_OF_LIBRARY_FIELD.get(exc.field))
        if key is None or exc.field.startswith(("geometry.", "flow.", "rheology.", "solver.")):
            raise
        raise InputError(key, _written(config, key, exc.value), exc.allowed, exc.where) \
            from None


def _written(config: Any, key: str, fallback: Any) -> Any:
    """The value of ``key`` (``table.name``) in the configuration as written."""
    table, _, name = key.partition(".")
    part = getattr(config, table, None)
    names = name.split("/")
    values = [getattr(part, n, None) for n in names]
    if any(v is None for v in values):
        return fallback
    return values[0] if len(values) == 1 else tuple(values)


def quantity(text: Any, unit: str, field: str) -> float:
    """The magnitude of ``text`` (e.g. "50 mm") in ``unit`` (SI); InputError naming ``field``."""
    if not isinstance(text, str):
        raise InputError(field, text, f'a quantity string with units, e.g. "1 {unit}"')
    return parse_quantity(text, field, "radian" if unit == "deg" else unit,
                          f"a quantity convertible to {unit}")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


class Geometry(_Strict):
    shape: Literal["rectangle", "semicircle", "parabola", "tabulated"]
    width: str | None = None
    depth: str | None = None
    wall_friction: float | None = None
    z: list[str] | None = None
    bed_depth: list[str] | None = None
    column_spacing: Literal["arc", "uniform"] = "arc"


class Flow(_Strict):
    slope: str
    gravity: str = "9.81 m/s^2"


class Rheology(_Strict):
    law: Literal["newtonian", "mu_i", "granular_second_order", "second_order_fluid"]
    density: str | None = None
    material: str | None = None
    viscosity: str | None = None
    alpha_1: str = "0 Pa s^2"
    alpha_2: str = "0 Pa s^2"
    mu_s: float | None = None
    mu_2: float | None = None
    i_0: float | None = None
    grain_diameter: str | None = None
    grain_density: str | None = None
    n1: float = 0.0
    n2: float = 0.0
    shear_rate_regularisation: str = "1e-3 1/s"


GRADINGS = {"uniform": (1.0, 1.0, 0.5), "surface": (2.0, 1.0, 0.5),
            "surface_and_walls": (2.0, 2.0, 0.2)}
#: the largest grid camber accepts, (nz + 1)(ny + 1) nodes: the solver is validated up to
#: ~10^6 unknowns (docs/numerics/section.md); 2·10^7 nodes already need several GB for the
#: sparse matrix and its factorisation, so a larger grid is refused before any allocation
MAX_GRID_NODES = 20_000_000


class Grid(_Strict):
    nz: Annotated[int, integer_at_least(2)]
    ny: Annotated[int, integer_at_least(2)]
    grading: str | dict[str, Any] = "uniform"

    def grading_spec(self):
        """The :class:`camber.section.geometry.Grading` of ``grading`` (None: uniform)."""
        from camber.section.geometry import Grading

        if isinstance(self.grading, str):
            if self.grading not in GRADINGS:
                raise InputError("grid.grading", self.grading,
                                 " | ".join(GRADINGS) + ", or a table {surface, walls, wall_band}")
            surface, walls, band = GRADINGS[self.grading]
            return None if self.grading == "uniform" else Grading(surface, walls, band)
        unknown = set(self.grading) - {"surface", "walls", "wall_band"}
        if unknown:
            raise InputError("grid.grading", self.grading,
                             "a table with keys surface, walls, wall_band only")
        values = {}
        for key, value in self.grading.items():
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise InputError(f"grid.grading.{key}", value, "a number")
            values[key] = float(value)
        try:
            return Grading(**values)
        except InputError as exc:  # name the TOML key: grid.grading.<key>
            raise InputError(f"grid.{exc.field}", exc.value, exc.allowed) from None

    @model_validator(mode="after")
    def _not_enormous(self):
        nodes = (self.nz + 1) * (self.ny + 1)
        if nodes > MAX_GRID_NODES:
            raise ValueError(f"(nz + 1)(ny + 1) <= {MAX_GRID_NODES:.0e} nodes (nz = {self.nz}, "
                             f"ny = {self.ny} make {nodes:.3g})")
        return self


class Solver(_Strict):
    """``[solver]``: the controls of :class:`camber.section.solver.SolverOptions`."""

    tolerance: float = 1e-10
    linear_solver: Literal["auto", "lu", "amg"] = "auto"
    max_iterations: Annotated[int, integer_at_least(1)] = 80
    newton: Literal["primal_dual", "exact"] = "primal_dual"
    error_estimate: StrictBool = True

    def options(self, verbose: bool = True):
        """The :class:`~camber.section.solver.SolverOptions` of this section."""
        from camber.section.solver import SolverOptions

        with _config_keys(SimpleNamespace(solver=self)):
            return SolverOptions(tolerance=self.tolerance, linear_solver=self.linear_solver,
                                 max_iterations=self.max_iterations, newton=self.newton,
                                 verbose=verbose, error_estimate=self.error_estimate)



class Secondary(_Strict):
    """``[secondary]``: the first-order secondary flow and surface deflection (part 2)."""

    enabled: StrictBool = False


class SectionConfig(_Strict):
    #: added after the first release: left out of a sweep case's identity while unset
    IDENTITY_OPTIONAL: ClassVar[tuple[str, ...]] = ("rheology.material",)

    geometry: Geometry
    flow: Flow
    rheology: Rheology
    grid: Grid
    solver: Solver = Solver()
    secondary: Secondary = Secondary()

    # --- conversion to library objects ---------------------------------------------------------
    def shape(self):
        from camber.section.geometry import Parabola, Rectangle, Semicircle, Tabulated

        g = self.geometry

        def need(name, unit="m"):
            value = getattr(g, name)
            if value is None:
                raise InputError(f"geometry.{name}", None, f"a value for shape = {g.shape!r}")
            return quantity(value, unit, f"geometry.{name}")

        if g.wall_friction is not None and g.shape != "rectangle":
            raise InputError("geometry.wall_friction", g.wall_friction,
                             "only with shape = 'rectangle' (vertical side walls)")
        with _config_keys(self):
            if g.shape == "rectangle":
                return Rectangle(need("width"), need("depth"), g.wall_friction)
            if g.shape == "semicircle":
                return Semicircle(need("depth"), column_spacing=g.column_spacing)
            if g.shape == "parabola":
                return Parabola(need("width"), need("depth"))
        if g.z is None or g.bed_depth is None:
            raise InputError("geometry.z/bed_depth", None, "two lists for shape = 'tabulated'")
        z = [quantity(v, "m", f"geometry.z[{i}]") for i, v in enumerate(g.z)]
        b = [quantity(v, "m", f"geometry.bed_depth[{i}]") for i, v in enumerate(g.bed_depth)]
        with _config_keys(self, depth="geometry.bed_depth", z_depth="geometry.z/bed_depth"):
            return Tabulated(tuple(z), tuple(b))

    def law(self):
        from camber.rheology import GranularSecondOrderFluid, MuI, NewtonianFluid, SecondOrderFluid

        r = self.rheology
        if r.law in ("newtonian", "second_order_fluid"):
            if r.viscosity is None:
                raise InputError("rheology.viscosity", None, f"a value (Pa s) for law = {r.law!r}")
            eta = quantity(r.viscosity, "Pa s", "rheology.viscosity")
            with _config_keys(self):
                if r.law == "newtonian":
                    return NewtonianFluid(viscosity=eta)
                return SecondOrderFluid(
                    viscosity=eta, alpha_1=quantity(r.alpha_1, "Pa s^2", "rheology.alpha_1"),
                    alpha_2=quantity(r.alpha_2, "Pa s^2", "rheology.alpha_2"))
        material = self.material()
        for name in ("mu_s", "mu_2", "i_0", "grain_diameter", "grain_density"):
            if material is not None and getattr(r, name) is not None:
                raise InputError(f"rheology.{name}", getattr(r, name),
                                 "no value with rheology.material (the material supplies it)")
            if material is None and getattr(r, name) is None:
                raise InputError(f"rheology.{name}", None, f"a value for law = {r.law!r}")
        if r.law == "mu_i" and (r.n1 or r.n2):
            raise InputError("rheology.n1/n2", (r.n1, r.n2),
                             "0 for law = 'mu_i' (use granular_second_order)")
        if material is None:
            with _config_keys(self):
                friction = MuI(r.mu_s, r.mu_2, r.i_0)
            d = quantity(r.grain_diameter, "m", "rheology.grain_diameter")
            rho_s = quantity(r.grain_density, "kg/m^3", "rheology.grain_density")
            n1, n2, n2_field = r.n1, r.n2, "rheology.n2"
        else:
            friction, d, rho_s = (material.friction, material.grain_diameter,
                                  material.grain_density)
            granular = r.law == "granular_second_order"
            given = r.model_fields_set
            n1 = (r.n1 if "n1" in given else material.first_normal_stress_difference) \
                if granular else 0.0
            n2 = (r.n2 if "n2" in given else material.second_normal_stress_difference) \
                if granular else 0.0
            n2_field = "rheology.n2" if "n2" in given or not granular else "rheology.material"
        check_second_normal_stress_difference(n2, n2_field)
        check_pressure_fixed_point(n2, n2_field)
        delta = quantity(r.shear_rate_regularisation, "1/s", "rheology.shear_rate_regularisation")
        with _config_keys(self):
            return GranularSecondOrderFluid(
                friction=friction,
                first_normal_stress_difference=n1, second_normal_stress_difference=n2,
                grain_diameter=d, grain_density=rho_s, shear_rate_regularisation=delta)

    def material(self):
        """The :class:`camber.materials.Material` of ``rheology.material`` (None without)."""
        r = self.rheology
        if r.material is None:
            return None
        if r.law not in ("mu_i", "granular_second_order"):
            raise InputError("rheology.material", r.material,
                             "a material only with law = 'mu_i' or 'granular_second_order'")
        from camber.materials import load_material

        return load_material(r.material, "rheology.material")

    def density(self) -> float:
        """ρ (kg m⁻³): ``rheology.density``, or φ ρ_s of the material."""
        r = self.rheology
        if r.density is not None:
            return quantity(r.density, "kg/m^3", "rheology.density")
        material = self.material()
        if material is None:
            raise InputError("rheology.density", None, "a value (required key)")
        return material.constant_volume_fraction("section") * material.grain_density

    def check_secondary(self, source: str = "secondary.enabled") -> None:
        """Refuse, before any work, a configuration the secondary-flow solver cannot take.

        ``source`` names what asked for the secondary flow (``"--secondary"`` or the TOML key);
        the error names the conflicting field and says so.
        """
        g = self.geometry
        if g.wall_friction is not None:
            raise InputError("geometry.wall_friction", g.wall_friction,
                             f"no wall_friction (no-slip walls) with {source}: the secondary flow "
                             "with Coulomb side walls is not implemented")
        from camber.section.secondary import check_even_cells

        check_even_cells(self.grid.nz, self.grid.ny, prefix="grid.",
                         context=f"with {source} (the secondary flow)")

    def problem(self):
        from camber.section.solver import SectionProblem

        shape, law = self.shape(), self.law()
        slope = quantity(self.flow.slope, "deg", "flow.slope")
        density = self.density()
        gravity = quantity(self.flow.gravity, "m/s^2", "flow.gravity")
        with _config_keys(self):
            return SectionProblem(shape, law, slope=slope, density=density, gravity=gravity)


def _first_error(exc: ValidationError, where: str) -> InputError:
    err = exc.errors()[0]
    field = ".".join(str(p) for p in err["loc"])
    kind = err["type"]
    if kind == "extra_forbidden":
        allowed = "no such key (see camber.section.config for the keys)"
    elif kind == "missing":
        allowed = "a value (required key)"
    else:
        from camber.models.contract import allowed_text

        allowed = allowed_text(err)
    return InputError(field, err.get("input"), allowed, where)


def load_config(path: str | Path) -> SectionConfig:
    """Read and validate a ``camber section`` TOML file (InputError naming the field)."""
    from camber.io.text import read_toml_file

    data, _ = read_toml_file(path, "CONFIG")
    path = Path(path)
    try:
        config = SectionConfig.model_validate(data)
    except ValidationError as exc:
        raise _first_error(exc, path.name) from None
    config.problem()  # convert every quantity now, so that errors come before any work
    config.grid.grading_spec()
    return config
