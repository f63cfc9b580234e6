"""``camber dem shear``: the rheology of frictional spheres measured by simple shear in LAMMPS
(docs/dem.md). Each inertial number is one case of the sweep engine (Dask, resumable)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated

import typer

from camber.errors import InputError

dem_app = typer.Typer(help="Discrete-element measurements of the rheology with LAMMPS "
                           "(docs/dem.md).", no_args_is_help=True)

#: the options common to ``dem shear`` and ``dem chute``: outputs, progress, grains and contacts
OutOption = Annotated[Path | None, typer.Option("--out", help="NetCDF output (CF).")]
PlotOption = Annotated[Path | None, typer.Option("--plot", help="Optional PNG figure.")]
QuietOption = Annotated[bool, typer.Option("--quiet", help="No progress bar.")]
SeedOption = Annotated[int | None, typer.Option("--seed", help="Random seed (1).")]
FrictionOption = Annotated[float | None, typer.Option(
    "--friction", help="Contact friction coefficient (0.5).")]
RestitutionOption = Annotated[float | None, typer.Option(
    "--restitution", help="Normal coefficient of restitution (0.5).")]
PolydispersityOption = Annotated[float | None, typer.Option(
    "--polydispersity", help="Diameters uniform in [1-w, 1+w] (w = 0.1).")]

#: spec keys of ``camber dem shear`` (TOML) and their command-line options
SHEAR_KEYS = ("inertial_number", "particles", "strain", "seed", "friction", "restitution",
              "polydispersity", "stiffness", "block_strain", "workers")


def _inertial_numbers(value, field: str) -> list[float]:
    if isinstance(value, int | float) and not isinstance(value, bool):
        items = [value]
    elif isinstance(value, list):
        items = value
    elif isinstance(value, str):
        items = [v for v in value.split(",") if v.strip()]
    else:
        raise InputError(field, value, "a list of inertial numbers, e.g. 0.01,0.03,0.1")
    out = []
    for item in items:
        try:
            number = float(item)
        except (TypeError, ValueError):
            raise InputError(field, value, "numbers separated by commas, e.g. 0.01,0.1"
                             ) from None
        if not 0 < number <= 2:
            raise InputError(field, value, "each inertial number in (0, 2]")
        out.append(number)
    if not out or len(set(out)) != len(out):
        raise InputError(field, value, "at least one inertial number, none repeated")
    return out


#: spec keys of ``camber dem chute`` (TOML) and their command-line options
CHUTE_KEYS = ("slope", "height", "base", "time", "seed", "friction", "restitution",
              "polydispersity", "stiffness", "block_time", "bin_height")


#: the numeric keys of a ``camber dem chute`` spec and their type (the options of the same
#: names are converted by the command-line parser; a spec's values are checked here)
CHUTE_NUMBERS = {"height": float, "time": float, "seed": int, "friction": float,
                 "restitution": float, "polydispersity": float, "stiffness": float,
                 "block_time": float, "bin_height": float}


def check_numbers(table: dict, types: dict[str, type], where: str | None) -> None:
    """Refuse a spec value of the wrong type (a string, a list, a boolean, 1.5 for an integer)
    before it reaches the parameter classes (InputError naming the key)."""
    for key, kind in types.items():
        value = table.get(key)
        if value is None or isinstance(value, bool):
            if isinstance(value, bool):
                raise InputError(key, value, "an integer" if kind is int else "a number", where)
            continue
        if not isinstance(value, int if kind is int else int | float):
            raise InputError(key, value, "an integer" if kind is int else "a number", where)


def named(key: str, value, allowed: str, given: dict, spec: Path | None) -> InputError:
    """An InputError naming what the user wrote: the option ``--key`` if it was given on the
    command line, else the key of the spec file (with the file)."""
    if spec is None or given.get(key) is not None:
        return InputError("--" + key.replace("_", "-"), value, allowed)
    return InputError(key, value, allowed, str(spec))


def read_spec(path: Path, keys: tuple[str, ...]) -> dict:
    """The table of a ``camber dem`` TOML spec, refusing any key not in ``keys``."""
    from camber.io.text import read_toml_file

    table, _ = read_toml_file(path, "SPEC")
    unknown = sorted(set(table) - set(keys))
    if unknown:
        raise InputError(unknown[0], table[unknown[0]], f"one of the keys {list(keys)}",
                         where=str(path))
    return table


def read_settings(spec: Path | None, keys: tuple[str, ...], options: dict,
                  numbers: dict[str, type] | None = None) -> dict:
    """The settings of a ``camber dem`` command: the table of its spec (:func:`read_spec`;
    empty without one; its values of ``numbers`` type-checked by :func:`check_numbers`),
    overridden by every option given on the command line (not None)."""
    table = read_spec(spec, keys) if spec is not None else {}
    if numbers:
        check_numbers(table, numbers, str(spec) if spec else None)
    table.update({key: value for key, value in options.items() if value is not None})
    return table


@dem_app.command("shear")
def shear(
    spec: Annotated[Path | None, typer.Argument(
        help="Optional TOML spec with the same keys as the options (inertial_number = [...], "
             "particles, strain, seed, ...); options given here override it.")] = None,
    inertial_number: Annotated[str | None, typer.Option(
        "--inertial-number", help="Imposed inertial numbers, comma separated "
                                  "(e.g. 0.01,0.03,0.1,0.3).")] = None,
    out: OutOption = None,
    particles: Annotated[int | None, typer.Option("--particles", help="Spheres (2000).")] = None,
    strain: Annotated[float | None, typer.Option(
        "--strain", help="Shear strain of each run (10).")] = None,
    seed: SeedOption = None,
    friction: FrictionOption = None,
    restitution: RestitutionOption = None,
    polydispersity: PolydispersityOption = None,
    stiffness: Annotated[float | None, typer.Option(
        "--stiffness", help="kappa = k_n/(P0 d) (1e4).")] = None,
    block_strain: Annotated[float | None, typer.Option(
        "--block-strain", help="Strain of one sampling block (0.01).")] = None,
    plot: PlotOption = None,
    workers: Annotated[int | None, typer.Option(
        "--workers", help="Dask worker processes (default: number of CPUs).")] = None,
    force: Annotated[bool, typer.Option(
        "--force", help="Overwrite existing outputs (and reuse a work folder of other "
                        "settings).")] = False,
    quiet: QuietOption = False,
) -> int:
    """Pressure-controlled simple shear (Lees-Edwards) of frictional spheres, one run per I:
    mu, phi, N1, N2 with block-averaged errors and the stress series -> OUT (docs/dem.md).

    The runs are kept in OUT.sweep/ (rerun the same command to resume after a kill)."""
    from rich.console import Console

    from camber.dem.dataset import shear_dataset
    from camber.dem.lammps_engine import lammps_version, load_lammps
    from camber.io.atomic import check_output_and_figure
    from camber.sweeps import parse_spec, run_sweep

    given = {"inertial_number": inertial_number, "particles": particles, "strain": strain,
             "seed": seed, "friction": friction, "restitution": restitution,
             "polydispersity": polydispersity, "stiffness": stiffness,
             "block_strain": block_strain, "workers": workers}
    table = read_settings(spec, SHEAR_KEYS, given)
    if out is None:
        raise InputError("--out", None, "a NetCDF file name (required)")
    if "inertial_number" not in table:
        raise InputError("--inertial-number", None, "a list of inertial numbers (required)")
    values = _inertial_numbers(table.pop("inertial_number"), "--inertial-number")
    n_workers = table.pop("workers", None)
    if n_workers is not None and (not isinstance(n_workers, int) or n_workers < 1):
        raise InputError("--workers", n_workers, "an integer >= 1")
    check_output_and_figure(out, plot, force)
    for key, value in table.items():  # NaN and inf have no JSON form in the spec text
        if isinstance(value, float) and not math.isfinite(value):
            raise named(key, value, "a finite number", given, spec)
    base = "\n".join(f"{k} = {json.dumps(v)}" for k, v in sorted(table.items()))
    text = (f'model = "dem-shear"\ndescription = "camber dem shear"\n[base]\n{base}\n'
            f"[sweep]\ninertial_number = {json.dumps(values)}\n")
    try:
        loaded = parse_spec(text, where=str(spec) if spec else "options")
    except InputError as exc:  # named as the user wrote it: the option, or the spec's key
        key = exc.field.removeprefix("base.").split("[")[0].removeprefix("sweep.")
        raise named(key, exc.value, exc.allowed, given, spec) from None
    load_lammps()  # a clear error (exit 2) before any work if LAMMPS cannot load
    console = Console(stderr=True, soft_wrap=True, highlight=False)
    work = out.with_name(out.name + ".sweep")
    if not quiet:
        console.print(f"dem shear: {len(values)} runs (I = {', '.join(map(str, values))}); "
                      f"work folder {work}")
    try:
        result = run_sweep(loaded, work, workers=n_workers, force=force, progress=not quiet)
    except KeyboardInterrupt:
        console.print(f"interrupted; rerun the same command to resume from {work}")
        return 130
    if result.failures:
        for _, coords, message in result.failures:
            console.print(f"  I = {coords['inertial_number']}: {message}", markup=False)
        console.print(f"{result.failed} runs failed; nothing written to {out}")
        return 1
    settings = loaded.cases()[0].config.model_dump()
    settings.pop("inertial_number")
    ds = shear_dataset(result.dataset, settings, lammps_version())
    from camber.plotting.dem import render_shear_figure

    write_outputs(ds, out, plot, render_shear_figure, force)
    if not quiet:
        for i, value in enumerate(values):
            row = ds.isel(inertial_number=i)
            console.print(
                f"I = {value:g}: mu = {float(row.friction_coefficient):.4f} ± "
                f"{float(row.friction_coefficient_stderr):.4f}, phi = "
                f"{float(row.volume_fraction):.4f}, N1 = {float(row.n1):+.4f} ± "
                f"{float(row.n1_stderr):.4f}, N2 = {float(row.n2):+.4f} ± "
                f"{float(row.n2_stderr):.4f} (by p = -sigma_zz; by P: mu = "
                f"{float(row.friction_coefficient_mean_pressure):.4f}, N1 = "
                f"{float(row.n1_mean_pressure):+.4f}, N2 = {float(row.n2_mean_pressure):+.4f}), "
                f"P/P0 = {float(row.pressure):.4f}, "
                f"transient {float(row.transient_strain):.2f}, averaged over "
                f"{float(row.strain_averaged):.2f} strain"
                + ("" if float(row.steady) else " (NOT steady)"), markup=False)
        console.print(f"wrote {out}" + (f" and {plot}" if plot else ""))
    return 0


def _base(value) -> tuple[float, float]:
    text = str(value)
    parts = text.lower().split("x")
    try:
        lx, lz = (float(v) for v in parts)
    except ValueError:
        raise InputError("--base", value, "LxW in grain diameters, e.g. 20x10") from None
    return lx, lz


@dem_app.command("chute")
def chute(
    spec: Annotated[Path | None, typer.Argument(
        help="Optional TOML spec with the same keys as the options (slope = \"24deg\", "
             "height, base = \"20x10\", time, ...); options given here override it.")] = None,
    slope: Annotated[str | None, typer.Option(
        "--slope", help="Slope angle with its unit, e.g. 24deg.")] = None,
    height: Annotated[float | None, typer.Option(
        "--height", help="Nominal layer height H in grain diameters (20).")] = None,
    base: Annotated[str | None, typer.Option(
        "--base", help="Periodic base Lx x Lz in grain diameters (20x10).")] = None,
    duration: Annotated[float | None, typer.Option(
        "--time", help="Simulated time in (d/g)^(1/2) (200).")] = None,
    out: OutOption = None,
    seed: SeedOption = None,
    friction: FrictionOption = None,
    restitution: RestitutionOption = None,
    polydispersity: PolydispersityOption = None,
    stiffness: Annotated[float | None, typer.Option(
        "--stiffness", help="kappa = k_n/(rho_s g d^2) (2e5).")] = None,
    block_time: Annotated[float | None, typer.Option(
        "--block-time", help="Duration of one sampling block (1).")] = None,
    bin_height: Annotated[float | None, typer.Option(
        "--bin-height", help="Thickness of a depth bin in d (1).")] = None,
    plot: PlotOption = None,
    force: Annotated[bool, typer.Option("--force", help="Overwrite existing outputs.")] = False,
    quiet: QuietOption = False,
) -> int:
    """Inclined-plane flow on a rough frozen base (Silbert et al. 2001 set-up): depth profiles
    of u, phi, the stress, I, mu, N1, N2 with block-averaged errors -> OUT (docs/dem.md)."""
    from rich.console import Console

    from camber.dem.chute import ChuteParameters, run_chute
    from camber.dem.chute_profiles import chute_dataset
    from camber.dem.lammps_engine import lammps_version, load_lammps
    from camber.io.atomic import check_output_and_figure
    from camber.units import parse_quantity

    given = {"slope": slope, "height": height, "base": base, "time": duration, "seed": seed,
             "friction": friction, "restitution": restitution,
             "polydispersity": polydispersity, "stiffness": stiffness,
             "block_time": block_time, "bin_height": bin_height}
    table = read_settings(spec, CHUTE_KEYS, given, CHUTE_NUMBERS)
    if out is None:
        raise InputError("--out", None, "a NetCDF file name (required)")
    if "slope" not in table:
        raise InputError("--slope", None, "a slope angle with its unit, e.g. 24deg (required)")
    written = dict(table)  # the values as the user wrote them, for the messages
    try:
        theta = parse_quantity(table.pop("slope"), "slope", "degree",
                               "an angle with its unit, e.g. 24deg")
    except InputError as exc:
        raise named("slope", exc.value, exc.allowed, given, spec) from None
    kwargs = {"slope": theta}
    if "base" in table:
        try:
            kwargs["base_length"], kwargs["base_width"] = _base(table.pop("base"))
        except InputError as exc:
            raise named("base", exc.value, exc.allowed, given, spec) from None
    if "time" in table:
        kwargs["duration"] = table.pop("time")
    kwargs.update(table)
    try:
        params = ChuteParameters(**kwargs)
    except InputError as exc:  # name the option or the spec's key, not the parameter
        key = {"base_length": "base", "base_width": "base", "duration": "time"}.get(
            exc.field, exc.field)
        raise named(key, written.get(key, exc.value), exc.allowed, given, spec) from None
    check_output_and_figure(out, plot, force)
    load_lammps()  # a clear error (exit 2) before any work if LAMMPS cannot load
    console = Console(stderr=True, soft_wrap=True, highlight=False)
    if not quiet:
        console.print(f"dem chute: {params.particles} grains, slope {params.slope:g} deg, "
                      f"{params.blocks} blocks of {params.block_steps} steps")

    def report(done: int, total: int) -> None:
        if not quiet and (done % max(1, total // 20) == 0 or done == total):
            console.print(f"  block {done}/{total}")

    try:
        run = run_chute(params, progress=report)
    except KeyboardInterrupt:
        console.print("interrupted; nothing written")
        return 130
    ds = chute_dataset(run, lammps_version())
    from camber.plotting.dem import render_chute_figure

    write_outputs(ds, out, plot, render_chute_figure, force)
    if not quiet:
        console.print(f"{'steady' if float(ds.steady) else 'NOT steady'} after "
                      f"{float(ds.transient_time):g}; flux per width "
                      f"{float(ds.flux[-1]):.3f}; wrote {out}" + (f" and {plot}" if plot else ""),
                      markup=False)
    return 0


def write_outputs(ds, out: Path, plot: Path | None, render, force: bool) -> None:
    """Write the NetCDF ``out`` and, if asked, the figure ``render(ds)`` to ``plot``, both
    atomically: the figure is drawn before anything is written, and if the figure cannot be
    written the NetCDF is removed (both files or neither)."""
    from camber.io.atomic import write_with_figure
    from camber.io.netcdf import write_dataset

    png = render(ds) if plot is not None else None
    write_with_figure(lambda: write_dataset(ds, out, overwrite=force), plot, png, force)


def register(app: typer.Typer) -> None:
    app.add_typer(dem_app, name="dem")
