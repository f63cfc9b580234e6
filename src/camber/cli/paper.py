"""``camber paper``: the main job behind ``make demo`` -- the paper's analysis and its report."""

from __future__ import annotations

import time
from pathlib import Path

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from camber.cli.fit import BootstrapOption, BootstrapSeedOption, SigmaHOption, SigmaUOption
from camber.errors import InputError

#: the files of a run besides the figures (camber.report.html.FIGURE_CAPTIONS)
OUTPUTS = ("report.html", "results.json", "rheology_checks.json")


def paper(
    data: Path = typer.Option(None, "--data", help="Profile data file (CSV or NetCDF; see "  # noqa: B008
                              "'camber fit --help'). Default: the bundled SYNTHETIC demo set."),
    out: Path = typer.Option(Path("out"), "--out", help="Output directory."),  # noqa: B008
    alpha: float = typer.Option(1.0, "--alpha", help="Power-law exponent of the depth profile "
                                "(Eq. 18) for lambda and N2."),
    mask_threshold: float = typer.Option(None, "--mask-threshold", help="Validity threshold "
                                         "of H |U_z| / U (default 0.3)."),
    bootstrap: BootstrapOption = 200,
    seed: BootstrapSeedOption = 20120101,
    sigma_h: SigmaHOption = None,
    sigma_u: SigmaUOption = None,
    verify_timeout: float = typer.Option(50.0, "--verify-timeout", help="Wall-clock budget (s) "
                                         "of the symbolic verification, run in parallel; 0 "
                                         "skips it. A cached table (see 'camber verify "
                                         "--help') is used at once."),
    no_cache: bool = typer.Option(False, "--no-cache", help="Derive the symbolic verification "
                                  "afresh (within --verify-timeout), ignoring its cache."),
    material: Path = typer.Option(None, "--material", help="A DEM-calibrated material "  # noqa: B008
                                  "(camber calibrate): adds the section 'N2 from the DEM'."),
    force: bool = typer.Option(False, "--force", help="Replace the results of an earlier run "
                               "in OUT (report.html, results.json, figures)."),
    laboratory: bool = typer.Option(True, "--laboratory/--no-laboratory", help="Add the "
                                    "section on the paper's laboratory channel (sand, 32 deg; "
                                    "camber.laboratory, about 10-30 s)."),
) -> None:
    """Run the paper's analysis and write OUT/report.html, OUT/results.json and the figures.

    Parts: symbolic verification of Eq. 3-22, the Eq. 1 identities, the lambda(N2, alpha) table,
    fits of Eq. 21 and Eq. 23 (all points and masked) with bootstrap and N2 inference, and the
    thin-layer eddy prediction for a representative run. Each output is written atomically; an
    earlier run's results in OUT are replaced only with --force; a rejected input writes nothing.
    """
    from camber.cli.fit import quantity_option
    from camber.data import demo_profiles_path
    from camber.experiments.validity import DEFAULT_THRESHOLD
    from camber.io.atomic import check_output_folder, write_file_atomic
    from camber.report.html import FIGURE_CAPTIONS, make_figures, render_report
    from camber.report.paper import run_paper

    t0 = time.perf_counter()
    console = Console()
    if bootstrap < 0:
        raise InputError("--bootstrap", bootstrap, ">= 0")
    if not alpha > 0:
        raise InputError("--alpha", alpha, "> 0")
    threshold = DEFAULT_THRESHOLD if mask_threshold is None else mask_threshold
    if not threshold > 0:
        raise InputError("--mask-threshold", threshold, "> 0")
    if verify_timeout < 0 or verify_timeout != verify_timeout:
        raise InputError("--verify-timeout", verify_timeout, "seconds >= 0 (0 skips the "
                         "symbolic verification)")
    check_output_folder(out, OUTPUTS + tuple(FIGURE_CAPTIONS), overwrite=force)
    sH = quantity_option(sigma_h, "--sigma-h", "m")
    sU = quantity_option(sigma_u, "--sigma-u", "m/s")
    data_path = data if data is not None else demo_profiles_path()
    if material is not None:
        from camber.materials import load_material

        load_material(material, field="--material")  # a bad file exits 2 before any work
    results = run_paper(data_path, alpha=alpha, threshold=threshold, bootstrap=bootstrap,
                        seed=seed, verify_timeout_s=verify_timeout, sigma_H=sH, sigma_U=sU,
                        laboratory_channel=laboratory,
                        use_cache=not no_cache,
                        material=material,
                        progress=lambda line: console.print(f"[dim]{escape(line)}"))

    table = Table(title="Eq. 1: exact identities, evaluated numerically")
    for col in ("identity", "law", "max rel. residual", "status"):
        table.add_column(col)
    for c in results.rheology["checks"]:
        table.add_row(escape(c["identity"]), escape(c["law"]),
                      f"{c['max_relative_residual']:.1e}", "pass" if c["passed"] else "FAIL")
    console.print(table)
    h = results.headline
    tag = " (SYNTHETIC data)" if h["synthetic"] else ""
    lam, h1 = h["lambda"], h["H1_m"]
    console.print(escape(
        f"headline{tag}: {h['what']}: lambda = {lam['value']:.4g} "
        f"[{lam['ci95'][0]:.4g}, {lam['ci95'][1]:.4g}], H1 = {h1['value'] * 1e3:.4g} mm "
        f"[{h1['ci95'][0] * 1e3:.4g}, {h1['ci95'][1] * 1e3:.4g}] (H_stop = "
        f"{(h['H_stop_m'] or float('nan')) * 1e3:.4g} mm)"))
    console.print(escape(f"N2: {h['n2_note']}"))
    if not results.prediction["built"]:
        console.print(escape(results.prediction["note"]))
    dem = results.dem_section
    if dem.get("built"):
        lo, hi = dem["surface_deflection_95_interval_m"]
        console.print(escape(
            f"N2 from the DEM ({dem['material']}): N2(I = {dem['reference_inertial_number']:g}) "
            f"= {dem['n2_at_reference']:.4g} ± {dem['n2_half_width_95']:.2g} (95 %); "
            f"surface deflection {dem['surface_deflection_m'] * 1e3:.4g} mm "
            f"[{lo * 1e3:.4g}, {hi * 1e3:.4g}] mm"))
    else:
        console.print(escape(f"N2 from the DEM: {dem.get('note', '')}"))

    t_fig = time.perf_counter()
    figures = make_figures(results)
    results.figures = figures
    results.timings_s["figures"] = round(time.perf_counter() - t_fig, 3)
    sym = results.finish_symbolic()
    console.print(escape("symbolic verification: " + (
        ", ".join(f"{k} {v}" for k, v in sym["counts"].items()) if sym["built"]
        else sym["note"])))
    import json

    out.mkdir(parents=True, exist_ok=True)
    for name, png in figures.items():
        write_file_atomic(out / name, png, overwrite=force)
    results.timings_s["total"] = round(time.perf_counter() - t0, 3)
    document = render_report(results, figures)
    record = results.as_json()
    write_file_atomic(out / "rheology_checks.json",
                      json.dumps({"checks": results.rheology["checks"]}, indent=2),
                      overwrite=force)
    write_file_atomic(out / "results.json",
                      json.dumps(record, indent=2, allow_nan=False, default=float),
                      overwrite=force)
    write_file_atomic(out / "report.html", document, overwrite=force)
    console.print(f"wrote {out / 'report.html'}, {out / 'results.json'} and "
                  f"{len(figures)} figures in {results.timings_s['total']:.1f} s")
    if sym["built"] and (sym["counts"].get("error") or sym.get("not_as_expected")):
        console.print(escape(f"note: the symbolic verification reports {sym['counts']} "
                             f"({sym.get('not_as_expected')} not as expected); see the report "
                             "and 'camber verify'"))
    if not results.rheology["all_passed"]:
        raise typer.Exit(1)


def register(app: typer.Typer) -> None:
    app.command("paper")(paper)
