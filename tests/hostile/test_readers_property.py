"""Every reader and loader either loads its input or raises camber's InputError — nothing else.

Hypothesis feeds each text reader (the profile-data CSV, the surface-velocity CSV of predict,
the section TOML config, the sweep spec, the camber-material/1 file, the specs of
``camber dem shear`` and ``camber dem chute``) three kinds of input: arbitrary bytes, arbitrary
text, and valid files with one or more hostile edits (a line replaced, deleted or repeated; a
value swapped for one of a list of awkward values; random characters inserted). The ``camber
dem shear`` file that ``camber calibrate`` reads (NetCDF4) gets arbitrary bytes, the valid
file truncated, with bytes changed or inserted, and the valid Dataset with 1-3 edits (a
variable dropped, retyped, transposed or given a non-finite, negative or zero value, its units
or the file's format changed, runs removed, a status changed). The property: the call returns,
or raises :class:`camber.errors.InputError`; any other exception is a crash. The dem specs go
through the command itself, which is stopped where it would start LAMMPS.

``make test`` runs 500 examples per reader (``EXAMPLES``); the slow study runs 10^4.
"""

from __future__ import annotations

import contextlib
import io
import tempfile
from pathlib import Path
from unittest import mock

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from camber.errors import InputError
from tests.hostile import inputs as I  # noqa: N812

pytestmark = pytest.mark.property

EXAMPLES = 500
SLOW_EXAMPLES = 10_000

#: values a hostile user types: units missing or wrong, signs, non-finite, huge, types, syntax
AWKWARD = ['"-50 mm"', '"0 mm"', '"50"', "50", '"50 kg"', '"nan mm"', '"inf deg"', '"1e400 m"',
           '""', '" "', "true", "[]", "{}", '["1 mm"]', '"8"', "8.5", "-1", "0", "1e308",
           '"deg"', '"mm mm"', '"1 mm/s"', '"1 1/s"', '"(1+1) mm"', '"2**10 mm"', '"1 mm + 1 s"',
           '"\\u00e9"', "'x'", '"50 mm" # c', "= 3", "[[x]]", "nz", '"9.81 m/s^2"', '"25 deg"']
CSV_AWKWARD = ["", "nan", "inf", "-inf", "1e400", "-1", "0", "abc", "1,2", '"1"', "1e-400",
               " ", "\t", "[mm]", "z [mm]", "U [m]", "# slope: 32", "# source:", "#", ",,,"]

SETTINGS = dict(deadline=None, suppress_health_check=list(HealthCheck), database=None,
                derandomize=True)


def _edits(text: str, awkward: list[str], separators: str):
    """Valid ``text`` with 1-3 hostile edits."""
    lines = text.splitlines()

    @st.composite
    def edited(draw):
        out = list(lines)
        for _ in range(draw(st.integers(1, 3))):
            kind = draw(st.sampled_from(["value", "line", "delete", "repeat", "insert", "chars"]))
            k = draw(st.integers(0, max(0, len(out) - 1)))
            if not out:
                out = [draw(st.text(max_size=40))]
                continue
            if kind == "value":
                line = out[k]
                cut = max(line.rfind(c) for c in separators)
                if cut >= 0:
                    out[k] = line[:cut + 1] + draw(st.sampled_from(awkward))
            elif kind == "line":
                out[k] = draw(st.text(max_size=60))
            elif kind == "delete":
                del out[k]
            elif kind == "repeat":
                out.insert(k, out[k])
            elif kind == "insert":
                out.insert(k, draw(st.sampled_from(awkward)))
            else:
                line = out[k]
                i = draw(st.integers(0, len(line)))
                out[k] = line[:i] + draw(st.text(max_size=8)) + line[i:]
        return "\n".join(out) + "\n"

    return edited()


def _any_input(valid: str, awkward: list[str], separators: str):
    return st.one_of(st.binary(max_size=400),
                     st.text(max_size=400).map(lambda t: t.encode("utf-8", "surrogatepass")),
                     _edits(valid, awkward, separators).map(lambda t: t.encode("utf-8",
                                                                              "surrogatepass")))


class _File:
    """One scratch file per reader, rewritten for each example (fast, no fixtures)."""

    def __init__(self, name: str):
        self.path = Path(tempfile.mkdtemp(prefix="camber-hypothesis-")) / name

    def __call__(self, data: bytes) -> Path:
        self.path.write_bytes(data)
        return self.path


def _profiles(data: bytes):
    from camber.io.profiles import read_profiles_bytes

    read_profiles_bytes(data, "data.csv")


_VELOCITY = _File("v.csv")


def _velocity(data: bytes):
    try:
        from camber.io.profiles import read_velocity_csv
    except ImportError:
        from camber.cli.predict import read_velocity_csv
    read_velocity_csv(_VELOCITY(data))


_SECTION = _File("s.toml")


def _section(data: bytes):
    from camber.section.config import load_config

    load_config(_SECTION(data))


_SPEC = _File("spec.toml")


def _spec(data: bytes):
    from camber.sweeps.spec import load_spec

    load_spec(_SPEC(data))


_MATERIAL = _File("material.toml")
MATERIAL_TOML = (Path(__file__).resolve().parents[2] / "src" / "camber" / "data" / "materials"
                 / "glass-beads.toml").read_text(encoding="utf-8")


def _material(data: bytes):
    from camber.materials.file import read_material

    read_material(_MATERIAL(data))


_DEM_OUT = Path(tempfile.mkdtemp(prefix="camber-hypothesis-")) / "dem.nc"


class _WouldRun(Exception):
    """Raised instead of loading LAMMPS: the command accepted its input."""


def _stop_before_lammps():
    raise _WouldRun


def _dem_command(command: str, spec: _File):
    def read(data: bytes):
        from camber.cli import main

        with mock.patch("camber.dem.lammps_engine.load_lammps", _stop_before_lammps), \
                contextlib.redirect_stderr(io.StringIO()):
            try:
                code = main(["dem", command, str(spec(data)), "--out", str(_DEM_OUT), "--quiet"])
            except _WouldRun:
                return
        if code != 2:
            raise AssertionError(f"camber dem {command} exited {code}, not 2 or accepted")
        raise InputError("SPEC", "refused", "(exit 2, one line)")

    return read


_DEM_FILE = _File("dem.nc")


def _dem_file(example):
    """Read a camber dem shear file (bytes) or check an edited Dataset, as calibrate does."""
    from camber.calibration.material import calibration_points
    from camber.dem.dataset import read_shear_file

    kind, payload = example
    if kind == "bytes":
        path = _DEM_FILE(payload)
        calibration_points(read_shear_file(path), path)
    else:
        calibration_points(_edited_dataset(payload), "edited.nc")


_DEM_VALUES = [float("nan"), float("inf"), -float("inf"), 0.0, -1.0, 1e308, 5e-324, 3.0]
_DEM_UNITS = [None, "", "m", "Pa", "1", "P0", "s", 3]


def _edited_dataset(edits):
    ds = I.dem_dataset().copy(deep=True)
    for edit in edits:
        try:  # an edit xarray itself refuses (a shape that does not fit) is skipped
            ds = _apply(ds, *edit)
        except (ValueError, TypeError, KeyError, IndexError):
            continue
    return ds


def _apply(ds, kind, name, value):
    if name not in ds.variables:
        return ds
    if kind == "drop":
        return ds.drop_vars(name)
    if kind == "units":
        if value is None:
            ds[name].attrs.pop("units", None)
        else:
            ds[name].attrs["units"] = value
        return ds
    if kind == "format":
        ds.attrs["format"] = value
        return ds
    if kind == "type":
        converted = ds[name].astype(value)
        if name in ds.coords:
            return ds.assign_coords({name: converted})
        ds[name] = converted
        return ds
    if kind == "transpose":
        ds[name] = ds[name].transpose(*reversed(ds[name].dims))
        return ds
    if kind == "runs":
        return ds.isel(inertial_number=slice(0, value))
    if kind == "status":
        ds["status"] = ("inertial_number", [value] + list(ds["status"].values[1:]))
        return ds
    position, number = value  # "set": one element to one value
    values = np.array(ds[name].values, dtype=float)
    values.flat[position % max(1, values.size)] = number
    if name in ds.coords:
        return ds.assign_coords({name: (ds[name].dims, values, ds[name].attrs)})
    ds[name] = (ds[name].dims, values, ds[name].attrs)
    return ds


def _dem_file_examples():
    names = sorted(map(str, I.dem_dataset().variables))
    edit = st.one_of(
        st.tuples(st.just("drop"), st.sampled_from(names), st.none()),
        st.tuples(st.just("set"), st.sampled_from(names),
                  st.tuples(st.integers(0, 10**6), st.sampled_from(_DEM_VALUES))),
        st.tuples(st.just("units"), st.sampled_from(names), st.sampled_from(_DEM_UNITS)),
        st.tuples(st.just("format"), st.just("n2"),
                  st.sampled_from([None, "", "camber-dem-shear/2", "camber-profiles-1"])),
        st.tuples(st.just("type"), st.sampled_from(names), st.sampled_from([str, int, bool])),
        st.tuples(st.just("transpose"), st.sampled_from(names), st.none()),
        st.tuples(st.just("runs"), st.just("inertial_number"), st.integers(0, 4)),
        st.tuples(st.just("status"), st.just("status"),
                  st.sampled_from(["failed", "done", "", "finished"])))
    valid = I.dem_file()

    @st.composite
    def mutated(draw):
        data = bytearray(valid)
        kind = draw(st.sampled_from(["truncate", "change", "insert"]))
        if kind == "truncate":
            return bytes(data[:draw(st.integers(0, len(data) - 1))])
        for _ in range(draw(st.integers(1, 8))):
            k = draw(st.integers(0, len(data) - 1))
            if kind == "change":
                data[k] = draw(st.integers(0, 255))
            else:
                data[k:k] = draw(st.binary(min_size=1, max_size=16))
        return bytes(data)

    return st.one_of(st.tuples(st.just("bytes"), st.binary(max_size=400)),
                     st.tuples(st.just("bytes"), mutated()),
                     st.tuples(st.just("edits"), st.lists(edit, min_size=1, max_size=3)))


def _text(reader, valid: str, awkward: list[str], separators: str):
    """A text reader's entry: the reader, its inputs and the valid input they start from."""
    return reader, (lambda: _any_input(valid, awkward, separators)), valid.encode()


READERS = {
    "profiles-csv": _text(_profiles, I.FIT_CSV, CSV_AWKWARD, ",:"),
    "velocity-csv": _text(_velocity, I.VELOCITY_CSV, CSV_AWKWARD, ","),
    "section-config": _text(_section, I.SECTION_MU_I_TOML, AWKWARD, "="),
    "sweep-spec": _text(_spec, I.SWEEP_TOML, AWKWARD, "=,["),
    "material-file": _text(_material, MATERIAL_TOML, AWKWARD, "=,"),
    "dem-shear-spec": _text(_dem_command("shear", _File("shear.toml")), I.DEM_SHEAR_SPEC,
                            AWKWARD, "=,["),
    "dem-chute-spec": _text(_dem_command("chute", _File("chute.toml")), I.DEM_CHUTE_SPEC,
                            AWKWARD, "=,"),
    "dem-shear-file": (_dem_file, _dem_file_examples, ("bytes", None)),
}


def _check(reader, data, counts: dict[str, int]) -> None:
    counts["examples"] += 1
    try:
        reader(data)
    except InputError:
        counts["refused"] += 1
        return
    counts["accepted"] += 1


def _study(name: str, examples: int) -> dict[str, int]:
    """Run the property on ``examples`` inputs; the counts (printed: run with -s to see them).
    A crash fails the test (Hypothesis shrinks it and shows the input)."""
    reader, inputs, _ = READERS[name]
    counts = {"examples": 0, "accepted": 0, "refused": 0}

    @settings(max_examples=examples, **SETTINGS)
    @given(data=inputs())
    def run(data):
        _check(reader, data, counts)

    run()
    print(f"\n{name}: {counts['examples']} examples run, {counts['accepted']} accepted, "
          f"{counts['refused']} refused with InputError, 0 crashes")
    return counts


#: h5py leaves a half-opened file to the garbage collector after a corrupt file (harmless)
_H5_CLOSE = pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")


@_H5_CLOSE
@pytest.mark.parametrize("name", sorted(READERS))
def test_reader_raises_only_input_errors(name):
    assert _study(name, EXAMPLES)["examples"] >= EXAMPLES


@_H5_CLOSE
@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(READERS))
def test_reader_raises_only_input_errors_slow_study(name):
    assert _study(name, SLOW_EXAMPLES)["examples"] >= SLOW_EXAMPLES


@pytest.mark.parametrize("name", sorted(READERS))
def test_the_valid_input_loads(name):
    """The edits start from an input the reader accepts (else the property is vacuous)."""
    reader, _, valid = READERS[name]
    if name == "dem-shear-file":
        valid = ("bytes", I.dem_file())
    reader(valid)
