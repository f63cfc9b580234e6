"""``camber fit``: fit Eq. 21 or Eq. 23 to laboratory H(z), U(z) profiles; infer N2."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from camber.errors import InputError
from camber.io.atomic import check_output_folder, write_file_atomic

HELP = """Fit Eq. 21 (--model power) or Eq. 23 (--model offset) to profile data; infer N2.

\b
DATA is a CSV (or NetCDF) file, one row per measured point:
  # source: where the numbers come from        (required, free text)
  # slope: 32 deg                              (optional metadata, with units)
  # grain_diameter: 0.45 mm
  # H_stop: 4.5 mm
  # material: angular sand
  run,flow_rate \\[g/s],z \\[mm],H \\[mm],U \\[mm/s],sigma_H \\[mm],sigma_U \\[mm/s]
  Q31,31,-40.0,6.10,12.3,0.1,0.3
\b
Columns run, flow_rate, z, H, U are required; sigma_H, sigma_U are optional
(else '# sigma_H: 0.1 mm' / '# sigma_U: 0.3 mm/s' lines or --sigma-h/--sigma-u).
Units: anything the pint units library parses. z = 0 need not be the centre.
Rejected input (missing/unknown column, bad unit or dimension, NaN/inf,
duplicate (run, z), H <= 0, U < 0, < 3 points per run, non-numeric cell,
no source) is one error line and exit status 2; nothing is written.
\b
The fit uses the effective-variance method (errors in H and U), scaled
covariance and t-based 95% intervals, plus a seeded bootstrap over runs.
Eq. 21 is fitted as H = S (U/U_ref)^lambda (H0, U0 are not separately
identifiable). Writes OUT/fit.json and OUT/*.png. See docs/fitting.md.
"""


def quantity_option(text: str | None, field: str, unit: str) -> float | None:
    """A command-line quantity ('0.1 mm') in SI ``unit``, > 0; None passes through."""
    if text is None:
        return None
    from camber.units import parse_quantity

    return parse_quantity(text, field, unit, f"a quantity convertible to {unit}, e.g. '0.1 mm'",
                          positive=True)


def _n2_range(text: str) -> tuple[float, float]:
    from camber.rheology.coefficients import check_second_normal_stress_difference

    try:
        lo, hi = (float(t) for t in text.split(","))
    except ValueError:
        raise InputError("--n2-range", text, "two numbers 'lo,hi', e.g. '-0.2,0'") from None
    if not lo < hi:  # also refuses NaN
        raise InputError("--n2-range", text, "two numbers 'lo,hi' with lo < hi, e.g. '-0.2,0'")
    for end in (lo, hi):
        check_second_normal_stress_difference(end, "--n2-range")
    return lo, hi


def profile_option(name: str | None):
    """The thin-layer profile object named on the command line (None: use --alpha)."""
    if name is None:
        return None
    from camber.experiments.inference import thin_layer_module

    tl = thin_layer_module()
    if tl is None:
        raise InputError("--profile", name, "only --alpha (camber.thin_layer is not built)")
    choices = {"bagnold": getattr(tl, "Bagnold", None)}
    if name.lower() not in choices or choices[name.lower()] is None:
        raise InputError("--profile", name, "bagnold (or use --alpha for a power law)")
    return choices[name.lower()]()


#: the figures ``camber fit`` writes into --out (with fit.json)
FIGURES = ("profiles.png", "collapse.png", "shear_ratio.png")


def write_json_atomic(data: dict, target: Path, overwrite: bool = True) -> None:
    """Write JSON (no NaN) atomically: temporary name in the same folder, then rename (or, with
    ``overwrite=False``, link: an existing file is refused)."""
    write_file_atomic(target, json.dumps(data, indent=2, allow_nan=False, default=float),
                      overwrite=overwrite)


def _fmt(p, scale=1.0, digits=4) -> str:
    lo, hi = p.ci95
    return f"{p.value * scale:.{digits}g} [{lo * scale:.{digits}g}, {hi * scale:.{digits}g}]"


def n2_text(n2) -> str:
    """Short form of an N2 inference for tables."""
    if n2.value is None:
        return "no finite N2 (Eq. 20)" if n2.bound is not None else "not built"
    return f"{n2.value:.3g} [{n2.ci95[0]:.3g}, {n2.ci95[1]:.3g}]"


def fit_table(title: str, rows) -> Table:
    """A rich table with one column per (label, fit, n2) and one row per quantity."""
    table = Table(title=title)
    table.add_column("quantity")
    for label, _fit, _n2 in rows:
        table.add_column(escape(label))

    def boot(p):
        return "-" if p.bootstrap_ci95 is None else \
            f"[{p.bootstrap_ci95[0]:.4g}, {p.bootstrap_ci95[1]:.4g}]"

    lines = [
        ("points (runs)", lambda f, n: f"{f.n_points} ({f.n_runs})"),
        ("lambda [95% CI]", lambda f, n: _fmt(f.parameter("lambda"))),
        ("lambda bootstrap CI", lambda f, n: boot(f.parameter("lambda"))),
        ("H1 [mm]", lambda f, n: _fmt(f.parameter("H1"), 1e3) if "H1" in f.parameter_names
         else "-"),
        ("S [mm] (H or H-H1 at U_ref)", lambda f, n: _fmt(f.parameter("scale"), 1e3)),
        ("U_ref [mm/s]", lambda f, n: f"{f.U_ref * 1e3:.4g}"),
        ("chi2/dof", lambda f, n: f"{f.reduced_chi2:.3g}"),
        ("AIC / BIC", lambda f, n: f"{f.aic:.1f} / {f.bic:.1f}"),
        ("N2", lambda f, n: n2_text(n)),
    ]
    for name, cell in lines:
        table.add_row(escape(name), *(escape(cell(f, n)) for _label, f, n in rows))
    return table


# the options of the profile fit that `camber paper` shares
BootstrapOption = Annotated[int, typer.Option("--bootstrap",
                                              help="Bootstrap replicates over runs.")]
BootstrapSeedOption = Annotated[int, typer.Option("--seed", help="Seed of the bootstrap.")]
SigmaHOption = Annotated[str | None, typer.Option("--sigma-h", help="Override sigma_H, e.g. "
                                                  "'0.1 mm'.")]
SigmaUOption = Annotated[str | None, typer.Option("--sigma-u", help="Override sigma_U, e.g. "
                                                  "'0.3 mm/s'.")]


def fit(
    data: Path = typer.Argument(..., help="Profile data file (CSV or NetCDF); see above."),  # noqa: B008, E501
    model: str = typer.Option("power", "--model", help="power (Eq. 21) or offset (Eq. 23)."),
    alpha: float = typer.Option(1.0, "--alpha", help="Power-law exponent of u = U(1 - s^alpha) "
                                "used to infer N2 (Eq. 20)."),
    profile: str = typer.Option(None, "--profile", help="Instead of --alpha: a profile shape "
                                "(bagnold)."),
    mask_threshold: float = typer.Option(0.3, "--mask-threshold", help="The masked fit (the "
                                         "default) uses only points with H |U_z| / U <= X (the "
                                         "theory's validity); both fits are shown, the masked "
                                         "one goes first in fit.json."),
    no_mask: bool = typer.Option(False, "--no-mask", help="Put the fit of all points first "
                                 "(the masked fit is then 'other' in fit.json)."),
    out: Path = typer.Option(Path("fit-out"), "--out", help="Output directory."),  # noqa: B008
    bootstrap: BootstrapOption = 200,
    seed: BootstrapSeedOption = 20120101,
    sigma_h: SigmaHOption = None,
    sigma_u: SigmaUOption = None,
    n2_range: str = typer.Option("-0.2,0", "--n2-range", help="N2 range for the predicted "
                                 "lambda table, 'lo,hi'."),
    force: bool = typer.Option(False, "--force", help="Overwrite existing outputs."),
) -> None:
    from camber.experiments.analysis import analyse_model, fit_record
    from camber.experiments.inference import n2_plausibility
    from camber.io.profiles import read_profiles
    from camber.plotting import experiments as plots

    if model not in ("power", "offset"):
        raise InputError("--model", model, "power or offset")
    if bootstrap < 0:
        raise InputError("--bootstrap", bootstrap, ">= 0")
    if not (alpha > 0):
        raise InputError("--alpha", alpha, "> 0")
    if not (mask_threshold > 0):
        raise InputError("--mask-threshold", mask_threshold, "> 0")
    sH = quantity_option(sigma_h, "--sigma-h", "m")
    sU = quantity_option(sigma_u, "--sigma-u", "m/s")
    rng = _n2_range(n2_range)
    prof = profile_option(profile)
    check_output_folder(out, ["fit.json", *FIGURES], overwrite=force)
    target = out / "fit.json"
    ds = read_profiles(data)
    threshold = mask_threshold
    result = analyse_model(ds, model, alpha=None if prof else alpha, profile=prof,
                           threshold=threshold, bootstrap=bootstrap, seed=seed,
                           n2_range=rng, sigma_H=sH, sigma_U=sU)
    use_mask = not no_mask and result.masked is not None
    fit_, n2 = result.primary(use_mask)
    record = fit_record(fit_, n2, threshold)
    record["n2_plausibility"] = n2_plausibility(n2)
    other = result.unmasked if use_mask else result.masked
    other_n2 = result.n2_unmasked if use_mask else result.n2_masked
    record["other"] = None if other is None else {**fit_record(other, other_n2, threshold),
                                                  "n2_plausibility": n2_plausibility(other_n2)}
    record["data"] = {"file": str(data), "source": ds.attrs.get("source"),
                      "synthetic": plots.is_synthetic(ds)}
    record["predicted_lambda"] = None if result.predicted is None else [
        {"n2": a, "lambda": b} for a, b in result.predicted]

    console = Console()
    tag = " (SYNTHETIC data)" if plots.is_synthetic(ds) else ""
    rows = [("all points", result.unmasked, result.n2_unmasked)]
    if result.masked is not None:
        rows.append((f"H|U_z|/U <= {threshold:g}", result.masked, result.n2_masked))
    console.print(fit_table(f"Eq. {fit_.equation} fits of {data.name}{tag}", rows))
    console.print(f"N2: {n2.note}")
    verdict = n2_plausibility(n2)
    if not verdict["plausible"]:
        console.print(escape(f"N2 flagged as implausible: {verdict['reason']}"))
    if result.predicted is not None:
        pred = ", ".join(f"N2 = {a:g}: {b:.4g}" for a, b in result.predicted)
        console.print(f"lambda predicted by the theory ({n2.profile}): {pred}; "
                      f"fitted lambda = {fit_.parameter('lambda').value:.4g}")
    figures = {
        "profiles.png": plots.profiles_figure(ds),
        "collapse.png": plots.collapse_figure(
            ds, [(f"Eq. {f.equation} {lab}", f) for lab, f, _ in rows], mask=result.mask),
        "shear_ratio.png": plots.shear_ratio_figure(ds, result.ratio, threshold),
    }
    pngs = {name: plots.png_bytes(fig) for name, fig in figures.items()}
    out.mkdir(parents=True, exist_ok=True)
    for name, data_bytes in pngs.items():
        write_file_atomic(out / name, data_bytes, overwrite=force)
    record["figures"] = sorted(pngs)
    write_json_atomic(record, target, overwrite=force)
    console.print(f"wrote {target} and {', '.join(sorted(pngs))}")


def register(app: typer.Typer) -> None:
    app.command("fit", help=HELP)(fit)
