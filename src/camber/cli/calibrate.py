"""``camber calibrate dem.nc --out material.toml [--plot calibration.png]``: camber's laws
fitted to DEM measurements, written as a material file (docs/calibration.md)."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from camber.errors import InputError


def calibrate(
    dem: Annotated[Path, typer.Argument(help="A camber dem shear file (NetCDF).")],
    out: Annotated[Path, typer.Option("--out", help="The material file to write (TOML, "
                                                    "camber-material/1).")],
    plot: Annotated[Path | None, typer.Option("--plot", help="Optional PNG figure.")] = None,
    name: Annotated[str | None, typer.Option(
        "--name", help="Material name (lower-case letters, digits, '-'; default: from --out).")
    ] = None,
    grain_diameter: Annotated[str, typer.Option(
        "--grain-diameter", help="Grain diameter given to the dimensionless DEM (assumed).")
    ] = "0.5 mm",
    grain_density: Annotated[str, typer.Option(
        "--grain-density", help="Grain density given to the DEM (assumed).")] = "2500 kg/m^3",
    force: Annotated[bool, typer.Option("--force", help="Overwrite existing outputs.")] = False,
) -> int:
    """Fit mu(I) (Jop-Forterre-Pouliquen) and phi(I), N1(I), N2(I) (constant, linear or
    saturating, chosen by AICc) with 95 % intervals from the DEM errors; write a material."""
    from camber.calibration.material import QUANTITIES, calibrate_dataset, material_text
    from camber.dem.dataset import read_shear_file
    from camber.io.atomic import check_output_and_figure, write_file_atomic, write_with_figure
    from camber.units import parse_quantity

    check_output_and_figure(out, plot, force)
    if name is None:
        name = re.sub(r"[^a-z0-9]+", "-", out.stem.lower()).strip("-") or "dem-material"
    d = parse_quantity(grain_diameter, "--grain-diameter", "m", "a length, e.g. '0.5 mm'")
    rho = parse_quantity(grain_density, "--grain-density", "kg/m^3",
                         "a density, e.g. '2500 kg/m^3'")
    if not d > 0:
        raise InputError("--grain-diameter", grain_diameter, "> 0")
    if not rho > 0:
        raise InputError("--grain-density", grain_density, "> 0")
    cal = calibrate_dataset(read_shear_file(dem, "DEM"), dem)
    text = material_text(cal, name, grain_diameter, grain_density)
    png = None
    if plot is not None:
        from camber.plotting.dem import render_calibration_figure

        grid = np.geomspace(min(p[0].min() for p in cal.points.values()) / 1.5,
                            max(p[0].max() for p in cal.points.values()) * 1.5, 200)
        points, fits = {}, {}
        for table, (var, _) in QUANTITIES.items():
            fit = cal.laws[table].chosen
            best, se = fit.predict(grid)
            points[var] = cal.points[table]
            fits[var] = (grid, best, best - 1.96 * se, best + 1.96 * se, fit.form.name)
        png = render_calibration_figure(points, fits)
    write_with_figure(lambda: write_file_atomic(out, text, overwrite=force), plot, png, force)
    for table, choice in cal.laws.items():
        fit = choice.chosen
        params = ", ".join(f"{k} = {fit.values[k]:.4g} [{fit.intervals[k][0]:.4g}, "
                           f"{fit.intervals[k][1]:.4g}]" for k in fit.form.keys)
        others = ("the only form" if table == "friction" else
                  "; ".join(f"{c.form.name} AICc {c.aicc:.2f}" for c in choice.candidates.values()))
        typer.echo(f"{table}: {fit.form.name}: {params} (95 %); chi2 = {fit.chi2:.2f} on "
                   f"{fit.n} runs; {others}", err=True)
    if cal.unsteady:
        typer.echo(f"warning: no steady state detected at I = {cal.unsteady} (used)", err=True)
    typer.echo(f"wrote {out}" + (f" and {plot}" if plot else ""), err=True)
    return 0


def register(app: typer.Typer) -> None:
    app.command("calibrate")(calibrate)
