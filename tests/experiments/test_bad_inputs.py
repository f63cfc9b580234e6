"""Malformed profile files: each is rejected with its own error, one line, exit 2, no output.

The corpus is tests/data/bad/ (one file per case); EXPECTED names the field each must report.
A Hypothesis test then checks that random bytes and random CSVs never make the reader raise
anything but the documented :class:`camber.errors.InputError`.
"""

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from camber.cli import main
from camber.errors import InputError
from camber.io.profiles import parse_profiles_csv, read_profiles, read_profiles_bytes
from tests.refusals import refused

pytestmark = [pytest.mark.cli, pytest.mark.property]

BAD = Path(__file__).resolve().parents[1] / "data" / "bad"

#: file -> (field reported, a fragment of the message)
EXPECTED = {
    "missing_column.csv": ("header", "missing: U"),
    "unknown_column.csv": ("header", "one of run, flow_rate"),
    "unparseable_unit.csv": ("H [unit]", "units library parses"),
    "wrong_dimension_speed_in_mm.csv": ("U [unit]", "[length] / [time]"),
    "nan_value.csv": ("H [mm]", "finite"),
    "inf_value.csv": ("U [mm/s]", "finite"),
    "duplicate_run_z.csv": ("(run, z)", "each (run, z) once"),
    "negative_H.csv": ("H", "H > 0"),
    "negative_U.csv": ("U", "U >= 0"),
    "too_few_points_in_run.csv": ("run", ">= 3 points per run"),
    "non_numeric_cell.csv": ("z [mm]", "a number"),
    "missing_source.csv": ("# source", "required"),
    "empty_source.csv": ("# source", "required"),
    "no_header.csv": ("header", "header line"),
    "empty.csv": ("header", "header line"),
    "column_without_unit.csv": ("z [unit]", "unit in square brackets"),
    "ragged_row.csv": ("row", "7 cells"),
    "metadata_wrong_dimension.csv": ("# slope", "dimension"),
    "slope_out_of_range.csv": ("# slope", "0 < slope < 90 deg"),
    "duplicate_column.csv": ("header", "each column once"),
    "inconsistent_flow_rate.csv": ("flow_rate", "one flow rate per run"),
    "metadata_without_colon.csv": ("metadata", "'# key: value'"),
    "zero_sigma.csv": ("sigma_H", "> 0"),
    "duplicate_metadata_key.csv": ("# slope", "each metadata key once"),
    "run_label_with_unit.csv": ("run [unit]", "no unit"),
    "empty_run_label.csv": ("run", "non-empty"),
    "not_utf8.csv": ("file", "UTF-8"),
    "corrupt_netcdf.nc": ("file", "NetCDF"),
}


def test_corpus_is_complete():
    files = sorted(p.name for p in BAD.iterdir())
    assert len(files) >= 15
    assert files == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_reader_rejects(name):
    field, fragment = EXPECTED[name]
    with refused(field) as info:
        read_profiles(BAD / name)
    assert fragment in str(info.value)
    assert name in str(info.value)  # the error says which file


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_fit_command_rejects_with_one_line_exit_2_and_writes_nothing(name, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["fit", str(BAD / name), "--out", str(out), "--bootstrap", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("camber: error: ")
    assert "Traceback" not in err
    assert not out.exists()


def test_missing_file_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="readable file"):
        read_profiles(tmp_path / "nope.csv")


_HEADER = "run,flow_rate [g/s],z [mm],H [mm],U [mm/s]"


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.binary(max_size=600))
def test_random_bytes_raise_only_input_error(data):
    try:
        read_profiles_bytes(data)
    except InputError:
        pass


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.binary(max_size=400))
def test_random_bytes_after_a_netcdf_signature_raise_only_input_error(data):
    try:
        read_profiles_bytes(b"\x89HDF\r\n\x1a\n" + data)
    except InputError:
        pass


_cell = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-5, 300).map(str),
    st.sampled_from(["", "a", "Q31", "nan", "-inf", "1e400", "0x10", " 7 ", "1,2", '"', "1e-400"]),
    st.text(max_size=6),
)
_header_cell = st.one_of(
    st.sampled_from(["run", "flow_rate [g/s]", "z [mm]", "H [mm]", "U [mm/s]", "U [mm]",
                     "sigma_H [mm]", "sigma_U [m/s]", "H [degC]", "z [1/0]", "H [", "[mm]",
                     "H [mm][mm]", "z [m**m]", "U [mm/s/s]", "H [%]", "flow_rate [kg/s]"]),
    st.text(max_size=12),
)
_meta = st.lists(st.one_of(
    st.sampled_from(["# source: fuzz", "# slope: 32 deg", "# slope: 32", "# slope: pi rad",
                     "# H_stop: 4.5 mm", "# H_stop: -1 mm", "# grain_diameter: [1, 2] mm",
                     "# sigma_U: 0.3 mm/s", "#", "## comment", "# source:", "# slope: 1e999 deg"]),
    st.text(max_size=20).map(lambda t: "# " + t),
), max_size=5)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_meta, st.one_of(st.just(_HEADER.split(",")), st.lists(_header_cell, min_size=1,
                                                             max_size=8)),
       st.lists(st.lists(_cell, min_size=0, max_size=8), max_size=8))
def test_random_csvs_raise_only_input_error(meta, header, rows):
    text = "\n".join(meta + [",".join(header)] + [",".join(r) for r in rows])
    try:
        parse_profiles_csv(text)
    except InputError:
        pass


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(st.sampled_from(["a", "b", "c"]),
                          st.floats(-1e3, 1e3), st.floats(-1, 20), st.floats(-1, 200)),
                min_size=1, max_size=12))
def test_random_valid_looking_csvs_raise_only_input_error(points):
    rows = [f"{r},50,{z!r},{h!r},{u!r}" for r, z, h, u in points]
    text = "# source: fuzz\n" + _HEADER + "\n" + "\n".join(rows)
    try:
        ds = parse_profiles_csv(text)
    except InputError:
        return
    assert (ds["H"].values > 0).all() and (ds["U"].values >= 0).all()
