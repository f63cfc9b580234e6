"""Laboratory profile data: the CSV and NetCDF formats, their validation, readers and writers.

A profile data set holds, for each run (one mass flow rate), the cross-slope surface height H(z)
and surface velocity U(z) measured at points z (paper Sect. 3, Figs. 4-5). The format is
documented in ``docs/data_format.md``; in short::

    # source: where the numbers come from (required, free text)
    # slope: 32 deg
    # grain_diameter: 0.45 mm
    # H_stop: 4.5 mm
    # material: angular sand
    run,flow_rate [g/s],z [mm],H [mm],U [mm/s],sigma_H [mm],sigma_U [mm/s]
    Q31,31,-40.0,6.10,12.3,0.1,0.3
    ...

Column units are anything the units library (pint) parses and are converted to SI on reading;
the returned :class:`xarray.Dataset` is SI throughout (``m``, ``m s-1``, ``kg s-1``, ``rad``).
Every rejected input raises :class:`camber.errors.InputError` naming the field, the row, the
value and what is allowed -- and nothing else escapes the readers.

The writers are exact inverses of the readers: values are written in SI with ``repr`` (shortest
round-tripping decimal), so CSV -> Dataset -> NetCDF -> Dataset -> CSV loses nothing.
"""

from __future__ import annotations

import csv
import io
import math
import os
import re
from pathlib import Path

import numpy as np
import xarray as xr

from camber.errors import InputError
from camber.experiments.schema import (
    COLUMNS,
    FORMAT_NAME,
    METADATA,
    METADATA_RANGES,
    MetadataField,
    profiles_from_arrays,
    run_labels,
    runs_of,
    validate_profiles,
)
from camber.io.atomic import write_file_atomic
from camber.io.netcdf import check_writable, write_dataset
from camber.units import magnitude_in, parse_unit, quantity_of, registry, to_si

__all__ = [
    "COLUMNS", "METADATA", "FORMAT_NAME",
    "parse_profiles_csv", "read_profiles", "read_profiles_bytes",
    "write_profiles_csv", "write_profiles_netcdf", "validate_profiles",
    "profiles_from_arrays", "runs_of", "run_labels", "read_velocity_csv",
]

HEADER_CELL = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[([^\[\]]*)\])?\s*$")
META_LINE = re.compile(r"^#\s*([A-Za-z_][A-Za-z0-9_]*)\s*:(.*)$")
_MAX_LINES = 1_000_000


def _parse_quantity(key: str, text: str, spec: MetadataField, where: str) -> float:
    ureg = registry()
    text = text.strip()
    try:
        q = quantity_of(text)  # camber's one strict quantity parser
    except ValueError:
        raise InputError(f"# {key}", text, f"a quantity with a unit, e.g. '{_example(key)}'",
                         where) from None
    if not isinstance(q, ureg.Quantity) or not np.isscalar(q.magnitude):
        raise InputError(f"# {key}", text, f"a single quantity, e.g. '{_example(key)}'", where)
    if spec.dimension != "[]" and q.dimensionless:
        raise InputError(f"# {key}", text, f"a quantity with a unit, e.g. '{_example(key)}'",
                         where)
    if spec.dimension == "[]":
        if str(q.units) == "dimensionless":
            raise InputError(f"# {key}", text, "an angle with its unit, e.g. '32 deg'", where)
        ok = q.dimensionless
    else:
        ok = q.dimensionality == ureg.get_dimensionality(spec.dimension)
    if not ok:
        raise InputError(f"# {key}", text, f"a quantity of dimension {spec.dimension}", where)
    try:
        value = magnitude_in(q, spec.si_unit)
    except Exception:  # noqa: BLE001
        raise InputError(f"# {key}", text, f"convertible to {spec.si_unit}", where) from None
    if not math.isfinite(value):
        raise InputError(f"# {key}", text, "a finite value", where)
    return value


def _example(key: str) -> str:
    return {"slope": "32 deg", "grain_diameter": "0.45 mm", "H_stop": "4.5 mm",
            "sigma_H": "0.1 mm", "sigma_U": "0.3 mm/s"}.get(key, "1 mm")


def parse_profiles_csv(text: str, where: str = "<string>") -> xr.Dataset:
    """Parse the CSV profile format from a string into a validated SI Dataset.

    Parameters
    ----------
    text
        The file's content.
    where
        A name used in error messages (usually the file name).

    Returns
    -------
    xarray.Dataset
        Variables ``run``, ``flow_rate`` [kg s-1], ``z`` [m], ``H`` [m], ``U`` [m s-1] and, when
        given, ``sigma_H`` [m], ``sigma_U`` [m s-1], all along dimension ``point``.

    Raises
    ------
    camber.errors.InputError
        For any malformed input (see ``docs/data_format.md``).

    Examples
    --------
    >>> text = '''# source: three made-up points for this example
    ... # slope: 32 deg
    ... run,flow_rate [g/s],z [mm],H [mm],U [mm/s]
    ... a,50,0,8.0,100
    ... a,50,10,7.5,80
    ... a,50,20,6.0,30
    ... '''
    >>> ds = parse_profiles_csv(text)
    >>> float(ds.H[0]), float(ds.U[1]), round(float(ds.attrs["slope_rad"]), 6)
    (0.008, 0.08, 0.558505)
    """
    if "\x00" in text:
        raise InputError("file", "contains NUL bytes", "a UTF-8 text CSV file", where)
    lines = text.splitlines()
    if len(lines) > _MAX_LINES:
        raise InputError("file", f"{len(lines)} lines", f"at most {_MAX_LINES} lines", where)
    attrs: dict = {}
    raw_meta: dict[str, str] = {}
    index = 0
    for index, line in enumerate(lines):  # noqa: B007
        stripped = line.strip()
        if not stripped:
            continue
        if not stripped.startswith("#"):
            break
        m = META_LINE.match(stripped)
        if m is None:
            if stripped.startswith("##") or stripped == "#":
                continue  # a plain comment line
            raise InputError("metadata", stripped, "'# key: value' lines before the header",
                             f"{where}: line {index + 1}")
        key, value = m.group(1), m.group(2).strip()
        if key in raw_meta:
            raise InputError(f"# {key}", value, "each metadata key once",
                             f"{where}: line {index + 1}")
        raw_meta[key] = value
        loc = f"{where}: line {index + 1}"
        spec = METADATA.get(key)
        if spec is None:
            attrs[key] = value
        elif spec.dimension is None:
            attrs[spec.attr] = value
        else:
            attrs[spec.attr] = _parse_quantity(key, value, spec, loc)
            field, ok, allowed = METADATA_RANGES.get(spec.attr, (None, None, None))
            if ok is not None and not ok(attrs[spec.attr]):
                raise InputError(field, value.strip(), allowed, loc)
    else:
        index = len(lines)
    if index >= len(lines):
        raise InputError("header", "missing", "a header line of 'name [unit]' columns after "
                         "the metadata", where)
    header_line = index
    body = "\n".join(lines[header_line:])
    try:
        rows = list(csv.reader(io.StringIO(body), strict=True))
    except csv.Error as exc:
        raise InputError("file", str(exc), "well-formed CSV", where) from None
    header, data = rows[0], rows[1:]
    columns: dict[str, tuple[int, object]] = {}
    for j, cell in enumerate(header):
        loc = f"{where}: line {header_line + 1}, column {j + 1}"
        m = HEADER_CELL.match(cell)
        if m is None:
            raise InputError("header", cell, "'name [unit]' (e.g. 'z [mm]') or 'run'", loc)
        name, unit_text = m.group(1), m.group(2)
        spec = COLUMNS.get(name)
        if spec is None:
            raise InputError("header", name, f"one of {', '.join(COLUMNS)}", loc)
        if name in columns:
            raise InputError("header", name, "each column once", loc)
        if spec.dimension is None:
            if unit_text is not None and unit_text.strip():
                raise InputError(f"{name} [unit]", unit_text, "no unit for the run label", loc)
            columns[name] = (j, None)
        else:
            if unit_text is None:
                raise InputError(f"{name} [unit]", cell, f"a unit in square brackets, e.g. "
                                 f"'{name} [{_unit_example(name)}]'", loc)
            columns[name] = (j, parse_unit(unit_text, f"{name} [unit]", spec.dimension, loc))
    missing = [c.name for c in COLUMNS.values() if c.required and c.name not in columns]
    if missing:
        raise InputError("header", ",".join(header), f"all required columns; missing: "
                         f"{', '.join(missing)}", f"{where}: line {header_line + 1}")
    values: dict[str, list] = {name: [] for name in columns}
    line_of_row: list[int] = []
    for i, row in enumerate(data):
        lineno = header_line + 2 + i
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != len(header):
            raise InputError("row", f"{len(row)} cells", f"{len(header)} cells as in the header",
                             f"{where}: line {lineno}")
        line_of_row.append(lineno)
        for name, (j, _unit) in columns.items():
            cell = row[j].strip()
            if name == "run":
                if not cell:
                    raise InputError("run", cell, "a non-empty run label",
                                     f"{where}: line {lineno}")
                values[name].append(cell)
                continue
            try:
                number = float(cell)
            except ValueError:
                raise InputError(_label(name, header[j]), cell, "a number",
                                 f"{where}: line {lineno}") from None
            if not math.isfinite(number):
                raise InputError(_label(name, header[j]), cell, "a finite number (no NaN/inf)",
                                 f"{where}: line {lineno}")
            values[name].append(number)
    if not line_of_row:
        raise InputError("data", "no rows", "at least one run of >= 3 points", where)
    arrays = {}
    for name, (_j, unit) in columns.items():
        if name == "run":
            arrays[name] = np.array(values[name], dtype=object)
        else:
            arrays[name] = to_si(np.array(values[name], dtype=float), unit,
                                  COLUMNS[name].si_unit, _label(name, header[columns[name][0]]),
                                  where)
    ds = profiles_from_arrays(arrays, attrs)
    validate_profiles(ds, where=where, line_of_point=np.array(line_of_row))
    return ds


def _unit_example(name: str) -> str:
    return {"flow_rate": "g/s", "U": "mm/s", "sigma_U": "mm/s"}.get(name, "mm")


def _label(name: str, header_cell: str) -> str:
    return header_cell.strip() or name


def read_profiles_bytes(data: bytes, name: str = "<bytes>") -> xr.Dataset:
    """Read a profile data set from raw bytes: NetCDF (HDF5 signature) or UTF-8 CSV."""
    if data.startswith(b"\x89HDF\r\n\x1a\n") or data.startswith(b"CDF"):
        return _read_netcdf_bytes(data, name)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError("file", f"byte {exc.start} not UTF-8", "a UTF-8 text CSV file or a "
                         "NetCDF file", name) from None
    return parse_profiles_csv(text, where=name)


def read_profiles(path: str | os.PathLike) -> xr.Dataset:
    """Read a profile data set (CSV or NetCDF, told apart by content) into an SI Dataset.

    Raises :class:`camber.errors.InputError` for a missing/unreadable file or malformed content.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputError("data file", str(path), f"a readable file ({exc.strerror})") from None
    return read_profiles_bytes(data, name=path.name)


def _read_netcdf_bytes(data: bytes, name: str) -> xr.Dataset:
    try:
        with xr.open_dataset(io.BytesIO(data), engine="h5netcdf") as opened:
            ds = opened.load()
    except Exception as exc:  # noqa: BLE001 - h5py raises many types on corrupt files
        raise InputError("file", f"unreadable NetCDF ({type(exc).__name__})",
                         "a NetCDF4 file written by camber or with the same variables", name
                         ) from None
    for var in ds.data_vars:
        spec = COLUMNS.get(str(var))
        if spec is None:
            raise InputError("variable", str(var), f"one of {', '.join(COLUMNS)}", name)
        if spec.cf_unit is not None:
            units = ds[var].attrs.get("units")
            if not isinstance(units, str):
                raise InputError(f"{var}.units", units, f"a unit of dimension {spec.dimension}",
                                 name)
            unit = parse_unit(units, f"{var}.units", spec.dimension, name)
            values = np.asarray(ds[var].values, dtype=float) if ds[var].dtype.kind in "fiu" \
                else None
            if values is None:
                raise InputError(str(var), str(ds[var].dtype), "numbers", name)
            si = to_si(values, unit, spec.si_unit, f"{var}.units", name)
            ds[var] = (ds[var].dims, si, {**ds[var].attrs, "units": spec.cf_unit})
        else:
            ds[var] = (ds[var].dims, np.array([str(v) if isinstance(v, str) else v
                                               for v in ds[var].values], dtype=object),
                       ds[var].attrs)
    for key in list(ds.attrs):
        value = ds.attrs[key]
        if isinstance(value, np.generic):
            ds.attrs[key] = value.item()
    validate_profiles(ds, where=name)
    return ds


def write_profiles_csv(ds: xr.Dataset, path: str | os.PathLike, force: bool = False,
                       units: dict[str, str] | None = None, digits: int | None = None) -> Path:
    """Write a profile Dataset as CSV (by default in SI, exact: ``read_profiles`` gives it back).

    Parameters
    ----------
    units
        Optional display units for columns and metadata, e.g. ``{"z": "mm", "U": "mm/s",
        "flow_rate": "g/s", "slope": "deg"}`` (converted with the units library). With display
        units or ``digits`` the round trip is exact only to the printed digits.
    digits
        Decimal places to print (default: the shortest repr that round-trips).

    The file is written to a temporary name in the same folder and renamed, so a failure never
    leaves a partial file; an existing file is refused unless ``force``.
    """
    validate_profiles(ds)
    path = check_writable(path, overwrite=force)
    units = units or {}
    ureg = registry()

    def shown(values, si_unit, name):
        if name not in units:
            return np.asarray(values, dtype=float), si_unit
        target = units[name]
        return np.asarray(ureg.Quantity(np.asarray(values, dtype=float), si_unit).to(target)
                          .magnitude, dtype=float), target

    def fmt(v: float) -> str:
        return repr(float(v)) if digits is None else f"{float(v):.{digits}f}"

    lines = []
    for spec in METADATA.values():
        if spec.attr in ds.attrs:
            v = ds.attrs[spec.attr]
            if spec.dimension is None:
                lines.append(f"# {spec.key}: {v}")
            else:
                value, unit = shown([v], spec.si_unit, spec.key)
                text = repr(float(value[0])) if spec.key not in units else f"{value[0]:.10g}"
                lines.append(f"# {spec.key}: {text} {unit}")
    known = {m.attr for m in METADATA.values()} | {"format", "Conventions"}
    for key, v in ds.attrs.items():
        if key not in known:
            lines.append(f"# {key}: {v}")
    for line in lines:
        if "\n" in line or "\r" in line:
            raise InputError("metadata", line, "single-line values")
    names = [n for n in COLUMNS if n in ds]
    header, cols = [], []
    for n in names:
        spec = COLUMNS[n]
        if spec.si_unit is None:
            header.append(n)
            cols.append([str(r) for r in ds[n].values])
        else:
            values, unit = shown(ds[n].values, spec.si_unit, n)
            header.append(f"{n} [{unit}]")
            cols.append([fmt(v) for v in values])
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(zip(*cols, strict=True))
    text = "\n".join(lines) + "\n" + buf.getvalue()
    write_file_atomic(path, text)
    return path


def write_profiles_netcdf(ds: xr.Dataset, path: str | os.PathLike, force: bool = False) -> Path:
    """Write a profile Dataset as NetCDF4 (h5netcdf), atomically; exact round trip.

    Uses :func:`camber.io.netcdf.write_dataset` (temporary name, then rename; an existing file
    is refused unless ``force``).
    """
    validate_profiles(ds)
    out = ds.copy()
    out["run"] = ("point", run_labels(ds),
                  ds["run"].attrs)
    return write_dataset(out, path, overwrite=force)


_VELOCITY_COLUMNS = {"z": ("[length]", "m"), "U": ("[length] / [time]", "m/s"),
                     "H": ("[length]", "m")}


def read_velocity_csv(path: Path, run: str | None = None) -> dict:
    """Read z, U (and H) from a CSV with 'name [unit]' headers (the input of ``camber
    predict``; the header and metadata syntax of the profile format); SI arrays plus metadata.

    Returns ``{"z", "U", "H" (or None), "metadata"}``. Every problem is an
    :class:`~camber.errors.InputError` naming the column, the line and what is allowed.
    """
    where_file = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("VELOCITY", where_file, "an existing CSV file") from None
    except (UnicodeDecodeError, IsADirectoryError, PermissionError) as exc:
        raise InputError("VELOCITY", where_file, f"a readable UTF-8 CSV file ({exc})") from None
    metadata: dict[str, str] = {}
    rows: list[tuple[int, list[str]]] = []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            match = META_LINE.match(stripped)
            if match:
                metadata[match.group(1)] = match.group(2).strip()
            continue
        rows.append((number, next(csv.reader(io.StringIO(line)))))
    if not rows:
        raise InputError("header", where_file, "a header line 'z [unit],U [unit]' and data rows")
    header_line, header = rows[0]
    columns: dict[str, tuple[int, str | None]] = {}
    for k, cell in enumerate(header):
        match = HEADER_CELL.match(cell)
        if not match:
            raise InputError("header", cell, "cells 'name [unit]', e.g. 'z [mm]'",
                             f"{where_file}, line {header_line}")
        if match.group(1) in columns:  # two columns of one name: which one would be meant?
            first = header[columns[match.group(1)][0]].strip()
            raise InputError("header", cell.strip(), f"each column once ('{match.group(1)}' is "
                             f"also column {columns[match.group(1)][0] + 1}, '{first}')",
                             f"{where_file}, line {header_line}")
        columns[match.group(1)] = (k, match.group(2))
    for name in ("z", "U"):
        if name not in columns:
            raise InputError(f"column {name}", "missing", f"a column '{name} [unit]' "
                             f"(found: {', '.join(columns) or 'none'})",
                             f"{where_file}, line {header_line}")
    data = rows[1:]
    if not data:
        raise InputError("data", "no rows", "data rows after the header",
                         f"{where_file}, line {header_line}")
    if "run" in columns:
        k = columns["run"][0]
        runs = sorted({r[k].strip() for _, r in data if len(r) > k})
        if run is None and len(runs) > 1:
            raise InputError("--run", None, f"one of the runs in the file: {', '.join(runs)}")
        if run is not None:
            if run not in runs:
                raise InputError("--run", run, f"one of {', '.join(runs)}")
            data = [(n, r) for n, r in data if len(r) > k and r[k].strip() == run]
    elif run is not None:
        raise InputError("--run", run, "a file with a 'run' column")
    out: dict = {"metadata": metadata, "H": None, "written": {}}
    for name, (dimension, si_unit) in _VELOCITY_COLUMNS.items():
        if name not in columns:
            continue
        k, unit_text = columns[name]
        field = f"{name} [{unit_text}]" if unit_text is not None else name
        unit = parse_unit(unit_text or "", field, dimension, f"{where_file}, line {header_line}")
        values = np.empty(len(data))
        for j, (number, row) in enumerate(data):
            cell = row[k].strip() if len(row) > k else ""
            try:
                values[j] = float(cell)
            except ValueError:
                raise InputError(field, cell, "a number", f"{where_file}, line {number}") from None
            if not np.isfinite(values[j]):
                raise InputError(field, cell, "a finite number (no NaN or inf)",
                                 f"{where_file}, line {number}")
        out[name] = to_si(values, unit, si_unit, field, where_file)
        out["written"][name] = (field, [row[k].strip() for _, row in data])
    out["lines"] = [number for number, _ in data]
    return out
