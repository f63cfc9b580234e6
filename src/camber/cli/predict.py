"""``camber predict``: the thin-layer prediction of H(z), the secondary flow and the lateral
eddies from a measured surface-velocity profile. A thin wrapper over
:func:`camber.thin_layer.predict`; the only work here is reading the CSV and the options.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from camber.errors import InputError

HELP = """Predict H(z), the secondary flow and the lateral eddies from a surface-velocity profile.

\b
VELOCITY is a CSV file with a header of 'name \\[unit]' columns:
  # source: where the numbers come from        (optional '# key: value' lines)
  z \\[mm],U \\[mm/s],H \\[mm]
  -40.0,35.1,7.2
  ...
\b
Columns z and U are required, H is optional (it fixes H0: the height at the
centre of the flow, where the smoothed U is largest); otherwise give --height.
A 'run' column selects rows with --run. Other columns are ignored. Units: any
the pint units library parses. U(z) is smoothed by a cubic smoothing spline
(smoothing chosen by generalised cross-validation unless --smoothing).
\b
The theory (McElwaine, Takagi & Huppert 2012, Eq. 15-22): H = H0 (U/U0)^lambda
with lambda from N2 and the profile u = U (1 - s^alpha); w from Eq. 19 (power
law) or Eq. 15; mu = (1 - N2) tan(slope) unless --mu. Writes a NetCDF file
(CF attributes, SI units) and, with --plot, a two-panel PNG figure.
Bad input is one error line and exit status 2; nothing is written then.
"""

def _angle(text: str) -> float:
    from camber.units import parse_quantity

    radians = parse_quantity(text, "--slope", "radian", "an angle with its unit, e.g. 32deg")
    if not 0 < radians < np.pi / 2:
        raise InputError("--slope", text, "between 0 and 90 degrees")
    return radians


def _length(text: str | None, field: str) -> float | None:
    if text is None:
        return None
    from camber.units import parse_quantity

    return parse_quantity(text, field, "m", "a length with its unit, e.g. 8mm", positive=True)


def _locate(error: InputError, table: dict, where: str) -> InputError:
    """Translate 'sample k' locations of the library into file lines, with the column and the
    cell as written in the file (``U [mm/s]``, ``'-20'``, not the SI value), and the library's
    ``n2`` into the option ``--n2``."""
    if error.field == "n2":
        return InputError("--n2", error.value, error.allowed, error.where)
    lines = table["lines"]
    if error.where and error.where.startswith("sample "):
        k = int(error.where.split()[1])
        if 0 <= k < len(lines):
            field, value = error.field, error.value
            if error.field in table["written"]:
                field, cells = table["written"][error.field]
                value = cells[k]
            return InputError(field, value, error.allowed, f"{where}, line {lines[k]}")
    return error


def predict_command(
    velocity: Path = typer.Argument(  # noqa: B008
        ..., help="CSV file with columns 'z \\[unit]', 'U \\[unit]' (and optionally "
        "'H \\[unit]')."),
    n2: float = typer.Option(..., "--n2", help="Second normal-stress difference N2 = "
                             "(sigma_yy - sigma_zz)/p; negative for a centre-peaked surface."),
    slope: str = typer.Option(..., "--slope", help="Slope angle with unit, e.g. 32deg."),
    out: Path = typer.Option(..., "--out", help="Output NetCDF file."),  # noqa: B008
    alpha: float = typer.Option(None, "--alpha", help="Power-law exponent of "
                                "u = U (1 - s^alpha) \\[default: 1]."),
    profile: str = typer.Option(None, "--profile", help="'bagnold' (alpha = 3/2) instead of "
                                "--alpha."),
    height: str = typer.Option(None, "--height", help="Centreline height H0 with unit, e.g. "
                               "8mm (or an H column)."),
    mu: float = typer.Option(None, "--mu", help="Friction mu \\[default: (1 - N2) tan(slope)]."),
    smoothing: float = typer.Option(None, "--smoothing", help="Smoothing-spline penalty "
                                    "(m^3) \\[default: by generalised cross-validation]."),
    run: str = typer.Option(None, "--run", help="The run to use when the file has a 'run' "
                            "column."),
    plot: Path = typer.Option(None, "--plot",  # noqa: B008
                              help="Also write the two-panel figure (PNG)."),
    n_s: int = typer.Option(65, "--n-s", help="Grid nodes through the depth."),
    n_z: int = typer.Option(201, "--n-z", help="Grid nodes across the slope."),
    force: bool = typer.Option(False, "--force", help="Overwrite existing output files."),
) -> None:
    from camber.io.netcdf import check_writable, write_dataset
    from camber.io.profiles import read_velocity_csv
    from camber.thin_layer import Bagnold, Grid, predict

    check_writable(out, force, "--out")
    if plot is not None:
        check_writable(plot, force, "--plot")
        if Path(plot).resolve() == Path(out).resolve():
            raise InputError("--plot", str(plot), "a file other than --out")
    if profile is not None and alpha is not None:
        raise InputError("--profile", profile, "either --profile or --alpha, not both")
    if profile is not None and profile.lower() != "bagnold":
        raise InputError("--profile", profile, "bagnold (or --alpha for a power law)")
    shape = Bagnold() if profile is not None else None
    slope_rad = _angle(slope)
    centreline = _length(height, "--height")
    table = read_velocity_csv(velocity, run)
    if centreline is not None and table["H"] is not None:
        raise InputError("--height", height, "either --height or an H column, not both")
    if centreline is None and table["H"] is None:
        raise InputError("--height", None, "a centreline height (e.g. --height 8mm) or an "
                         "'H [unit]' column in the file")
    source = table["metadata"].get("source", "")
    attrs = {"input_file": str(velocity), "input_source": source or "not stated",
             "synthetic": int("synthetic" in source.lower())}
    if run is not None:
        attrs["input_run"] = run
    try:
        ds = predict(table["z"], table["U"], n2=n2, slope=slope_rad,
                     alpha=(1.0 if alpha is None else alpha) if shape is None else None,
                     profile=shape, centreline_height=centreline, H=table["H"], friction=mu,
                     smoothing=smoothing, grid=Grid(n_s=n_s, n_z=n_z), attrs=attrs)
    except InputError as error:
        raise _locate(error, table, str(velocity)) from None
    figure_png = None
    if plot is not None:
        from camber.plotting.thin_layer import png_bytes, secondary_flow_figure

        figure_png = png_bytes(secondary_flow_figure(ds))
    write_dataset(ds, out, overwrite=force)
    if figure_png is not None:
        from camber.plotting.thin_layer import save_png

        save_png(figure_png, plot)
    _summary(ds, out, plot)


def _summary(ds, out: Path, plot: Path | None) -> None:
    console = Console()
    a = ds.attrs
    table = Table(title="camber predict: thin-layer prediction (SI units)")
    table.add_column("quantity")
    table.add_column("value")
    surface = ds["surface_cross_velocity"].values
    k = int(np.argmax(np.abs(surface)))
    rows = [
        ("height exponent lambda (Eq. 20)", f"{a['height_exponent_lambda']:.6g}"),
        ("friction mu", f"{a['friction_mu']:.6g} ({a['friction_mu_source']})"),
        ("centre z_ref, H0, U0", f"{a['z_reference_m']:.6g} m, {a['H0_m']:.6g} m, "
         f"{a['U0_m_per_s']:.6g} m/s"),
        ("U(z) smoothing", f"{a.get('surface_velocity_smoothing_method', '')}: "
         f"{a.get('surface_velocity_smoothing_m3', float('nan')):.3g} m^3, "
         f"{a.get('surface_velocity_effective_degrees_of_freedom', float('nan')):.3g} "
         f"degrees of freedom, residual rms {a.get('surface_velocity_residual_rms', 0):.3g} m/s"),
        ("max |surface cross velocity| (Eq. 22)",
         f"{abs(surface[k]):.3g} m/s at z = {float(ds['z'][k]):.4g} m "
         f"(toward {'+' if surface[k] > 0 else '-'}z)"),
        ("max |net cross flux| (Eq. 17)", f"{np.max(np.abs(ds['net_cross_flux'].values)):.3g} "
         "m^2/s"),
    ]
    for j in range(ds.sizes["eddy"]):
        rows.append((f"eddy {j + 1}: centre z, y; psi; circulation",
                     f"{float(ds['eddy_z'][j]):.4g} m, {float(ds['eddy_y'][j]):.3g} m; "
                     f"{float(ds['eddy_stream_function'][j]):.3g} m^2/s; "
                     f"{float(ds['eddy_circulation'][j]):.3g} m^2/s"
                     + ("" if int(ds['eddy_closed'][j]) else " (cut by the domain edge)")))
    for row in rows:
        table.add_row(*row)
    console.print(table)
    console.print(f"wrote {out}" + (f" and {plot}" if plot else ""))


def register(app: typer.Typer) -> None:
    app.command("predict", help=HELP)(predict_command)
