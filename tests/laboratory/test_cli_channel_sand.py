"""``camber channel --material sand``: the laboratory's erodible channel through the channel
model; glass beads keep the levee channel."""

import numpy as np
import pytest
import xarray as xr

from camber.channel.problem import ChannelProblem, channel_n2, inertial_number_of_slope
from camber.cli import main
from camber.flow_rules import DepthAveragedViscosity
from camber.flow_rules.viscosity import RheologyLateralViscosity
from camber.laboratory import build_problem, facts
from camber.materials import load_material
from camber.models.channel import MODEL, resolved_margins

pytestmark = pytest.mark.cli

#: the variables ``camber channel`` writes for the levee channel
CHANNEL_VARIABLES = ("width", "depth", "flat_width", "flat_depth", "mass_flux", "slope",
                     "second_normal_stress_difference", "height_exponent", "lateral_viscosity",
                     "depth_averaged_velocity", "surface_velocity", "surface_height",
                     "froude_number", "basal_friction")


def test_the_laboratory_command_writes_the_erodible_channel(tmp_path, monkeypatch, capsys):
    """The exact command: exit 0, the channel's variables plus the static layer, the flux of
    the solution ρ_s φ ∫ H ū dz equal to 218 g/s to 1e-6, H_s = h_stop(32°) = 4.5 mm, and the
    outcome against the laboratory's windows."""
    monkeypatch.chdir(tmp_path)
    argv = "channel --flux 218g/s --slope 32deg --material sand --out c.nc --plot c.png"
    assert main(argv.split()) == 0
    text = capsys.readouterr().out
    assert "erodible model: W = " in text and "ASSUMED" in text and "wrote c.nc" in text
    with xr.open_dataset(tmp_path / "c.nc", engine="h5netcdf") as ds:
        for name in CHANNEL_VARIABLES + ("static_layer", "erodible_layer", "flowing"):
            assert name in ds, name
        assert abs(float(ds["mass_flux"]) / 0.218 - 1) < 1e-6
        assert float(ds["slope"]) == pytest.approx(np.radians(32.0), rel=1e-15)
        assert float(ds["erodible_layer"]) == pytest.approx(facts.ERODIBLE_LAYER, rel=1e-4)
        inside = ds["flowing"].values == 1
        assert np.all(ds["static_layer"].values[inside] == float(ds["erodible_layer"]))
        assert ds.attrs["model"] == "erodible"
        sand = load_material("sand")
        i_theta = inertial_number_of_slope(sand, np.radians(32.0))
        assert float(ds["second_normal_stress_difference"]) == -0.125 - 0.23 * i_theta
        # the laboratory's windows (docs/laboratory_channel.md §4): three are met, W is not
        # (733 mm at the command's 200 nodes against 150-400 mm; the mesh error is ~4e-5)
        width, u_max = float(ds["width"]), float(ds["surface_velocity"].max())
        assert width == pytest.approx(0.73286, rel=1e-4) and not 0.15 <= width <= 0.40
        assert 0.05 <= u_max <= 0.30
        assert abs(float(ds["margin_height"]) - facts.ERODIBLE_LAYER) <= 0.7e-3
        assert float(ds["surface_height"].max()) - float(ds["margin_height"]) >= 0.5e-3
    assert (tmp_path / "c.png").stat().st_size > 1000


def test_the_channel_model_solves_what_the_laboratory_solves():
    """--margins erodible builds the laboratory's model-B problem (same channel, H_s, N2)."""
    run = MODEL.build({"material": "sand", "slope": "32 deg", "mass_flux": "75 g/s",
                       "nodes": 40})
    lab = build_problem(flux="75 g/s", nodes=40)
    assert run.margins == "erodible"
    assert run.erodible.erodible_layer == lab.erodible_layer
    assert run.problem == lab.channel
    assert run.erodible.n2_source == lab.n2_source


def test_glass_beads_keep_the_levee_channel(tmp_path):
    """auto is levee for glass beads: the same problem and the same Dataset as --margins levee
    (the stored regression outputs check the numbers themselves)."""
    base = ["channel", "--flux", "0.5g/s", "--slope", "25deg", "--nodes", "40"]
    a, b = tmp_path / "a.nc", tmp_path / "b.nc"
    assert main(base + ["--out", str(a)]) == 0
    assert main(base + ["--margins", "levee", "--out", str(b)]) == 0
    with xr.open_dataset(a, engine="h5netcdf") as da, xr.open_dataset(b, engine="h5netcdf") as db:
        assert "static_layer" not in da
        xr.testing.assert_identical(da, db)
    assert resolved_margins(None, "glass-beads") == "levee"
    assert resolved_margins("auto", "sand") == "erodible"
    assert resolved_margins("levee", "sand") == "levee"


def test_viscosity_is_gray_edwards_for_gamma_zero_and_the_mu_i_integral_otherwise():
    glass, sand = load_material("glass-beads"), load_material("sand")
    assert isinstance(glass.viscosity(), DepthAveragedViscosity)
    theta = np.radians(32.0)
    nu = sand.viscosity().lateral(theta)
    assert nu == RheologyLateralViscosity(sand.friction, sand.grain_diameter,
                                          sand.volume_fraction).lateral(theta)
    assert nu == pytest.approx(2.77e-3, abs=5e-6)  # docs/laboratory_channel.md §2


def test_material_n2_law_is_taken_at_the_inertial_number_of_the_slope():
    sand = load_material("sand")
    theta = np.radians(32.0)
    i_theta = inertial_number_of_slope(sand, theta)
    assert sand.friction.value(i_theta) == pytest.approx(np.tan(theta), rel=1e-12)
    assert channel_n2(sand, None, theta) == -0.125 - 0.23 * i_theta
    assert channel_n2(sand, -0.3, theta) == -0.3
    with pytest.raises(Exception, match="n2"):
        channel_n2(sand, None)  # N2(I) without a slope
    assert ChannelProblem(sand, theta, 0.075).second_normal_stress_difference == \
        channel_n2(sand, None, theta)


def test_bad_margins_and_curves_with_erodible_margins_are_refused(tmp_path):
    base = ["channel", "--flux", "75g/s", "--slope", "32deg", "--material", "sand",
            "--out", str(tmp_path / "c.nc")]
    assert main(base + ["--margins", "sideways"]) == 2
    assert main(base + ["--curves", str(tmp_path / "k.png")]) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_a_channel_sweep_case_on_sand_gives_the_erodible_scalars():
    """The channel sweep model reads the erodible channel's Dataset like the levee one's."""
    from camber.sweeps.models.channel import results

    run = MODEL.build({"material": "sand", "slope": "32 deg", "mass_flux": "31 g/s",
                       "nodes": 30})
    sol = MODEL.solve(run)
    ds = results(run, sol)
    assert float(ds["width"]) == sol.width
    assert float(ds["surface_deflection"]) == pytest.approx(
        sol.surface_height[0] - sol.margin_height, rel=1e-12)
    assert float(ds["newton_residual"]) <= 1e-10
