"""N2 the model cannot use is bad input (exit 2, one line naming the field as written) for
every command that takes N2, before any work and before any file is written."""

import re

import pytest

from camber.cli import main
from tests.section_secondary.test_cli_secondary import CONFIG

# the sweeps start a local Dask cluster: one group, as the other sweep tests
pytestmark = [pytest.mark.cli, pytest.mark.xdist_group("sweeps-dask-cluster")]


# the granular second-order config of the --secondary tests, with the N2 under test
SECTION = CONFIG.replace("n2 = -0.02", "n2 = {n2}")
assert "{n2}" in SECTION

THIN = """model = "thin-layer"
[base]
n2 = {n2}
alpha = 1.0
slope = "32 deg"
surface_velocity = "0.12 m/s"
velocity_width = "40 mm"
half_width = "30 mm"
centreline_height = "8 mm"
n_s = 9
n_z = 21
[sweep]
slope = ["30 deg", "32 deg"]
"""

CHANNEL = """model = "channel"
[base]
mass_flux = "0.5 g/s"
n2 = {n2}
nodes = 40
[sweep]
slope = ["25 deg", "26 deg"]
"""

SECTION_SWEEP = ('model = "section"\n' + re.sub(r"^\[", "[base.", SECTION, flags=re.MULTILINE)
                 + '[sweep]\n"flow.slope" = ["24 deg", "25 deg"]\n')

CSV = "# source: synthetic (tests)\nz [mm],U [mm/s],H [mm]\n" + "\n".join(
    f"{z},{100 - z * z / 40:.3f},8" for z in range(-30, 31, 5)) + "\n"


def _one_line(capsys, field):
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"camber: error: {field}"), err
    return err


@pytest.mark.parametrize("n2", ["1.5", "1.0", "0.9", "-0.75"])
def test_section(tmp_path, capsys, n2):
    """1.5 and 1.0: N2 < 1 (every model); 0.9 and -0.75: the section's pressure fixed point
    (|N2| < 0.7244 for a constant N2; tests/models/test_section_n2_limit.py)."""
    config = tmp_path / "s.toml"
    config.write_text(SECTION.format(n2=n2))
    assert main(["section", str(config), "--out", str(tmp_path / "s.nc"), "--quiet"]) == 2
    err = _one_line(capsys, "rheology.n2")
    assert "N2" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


@pytest.mark.parametrize("n2", ["1.5", "0.2"])
def test_channel(tmp_path, capsys, n2):
    assert main(["channel", "--flux", "0.5g/s", "--slope", "25deg", "--n2", n2, "--out",
                 str(tmp_path / "c.nc")]) == 2
    _one_line(capsys, "--n2")
    assert not any(tmp_path.iterdir())


def test_predict(tmp_path, capsys):
    csv = tmp_path / "u.csv"
    csv.write_text(CSV)
    assert main(["predict", str(csv), "--n2", "1.5", "--slope", "32deg", "--out",
                 str(tmp_path / "p.nc")]) == 2
    _one_line(capsys, "--n2")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["u.csv"]


def test_fit(tmp_path, capsys):
    from importlib import resources

    data = resources.files("camber.data").joinpath("demo_profiles.csv")
    assert main(["fit", str(data), "--out", str(tmp_path / "fit"), "--n2-range",
                 "-0.2,1.5"]) == 2
    _one_line(capsys, "--n2-range")
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize(("spec", "field"), [
    (THIN.format(n2="1.5"), "base.n2"),
    (CHANNEL.format(n2="0.2"), "base.n2"),
    (CHANNEL.format(n2="1.5"), "base.n2"),
    (SECTION_SWEEP.format(n2="1.5"), "base.rheology.n2"),
])
def test_sweep(tmp_path, capsys, spec, field):
    path = tmp_path / "spec.toml"
    path.write_text(spec)
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    _one_line(capsys, field)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["spec.toml"]
