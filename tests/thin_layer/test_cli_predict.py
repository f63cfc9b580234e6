"""``camber predict``: the happy path, its outputs, and its bad-input cases (one stderr line,
exit status 2, no output file)."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from camber.cli import main

pytestmark = pytest.mark.cli

GOOD = """# source: synthetic profile for the tests (not measured)
z [mm],U [mm/s],sigma_U [mm/s]
{rows}
"""


def _rows(z_mm=None, U=None):
    z_mm = np.linspace(-60, 60, 25) if z_mm is None else z_mm
    U = 20 + 110 * np.exp(-(np.asarray(z_mm) / 35.0) ** 2) if U is None else U
    return "\n".join(f"{a},{b},0.3" for a, b in zip(z_mm, U, strict=True))


@pytest.fixture
def velocity_csv(tmp_path):
    path = tmp_path / "velocity.csv"
    path.write_text(GOOD.format(rows=_rows()))
    return path


def _run(args, capsys):
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


BASE = ["--n2", "-0.1", "--alpha", "1", "--slope", "32deg", "--n-s", "17", "--n-z", "41"]


def test_prediction_file_and_figure(velocity_csv, tmp_path, capsys):
    out, fig = tmp_path / "prediction.nc", tmp_path / "fig.png"
    code, stdout, stderr = _run(["predict", str(velocity_csv), *BASE, "--out", str(out),
                                 "--plot", str(fig), "--height", "8mm"], capsys)
    assert code == 0, stderr
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.attrs["height_exponent_lambda"] == pytest.approx(1 / 31, rel=1e-12)
        assert ds.attrs["H0_m"] == pytest.approx(8e-3)
        assert int(ds.attrs["synthetic"]) == 1
        np.testing.assert_allclose(ds["z_data"].values, np.linspace(-0.06, 0.06, 25))
        assert ds.sizes["eddy"] == 2
        assert ds.attrs["friction_mu"] == pytest.approx(1.1 * np.tan(np.radians(32)))
    assert "0.0322581" in stdout and "generalised cross-validation" in stdout
    assert "eddy 1:" in stdout and "eddy 2:" in stdout and "eddy 3:" not in stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig.png", "prediction.nc",
                                                          "velocity.csv"]


def test_refuses_to_overwrite_without_force(velocity_csv, tmp_path, capsys):
    out = tmp_path / "prediction.nc"
    out.write_bytes(b"old")
    args = ["predict", str(velocity_csv), *BASE, "--out", str(out), "--height", "8mm"]
    code, _, stderr = _run(args, capsys)
    assert code == 2 and "--force" in stderr and out.read_bytes() == b"old"
    code, _, stderr = _run([*args, "--force"], capsys)
    assert code == 0, stderr
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert "psi" in ds


def test_h_column_fixes_h0(tmp_path, capsys):
    z = np.linspace(-60, 60, 25)
    U = 20 + 110 * np.exp(-(z / 35.0) ** 2)
    H = 7.0 + 1.0 * np.exp(-(z / 35.0) ** 2)
    path = tmp_path / "v.csv"
    path.write_text("z [cm],U [m/s],H [mm]\n" + "\n".join(
        f"{a / 10},{b / 1000},{c}" for a, b, c in zip(z, U, H, strict=True)))
    out = tmp_path / "p.nc"
    code, _, stderr = _run(["predict", str(path), *BASE, "--out", str(out)], capsys)
    assert code == 0, stderr
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.attrs["H0_m"] == pytest.approx(8e-3, rel=1e-4)
        np.testing.assert_allclose(ds["U_data"].values, U / 1000, rtol=1e-12)


BAD = {
    "missing column": ("z [mm],V [mm/s]\n" + _rows(), "column U"),
    "unparseable unit": ("z [mm],U [furlongs per blorp]\n" + _rows(), "U [furlongs per blorp]"),
    "wrong dimension": ("z [mm],U [mm]\n" + _rows(), "dimension"),
    "non-monotonic z": ("z [mm],U [mm/s]\n" + _rows(z_mm=[-60, -30, -40, 0, 30, 60],
                                                     U=[20, 60, 50, 130, 60, 20]),
                        "strictly monotonic"),
    "NaN": ("z [mm],U [mm/s]\n" + _rows(U=[20, 60, float("nan"), 130, 60, 20],
                                        z_mm=[-60, -40, -20, 0, 30, 60]), "finite"),
    "U <= 0": ("z [mm],U [mm/s]\n" + _rows(U=[20, 60, 90, 130, -1, 20],
                                           z_mm=[-60, -40, -20, 0, 30, 60]), "U > 0"),
    "non-numeric": ("z [mm],U [mm/s]\n-60,20\n-40,abc\n0,130\n20,60\n40,30\n", "a number"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_file(case, tmp_path, capsys):
    text, expected = BAD[case]
    path = tmp_path / "bad.csv"
    path.write_text(text)
    out = tmp_path / "p.nc"
    code, stdout, stderr = _run(["predict", str(path), *BASE, "--out", str(out),
                                 "--plot", str(tmp_path / "f.png"), "--height", "8mm"], capsys)
    assert code == 2
    assert stderr.count("\n") == 1 and stderr.startswith("camber: error: "), stderr
    assert expected in stderr
    if case in ("U <= 0", "NaN", "non-numeric", "non-monotonic z"):
        assert "bad.csv, line " in stderr  # the file line of the offending row
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.csv"]


@pytest.mark.parametrize(("options", "expected"), [
    (["--n2", "3.0", "--alpha", "1"], "N2 < 2 + alpha = 3"),
    (["--n2", "2.5", "--alpha", "0.5"], "N2 < 2 + alpha = 2.5"),
    (["--n2", "1.5", "--alpha", "1"], "N2 < 1"),
    (["--n2", "-0.1", "--alpha", "-1"], "alpha > 0"),
    (["--n2", "-0.1", "--slope", "32"], "--slope"),
    (["--n2", "-0.1", "--slope", "95deg"], "between 0 and 90"),
    (["--n2", "-0.1", "--height", "8 s"], "--height"),
    (["--n2", "-0.1", "--profile", "exponential"], "bagnold"),
])
def test_bad_options(options, expected, velocity_csv, tmp_path, capsys):
    args = ["--slope", "32deg", "--height", "8mm"]
    for flag in ("--slope", "--height"):
        if flag in options:
            i = args.index(flag)
            del args[i:i + 2]
    out = tmp_path / "p.nc"
    code, _, stderr = _run(["predict", str(velocity_csv), *options, *args, "--out", str(out)],
                           capsys)
    assert code == 2 and stderr.count("\n") == 1 and expected in stderr, stderr
    assert not out.exists()


def test_height_must_be_given_exactly_once(velocity_csv, tmp_path, capsys):
    out = tmp_path / "p.nc"
    code, _, stderr = _run(["predict", str(velocity_csv), *BASE, "--out", str(out)], capsys)
    assert code == 2 and "--height" in stderr and not out.exists()
    path = tmp_path / "h.csv"
    path.write_text("z [mm],U [mm/s],H [mm]\n" + "\n".join(
        f"{z},{100 - abs(z)},8" for z in range(-50, 60, 10)))
    code, _, stderr = _run(["predict", str(path), *BASE, "--out", str(out), "--height", "8mm"],
                           capsys)
    assert code == 2 and "not both" in stderr and not out.exists()


def test_runs_are_selected(tmp_path, capsys):
    rows = [f"{run},{z},{(100 if run == 'A' else 140) - abs(z)}"
            for run in ("A", "B") for z in range(-50, 60, 10)]
    path = tmp_path / "runs.csv"
    path.write_text("run,z [mm],U [mm/s]\n" + "\n".join(rows))
    out = tmp_path / "p.nc"
    code, _, stderr = _run(["predict", str(path), *BASE, "--out", str(out), "--height", "8mm"],
                           capsys)
    assert code == 2 and "A, B" in stderr and not out.exists()
    code, _, stderr = _run(["predict", str(path), *BASE, "--out", str(out), "--height", "8mm",
                            "--run", "B"], capsys)
    assert code == 0, stderr
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds["U_data"].max() == pytest.approx(0.14)
        assert ds.attrs["input_run"] == "B"


def test_console_script_exit_status_and_single_line(tmp_path):
    """The installed ``camber`` script: bad input -> exit 2, one line on stderr, no file."""
    exe = shutil.which("camber", path=str(Path(sys.executable).parent))
    assert exe is not None
    path = tmp_path / "bad.csv"
    path.write_text("z [mm],U [mm/s]\n0,1\n1,2\n2,3\n1,4\n4,5\n")
    out = tmp_path / "p.nc"
    proc = subprocess.run([exe, "predict", str(path), "--n2", "-0.1", "--alpha", "1",
                           "--slope", "32deg", "--height", "8mm", "--out", str(out)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "strictly monotonic" in proc.stderr
    assert "line 5" in proc.stderr
    assert not out.exists()


def test_help_shows_the_file_format(capsys):
    code, stdout, _ = _run(["predict", "--help"], capsys)
    assert code == 0 and "z [mm],U [mm/s],H [mm]" in stdout and "[default: 1]" in stdout
