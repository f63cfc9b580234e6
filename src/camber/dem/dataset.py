"""The NetCDF layout of ``camber dem shear`` (CF conventions, dimension ``inertial_number``).

Per run (one sweep case, :func:`case_dataset`): the steady averages and their
Flyvbjerg–Petersen standard errors (``NAME`` and ``NAME_stderr``), the pressure measured against
its target, the strain discarded and averaged, and the full block series — the stress tensor
``stress(sample, component)`` and the volume fraction, shear rate, time and strain of every
block. :func:`shear_dataset` turns the sweep's assembled results into the file written by the
command; :func:`read_shear_file` reads such a file back (``camber calibrate``) and
:func:`check_shear_dataset` checks it: the format, every variable with its dimensions, a
numeric type and its units, and the imposed inertial numbers.

All values are in the DEM's reduced units: lengths in the mean diameter d, density in ρ_s,
stresses in the target mean pressure P₀, times in d sqrt(ρ_s/P₀) (docs/dem.md §1).
"""

from __future__ import annotations

import io
import os

import numpy as np
import xarray as xr

from camber.dem.analysis import AVERAGED, ShearSummary, summarise
from camber.dem.shear import STRESS_COMPONENTS, ShearRun
from camber.errors import InputError

__all__ = ["VARIABLES", "case_dataset", "shear_dataset", "check_shear_dataset",
           "read_shear_file", "FORMAT"]

FORMAT = "camber-dem-shear/1"  #: the ``format`` attribute of the file

#: name -> (long_name, units) of the averaged quantities (each also has ``NAME_stderr``)
VARIABLES: dict[str, tuple[str, str]] = {
    "friction_coefficient": ("effective friction mu = sigma_xy/p, p = -sigma_zz", "1"),
    "volume_fraction": ("solid volume fraction phi", "1"),
    "n1": ("first normal stress difference N1 = (sigma_xx - sigma_yy)/p, tension positive",
           "1"),
    "n2": ("second normal stress difference N2 = (sigma_yy - sigma_zz)/p, tension positive",
           "1"),
    "pressure": ("measured mean pressure P = -tr(sigma)/3", "P0"),
    "normal_pressure": ("measured vorticity normal stress p = -sigma_zz (the paper's p)", "P0"),
    "friction_coefficient_mean_pressure": ("sigma_xy/P, by the mean pressure", "1"),
    "n1_mean_pressure": ("(sigma_xx - sigma_yy)/P, by the mean pressure", "1"),
    "n2_mean_pressure": ("(sigma_yy - sigma_zz)/P, by the mean pressure", "1"),
    "shear_rate": ("measured shear rate d(xy)/dt / L_y", "(P0/rho_s)^(1/2)/d"),
    "inertial_number_measured": ("measured I = gamma_dot d sqrt(rho_s/p), p = -sigma_zz", "1"),
    "inertial_number_measured_mean_pressure": (
        "measured I = gamma_dot d sqrt(rho_s/P), P the mean pressure", "1"),
}
_SCALARS: dict[str, tuple[str, str]] = {
    "pressure_target": ("target mean pressure P0 of the pressure control", "P0"),
    "pressure_relative_deviation": ("measured mean pressure / target - 1", "1"),
    "transient_strain": ("shear strain discarded as transient (MSER-5 rule)", "1"),
    "strain_averaged": ("shear strain over which the averages are taken", "1"),
    "steady": ("1 if a steady state was detected in mu, phi and P (MSER-5)", "1"),
    "stderr_plateau": ("1 if every Flyvbjerg-Petersen error reached a plateau", "1"),
    "atom_steps": ("atom-steps computed (compression included)", "1"),
    "wall_seconds": ("wall time of the LAMMPS run (not reproducible)", "s"),
}
_SERIES: dict[str, tuple[str, str]] = {
    "stress": ("block-mean stress tensor (contact + kinetic about the measured streaming "
               "profile), tension positive", "P0"),
    "sample_strain": ("shear strain at the end of the block (measured from the tilt)", "1"),
    "sample_time": ("time at the end of the block since the start of the shear",
                    "d (rho_s/P0)^(1/2)"),
    "sample_volume_fraction": ("volume fraction at the end of the block", "1"),
    "sample_shear_rate": ("measured shear rate of the block", "(P0/rho_s)^(1/2)/d"),
    "sample_torque_density": ("block mean of the total contact torque on the grains per "
                              "volume (axial vector of the antisymmetric contact stress)",
                              "P0"),
}


def case_dataset(run: ShearRun, summary: ShearSummary | None = None) -> xr.Dataset:
    """One run as a Dataset: scalars and block series (dims ``sample``, ``component``)."""
    s = summary or summarise(run)
    p = run.params
    data = {}
    for name, (long_name, units) in VARIABLES.items():
        data[name] = ((), s.mean[name], {"long_name": long_name, "units": units})
        data[name + "_stderr"] = ((), s.stderr[name], {
            "long_name": f"standard error of {name} (Flyvbjerg-Petersen blocking)",
            "units": units})
    scalars = {
        "pressure_target": 1.0,
        "pressure_relative_deviation": s.mean["pressure"] - 1.0,
        "transient_strain": s.transient_strain,
        "strain_averaged": s.strain_averaged,
        "steady": float(s.steady),
        "stderr_plateau": float(all(s.plateau[name] for name in AVERAGED)),
        "atom_steps": float(run.atom_steps),
        "wall_seconds": run.seconds,
    }
    for name, value in scalars.items():
        long_name, units = _SCALARS[name]
        data[name] = ((), value, {"long_name": long_name, "units": units})
    series = {"stress": (("sample", "component"), run.stress),
              "sample_strain": (("sample",), run.strain),
              "sample_time": (("sample",), run.time),
              "sample_volume_fraction": (("sample",), run.volume_fraction),
              "sample_shear_rate": (("sample",), run.shear_rate),
              "sample_torque_density": (("sample", "axis"), run.torque_density)}
    for name, (dims, values) in series.items():
        long_name, units = _SERIES[name]
        data[name] = (dims, values, {"long_name": long_name, "units": units})
    nominal = p.block_strain * np.arange(1, p.blocks + 1)
    coords = {"sample": ("sample", nominal, {
                  "long_name": "nominal shear strain at the end of the sampling block",
                  "units": "1"}),
              "component": ("component", np.array(STRESS_COMPONENTS), {
                  "long_name": "stress component (x flow, y gradient, z vorticity)"}),
              "axis": ("axis", np.array(["x", "y", "z"]), {"long_name": "vector component"})}
    return xr.Dataset(data, coords=coords)


def shear_dataset(results: xr.Dataset, settings: dict, lammps_version: int) -> xr.Dataset:
    """The file of ``camber dem shear`` from the sweep's assembled results.

    ``settings`` are the run options common to every case (written as attributes
    ``dem_NAME``); the dimension ``inertial_number`` is the imposed I = γ̇ d sqrt(ρ_s/P₀).
    """
    ds = results.copy()
    ds["inertial_number"].attrs = {
        "long_name": "imposed inertial number I = gamma_dot d sqrt(rho_s/P0)", "units": "1"}
    attrs = {
        "Conventions": "CF-1.10",
        "format": FORMAT,
        "title": "Pressure-controlled simple shear of frictional spheres (LAMMPS, "
                 "Lees-Edwards), measured by camber dem shear",
        "source": f"LAMMPS {lammps_version} (PyPI lammps), input generated by camber",
        "units_note": "reduced units: mean diameter d, grain density rho_s, target mean "
                      "pressure P0 (all 1)",
        "convention": "x flow, y gradient, z vorticity; tension positive; "
                      "N1 = (sigma_xx - sigma_yy)/p, N2 = (sigma_yy - sigma_zz)/p, "
                      "p = -sigma_zz; *_mean_pressure variables divide by P = -tr(sigma)/3",
        "steady_state_rule": "MSER-5 truncation of mu(P), phi and P block series, the longest",
        "error_rule": "Flyvbjerg-Petersen blocking, first plateau level with >= 8 blocks",
        "sweep_model": results.attrs.get("model", "dem-shear"),
    }
    for key, value in settings.items():
        attrs[f"dem_{key}"] = value
    ds.attrs = attrs
    return ds


_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"  # a NetCDF4 file is an HDF5 file


def read_shear_file(path: str | os.PathLike, field: str = "DEM") -> xr.Dataset:
    """Read a ``camber dem shear`` file (NetCDF4) and check it (:func:`check_shear_dataset`).

    Every problem is an :class:`camber.errors.InputError` naming ``field`` (the argument the
    file came from) or the variable at fault, and the file: missing, a directory, unreadable,
    not NetCDF4, truncated or corrupt, another format, a variable missing or of the wrong
    dimensions, type or units.
    """
    from camber.io.text import read_input_bytes

    shown = str(path)
    kind = "camber dem shear file (NetCDF4)"
    data = read_input_bytes(path, field, kind)
    if not data.startswith(_HDF5_SIGNATURE):
        raise InputError(field, shown, f"a {kind}; this file does not start with the HDF5 "
                         f"signature ({len(data)} bytes)")
    try:
        with xr.open_dataset(io.BytesIO(data), engine="h5netcdf") as opened:
            ds = opened.load()
    except Exception as exc:  # noqa: BLE001 - h5py raises many types on corrupt files
        raise InputError(field, shown, f"a readable {kind}; it is truncated or corrupt "
                         f"({type(exc).__name__})") from None
    check_shear_dataset(ds, shown)
    return ds


def _expected_dims() -> dict[str, tuple[str, ...]]:
    dims = {name: ("inertial_number",) for name in (*VARIABLES, *_SCALARS)}
    dims.update({f"{name}_stderr": ("inertial_number",) for name in VARIABLES})
    dims.update({name: ("inertial_number", "sample") for name in _SERIES})
    dims["stress"] = ("inertial_number", "sample", "component")
    dims["sample_torque_density"] = ("inertial_number", "sample", "axis")
    return dims


def _expected_units() -> dict[str, str]:
    units = {name: u for name, (_, u) in (*VARIABLES.items(), *_SCALARS.items(),
                                          *_SERIES.items())}
    units.update({f"{name}_stderr": u for name, (_, u) in VARIABLES.items()})
    units["inertial_number"] = "1"
    return units


def check_shear_dataset(ds: xr.Dataset, where: str) -> None:
    """Refuse a file that is not in the ``camber dem shear`` format (InputError naming the
    attribute or variable): the ``format`` attribute, every variable, its dimensions, a numeric
    type and the units the format writes (reduced units: a file in other units is not one the
    calibration can read), imposed inertial numbers finite, > 0 and distinct, and a ``status``
    (if any) of ``finished``/``failed``."""
    if ds.attrs.get("format") != FORMAT:
        raise InputError("format", ds.attrs.get("format"), f"{FORMAT!r} (a camber dem shear "
                         "file)", where=where)
    needed = ["inertial_number", *VARIABLES, *(f"{n}_stderr" for n in VARIABLES), *_SCALARS,
              *_SERIES]
    missing = [name for name in needed if name not in ds.variables]
    if missing:
        raise InputError("variables", missing, "a complete camber dem shear file", where=where)
    dims = _expected_dims()
    for name, unit in _expected_units().items():
        var = ds[name]
        if name in dims and var.dims != dims[name]:
            raise InputError(name, f"dimensions {var.dims}", f"dimensions {dims[name]}",
                             where=where)
        if var.dtype.kind not in "fiub":
            raise InputError(name, f"values of type {var.dtype}", "numbers", where=where)
        if var.attrs.get("units") != unit:
            raise InputError(f"{name}.units", var.attrs.get("units"),
                             f"{unit!r} (the format's reduced units)", where=where)
    imposed = np.asarray(ds["inertial_number"].values, dtype=float)
    if imposed.size == 0 or not (np.all(np.isfinite(imposed)) and np.all(imposed > 0)) \
            or np.unique(imposed).size != imposed.size:
        raise InputError("inertial_number", imposed.tolist()[:8], "imposed inertial numbers: "
                         "at least one, each finite, > 0 and distinct", where=where)
    if "status" in ds.variables:
        status = ds["status"]
        values = status.values.ravel().tolist()
        if status.dims != ("inertial_number",) or any(v not in ("finished", "failed")
                                                      for v in values):
            raise InputError("status", values[:8], "'finished' or 'failed' per inertial "
                             "number", where=where)
