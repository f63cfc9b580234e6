"""From a ``camber dem shear`` file to a material file (``camber-material/1``).

:func:`calibrate_dataset` fits μ(I) (Jop–Forterre–Pouliquen) and chooses the laws of φ(I),
N1(I), N2(I) (:mod:`camber.calibration.forms`) from the steady averages of every finished run,
against the measured inertial number I = γ̇ d sqrt(ρ_s/p) with p = −σ_zz (camber's convention,
docs/dem.md §2). :func:`material_text` writes the TOML of docs/material_format.md: every fitted
value with ``provenance = "measured"``, its standard error, its 95 % interval and a reference
naming the DEM file (name, SHA-256, run settings); each law with the covariance of its
parameters. Grain diameter and density are not measured by the (dimensionless) DEM: they are
written as ``assumed`` values given to the command.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from camber import __version__
from camber.calibration.forms import Fit, LawChoice, choose_law, fit_form
from camber.errors import InputError

__all__ = ["Calibration", "calibrate_dataset", "calibration_points", "material_text",
           "QUANTITIES", "file_sha256"]

#: material table -> (variable of the DEM file, description)
QUANTITIES = {
    "friction": ("friction_coefficient", "mu(I) = sigma_xy/p"),
    "volume_fraction": ("volume_fraction", "phi(I)"),
    "first_normal_stress_difference": ("n1", "N1(I) = (sigma_xx - sigma_yy)/p"),
    "second_normal_stress_difference": ("n2", "N2(I) = (sigma_yy - sigma_zz)/p"),
}
_NAME = re.compile(r"^[a-z0-9]+(-[a-z0-9]+)*$")


@dataclass(frozen=True)
class Calibration:
    """The fits of one calibration.

    Attributes
    ----------
    laws
        Material table name -> :class:`LawChoice` (friction: one candidate).
    points
        Material table name -> (I, y, stderr) used.
    source, source_sha256
        The DEM file and its hash.
    run
        A one-line description of the DEM runs (particles, strain, seed, contact model).
    unsteady
        Inertial numbers of runs in which no steady state was detected (still used).
    """

    laws: dict[str, LawChoice]
    points: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]
    source: str
    source_sha256: str
    run: str
    unsteady: list[float]


def file_sha256(path: str | Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def _run_description(ds: xr.Dataset) -> str:
    a = ds.attrs
    return (f"N = {a.get('dem_particles')} spheres, strain {a.get('dem_strain')}, seed "
            f"{a.get('dem_seed')}, mu_p = {a.get('dem_friction')}, e = "
            f"{a.get('dem_restitution')}, +-{a.get('dem_polydispersity')} diameters, kappa = "
            f"{a.get('dem_stiffness')}; {a.get('source', 'LAMMPS')}")


def calibration_points(ds: xr.Dataset, source: str | Path
                       ) -> tuple[dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
                                  list[float]]:
    """The points (I, y, stderr) of each fitted law, by material table, from the finished runs
    of a checked ``camber dem shear`` Dataset, and the imposed I of the unsteady ones used.

    A finished run must have a finite, positive measured I and finite values with standard
    errors > 0 (weights of the fit); an InputError names the variable, the imposed I and the
    file otherwise. At least 3 finished runs (μ(I) has 3 parameters).
    """
    from camber.dem.dataset import check_shear_dataset

    where = str(source)
    check_shear_dataset(ds, where)
    imposed = np.asarray(ds["inertial_number"].values, dtype=float).ravel()
    finished = (ds["status"] == "finished").values.ravel() if "status" in ds \
        else np.ones(imposed.size, dtype=bool)
    I = np.asarray(ds["inertial_number_measured"].values, dtype=float).ravel()
    if finished.sum() < 3:
        raise InputError("inertial_number", int(finished.sum()),
                         "at least 3 finished runs to fit mu(I) (3 parameters)", where=where)
    checks = [("inertial_number_measured", I, lambda v: np.isfinite(v) & (v > 0),
               "a finite measured inertial number > 0 in every finished run")]
    for var, _ in QUANTITIES.values():
        checks.append((var, np.asarray(ds[var].values, dtype=float).ravel(), np.isfinite,
                       "a finite value in every finished run"))
        checks.append((var + "_stderr", np.asarray(ds[var + "_stderr"].values,
                                                   dtype=float).ravel(),
                       lambda v: np.isfinite(v) & (v > 0),
                       "a finite standard error > 0 in every finished run (a fit weight)"))
    for name, values, good, allowed in checks:
        with np.errstate(invalid="ignore"):
            bad = finished & ~good(values)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise InputError(name, float(values[k]), allowed,
                             where=f"{where}, inertial_number = {imposed[k]:g}")
    steady = np.asarray(ds["steady"].values, dtype=float).ravel()
    unsteady = [float(v) for v, s, k in zip(imposed, steady, finished, strict=True)
                if k and not s >= 0.5]
    points = {}
    for table, (var, _) in QUANTITIES.items():
        y = np.asarray(ds[var].values, dtype=float).ravel()[finished]
        s = np.asarray(ds[var + "_stderr"].values, dtype=float).ravel()[finished]
        points[table] = (I[finished], y, s)
    return points, unsteady


def calibrate_dataset(ds: xr.Dataset, source: str | Path) -> Calibration:
    """Fit the laws to the finished runs of a ``camber dem shear`` Dataset read from ``source``
    (the points of :func:`calibration_points`)."""
    points, unsteady = calibration_points(ds, source)
    laws = {}
    for table, (x, y, s) in points.items():
        if table == "friction":
            fit = fit_form("jop-forterre-pouliquen", x, y, s)
            laws[table] = LawChoice(chosen=fit, candidates={fit.form.name: fit})
        else:
            laws[table] = choose_law(x, y, s)
    return Calibration(laws=laws, points=points, source=Path(source).name,
                       source_sha256=file_sha256(source), run=_run_description(ds),
                       unsteady=unsteady)


def _toml_value(value) -> str:
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"no TOML form for {value!r}")


def _parameter(fit: Fit, key: str, reference: str) -> dict:
    low, high = fit.intervals[key]
    return {"value": fit.values[key], "stderr": fit.stderr[key], "interval": [low, high],
            "provenance": "measured", "reference": reference}


def material_text(cal: Calibration, name: str, grain_diameter: str, grain_density: str,
                  created: str | None = None) -> str:
    """The material TOML (docs/material_format.md) of a calibration."""
    if not _NAME.match(name):
        raise InputError("--name", name, "lower-case letters, digits and '-'")
    created = created or _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    source = f"camber dem shear {cal.source} (sha256 {cal.source_sha256[:16]}...): {cal.run}"
    lines = [
        'format = "camber-material/1"',
        f"name = {_toml_value(name)}",
        "summary = " + _toml_value(
            f"Frictional spheres calibrated by camber calibrate from {cal.source}: " + cal.run),
        "",
        "[grains]",
        "diameter = " + _toml_value({
            "value": grain_diameter, "provenance": "assumed",
            "reference": "chosen with camber calibrate --grain-diameter; the DEM is "
                         "dimensionless (d = 1)"}),
        "density = " + _toml_value({
            "value": grain_density, "provenance": "assumed",
            "reference": "chosen with camber calibrate --grain-density; the DEM is "
                         "dimensionless (rho_s = 1)"}),
    ]
    for table, (_, description) in QUANTITIES.items():
        choice = cal.laws[table]
        fit = choice.chosen
        n_points = fit.n
        criteria = ", ".join(f"{c.form.name} AICc = {c.aicc:.3f}"
                             for c in choice.candidates.values())
        chosen = ("the Jop-Forterre-Pouliquen form" if table == "friction"
                  else f"law chosen by AICc ({criteria})")
        reference = (f"{source}; weighted least-squares fit of {description} to {n_points} "
                     f"runs, {chosen}, chi2 = {fit.chi2:.3f}, Birge ratio {fit.birge:.3f}")
        lines += ["", f"[{table}]", f"law = {_toml_value(fit.form.name)}"]
        for key in fit.form.keys:
            lines.append(f"{key} = " + _toml_value(_parameter(fit, key, reference)))
        if fit.k > 1:
            lines.append("covariance = " + _toml_value(
                [[float(v) for v in row] for row in fit.covariance]))
    lines += ["", "[calibration]", f"source = {_toml_value(cal.source)}",
              f"source_sha256 = {_toml_value(cal.source_sha256)}",
              f"camber_version = {_toml_value(__version__)}",
              f"created = {_toml_value(created)}", ""]
    return "\n".join(lines)
