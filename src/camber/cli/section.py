"""``camber section CONFIG.toml --out section.nc [--plot section.png] [--secondary]``: the
cross-section solver (part 1: down-slope flow; part 2: secondary flow and the
curved free surface). Command reference: docs/numerics/section_cli.md."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer

HELP = """Solve the steady down-slope flow in a channel cross-section (part 1) and, with
--secondary, its first-order secondary flow and free-surface deflection (part 2).

Part 1 writes u, p, I, the static mask, U(z) and the flux; part 2 adds v, w, the stream
function psi, the pressure correction, the surface deflection H(z) - H0 and the vortex centres
and strengths, and prints the vortices, the centre-minus-edge deflection, the net cross flux
and the linear-solve residual. The secondary flow is on if --secondary is given OR the config
has \\[secondary] enabled = true. Nothing is written on bad input (exit 2) or when a solver fails
(exit 3); an existing output is replaced only with --force. See docs/numerics/section_cli.md.
"""


def section(
    config: Annotated[Path, typer.Argument(help="TOML configuration (camber.section.config).")],
    out: Annotated[Path, typer.Option("--out", help="NetCDF output (u, p, I, static, U(z); "
                                                    "with --secondary also v, w, psi, ...).")],
    plot: Annotated[Path | None, typer.Option("--plot", help="Optional PNG figure.")] = None,
    secondary: Annotated[bool, typer.Option(
        "--secondary", help="Also solve the secondary flow and surface deflection (part 2); "
                            "ORed with \\[secondary] enabled = true in the config.")] = False,
    force: Annotated[bool, typer.Option("--force", help="Overwrite existing outputs.")] = False,
    quiet: Annotated[bool, typer.Option("--quiet", help="No progress/Newton report.")] = False,
) -> None:
    from camber.io.atomic import check_output_and_figure, write_with_figure
    from camber.io.netcdf import write_dataset
    from camber.models.section import MODEL
    from camber.section.config import load_config
    from camber.section.physical_regime import flow_regime

    cfg = load_config(config)
    run = MODEL.build(cfg, verbose=not quiet, secondary=secondary)
    regime = flow_regime(run.problem)  # "no steady flow" was refused by MODEL.build
    with_secondary = run.secondary and not regime.at_rest
    check_output_and_figure(out, plot, force)
    result = MODEL.solve(run, log=None if quiet else (lambda line: typer.echo(line, err=True)))
    solution = result.solution
    ds = result.to_dataset()
    ds.attrs["config"] = Path(config).read_text()
    ds.attrs["flow_regime"] = regime.kind
    png = None
    if plot is not None:  # rendered before anything is written: a plotting failure leaves nothing
        from camber.plotting.section import render_section_figure

        png, exaggeration = render_section_figure(ds)
        if exaggeration is not None:
            ds.attrs["plot_surface_deflection_exaggeration"] = exaggeration
    write_with_figure(lambda: write_dataset(ds, out, overwrite=force), plot, png, force)
    if regime.at_rest:
        typer.echo(regime.line())
    u_max = ds.surface_velocity.max().item()
    typer.echo(f"wrote {out}: flux {solution.flux:.6g} m^3/s, max U {u_max:.6g} m/s,"
               f" {solution.iterations} Newton steps, |R|/|F| = {solution.residual:.2e}"
               + (f"; figure {plot}" if plot is not None else ""))
    if cfg.solver.error_estimate:
        typer.echo(error_estimate_report(ds))
    if with_secondary:
        for line in secondary_report(ds):
            typer.echo(line)


def error_estimate_report(ds) -> str:
    """The line on the estimated discretisation error, read from the Dataset."""
    parts = []
    for name, label in (("flux", "flux"), ("max_surface_velocity", "max U")):
        var = ds.get(f"{name}_error_estimate")
        if var is None:
            continue
        value = float(ds[name].values)
        order = var.attrs["observed_order"]
        parts.append(f"{label} {float(var.values):.2g} ({float(var.values) / abs(value):.1e} "
                     f"relative; {var.attrs['status']}, observed order {order:.2f})")
    if not parts and ds.attrs.get("flow_regime") == "at rest":
        return "estimated discretisation error: none (the layer at rest is exact: u = 0)"
    if not parts:
        return ("estimated discretisation error: none (fewer than three nested grids: nz and "
                "ny must be divisible by 4 with nz/4 and ny/4 >= 4)")
    return "estimated discretisation error: " + "; ".join(parts)


def secondary_report(ds) -> list[str]:
    """The lines ``camber section --secondary`` prints, every number read from the Dataset
    (units: mm for positions and deflections, SI otherwise). The vortices are the Dataset's
    (sign regions above ``vortex_threshold_fraction_of_max_psi`` of max|ψ|, docs §1); weaker
    sign regions, if any, are listed after them as weak cells."""
    psi_max = float(np.max(np.abs(ds["stream_function"].values)))
    fraction = float(ds.attrs["vortex_threshold_fraction_of_max_psi"])
    # the down-slope flow's own scale: max u times the channel depth (m^2/s)
    scale = float(np.max(ds["u"].values)) * float(np.ptp(ds["y"].values))
    count = ds.sizes["vortex"]
    lines = [f"secondary flow: {count} {'vortex' if count == 1 else 'vortices'} (regions above "
             f"{100 * fraction:g} % of max|psi|), max|psi| = {psi_max:.6g} m^2/s "
             f"(max|psi|/(max u * depth) = {psi_max / scale if scale > 0 else 0.0:.3g}; "
             "psi > 0 turns anticlockwise, z to the right, y up)"]
    for kind, prefix in (("vortex", "vortex"), ("weak_cell", "weak cell")):
        if f"{kind}_z" not in ds:
            continue
        z, y = ds[f"{kind}_z"].values, ds[f"{kind}_y"].values
        strength = ds[f"{kind}_strength"].values
        relative = np.abs(strength) / psi_max if psi_max > 0 else np.zeros_like(strength)
        if kind == "weak_cell" and z.size:
            lines.append(f"  weak cells (< {100 * fraction:g} % of max|psi|, not vortices): "
                         f"{z.size}")
        for k in range(z.size):
            turn = "anticlockwise" if strength[k] > 0 else "clockwise"
            lines.append(f"  {prefix} {k + 1}: centre z = {z[k] * 1e3:.6g} mm, "
                         f"y = {y[k] * 1e3:.6g} mm, strength psi = {strength[k]:.6g} m^2/s "
                         f"({turn}, {100 * relative[k]:.3g} % of max|psi|)")
    dh = float(ds.attrs["surface_deflection_centre_minus_edge_m"])
    where = "centre higher" if dh > 0 else ("centre lower" if dh < 0 else "flat")
    lines.append(f"  surface deflection: Delta h = h(centre) - h(edge) = {dh * 1e3:.6g} mm"
                 f" ({where})")
    lines.append(f"  net cross flux: {ds.attrs['secondary_net_cross_flux_m3_s']:.6g} m^3/s")
    lines.append(f"  linear solve: |r|/|b| = {ds.attrs['secondary_relative_residual']:.6g}")
    if "plot_surface_deflection_exaggeration" in ds.attrs:
        from camber.plotting.section import format_factor

        factor = format_factor(float(ds.attrs["plot_surface_deflection_exaggeration"]))
        lines.append(f"  figure: surface deflection drawn x{factor}")
    return lines


def register(app: typer.Typer) -> None:
    app.command("section", help=HELP)(section)
