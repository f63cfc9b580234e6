"""The model contract: inputs -> Problem -> solve -> Solution -> Dataset, for every model; the
contract's result is exactly (==) that of the library calls it wraps."""

from importlib import resources

import numpy as np
import pytest
import xarray as xr

from camber.cli import main
from camber.errors import InputError
from camber.models import MODELS, Model, get_model
from camber.sweeps import get_model as get_sweep_model
from tests.refusals import refused

pytestmark = pytest.mark.analytic  # the contract equals the library calls exactly (==)


THIN = {"n2": -0.1, "alpha": 1.0, "slope": "32 deg", "surface_velocity": "0.12 m/s",
        "velocity_width": "40 mm", "half_width": "30 mm", "centreline_height": "8 mm",
        "n_s": 9, "n_z": 21}
CHANNEL = {"slope": "25 deg", "mass_flux": "0.5 g/s", "nodes": 40}
SECTION = {"geometry": {"shape": "rectangle", "width": "50 mm", "depth": "10 mm"},
           "flow": {"slope": "25 deg"},
           "rheology": {"law": "newtonian", "viscosity": "1 Pa s", "density": "1000 kg/m^3"},
           "grid": {"nz": 12, "ny": 6}, "solver": {"tolerance": 1e-10}}


def test_every_model_is_registered_and_a_sweep_model():
    assert sorted(MODELS) == ["channel", "section", "thin-layer"]
    for name in MODELS:
        model = get_model(name)
        assert isinstance(model, Model) and model.name == name
        sweep = get_sweep_model(name)
        assert sweep.config is model.inputs and sweep.check is (model.check or model.problem)
    with pytest.raises(InputError, match="model: got 'dem'"):
        get_model("dem")


def test_thin_layer_chain_is_the_library_call():
    from camber.thin_layer import Grid, PowerLaw, SecondaryFlow

    model = get_model("thin-layer")
    inputs = model.validate(THIN)
    run = model.problem(inputs)
    solution = model.solve(run)
    ds = solution.to_dataset()
    direct = SecondaryFlow(run.flow.surface_velocity, PowerLaw(1.0), n2=-0.1,
                           centreline_height=8e-3, slope=float(np.radians(32.0))
                           ).solve(Grid(n_s=9, n_z=21)).to_dataset()
    assert isinstance(ds, xr.Dataset)
    for name in ("H", "w", "psi"):
        np.testing.assert_array_equal(ds[name].values, direct[name].values)


def test_channel_chain_is_the_library_call():
    from camber.channel.problem import ChannelProblem
    from camber.channel.solution import solve_channel
    from camber.materials import material

    model = get_model("channel")
    run = model.build(CHANNEL)
    assert run.problem.second_normal_stress_difference == 0.0  # glass-beads' N2
    ds = model.solve(run).to_dataset()
    direct = solve_channel(ChannelProblem(material("glass-beads"), float(np.radians(25.0)),
                                          0.5e-3), nodes=40).to_dataset()
    assert float(ds["width"]) == float(direct["width"])
    np.testing.assert_array_equal(ds["depth_averaged_velocity"].values,
                                  direct["depth_averaged_velocity"].values)


def test_section_chain_is_the_library_call():
    from camber.section.config import SectionConfig
    from camber.section.solver import SolverOptions, solve_section

    model = get_model("section")
    run = model.build(SECTION)
    ds = model.solve(run).to_dataset()
    cfg = SectionConfig.model_validate(SECTION)
    direct = solve_section(cfg.problem(), 12, 6, SolverOptions(tolerance=1e-10, verbose=False))
    assert float(ds["flux"]) == direct.flux


def test_errors_name_the_field_or_the_callers_name():
    model = get_model("channel")
    with refused("mass_flux", "bare number"):
        model.build({**CHANNEL, "mass_flux": "75"})
    with refused("--flux"):
        model.build({**CHANNEL, "mass_flux": "-1 g/s"}, names={"flux": "--flux"})
    with refused("colour"):
        model.build({**CHANNEL, "colour": "red"})


def test_section_takes_a_material_for_its_granular_keys():
    """``rheology.material = "glass-beads"`` gives the law of the same numbers as keys."""
    from camber.section.config import SectionConfig

    keys = {"law": "granular_second_order", "density": "1500 kg/m^3",
            "mu_s": float(np.tan(np.radians(20.9))), "mu_2": float(np.tan(np.radians(32.76))),
            "i_0": 0.279, "grain_diameter": "5.3e-4 m", "grain_density": "2500 kg/m^3",
            "n2": -0.05}
    named = {"law": "granular_second_order", "material": "glass-beads", "n2": -0.05}
    a = SectionConfig.model_validate({**SECTION, "rheology": keys}).problem()
    b = SectionConfig.model_validate({**SECTION, "rheology": named}).problem()
    assert a.law == b.law
    assert b.density == 0.6 * 2500.0 and a.density == 1500.0
    with pytest.raises(InputError, match="rheology.mu_s.*no value with rheology.material"):
        SectionConfig.model_validate({**SECTION, "rheology": {**named, "mu_s": 0.4}}).problem()


def test_channel_command_takes_a_material_file(tmp_path, capsys):
    text = resources.files("camber.data").joinpath("materials/glass-beads.toml").read_text()
    path = tmp_path / "beads.toml"
    path.write_text(text.replace('name = "glass-beads"', 'name = "my-beads"'))
    args = ["channel", "--flux", "0.5g/s", "--slope", "25deg", "--nodes", "60"]
    assert main(args + ["--out", str(tmp_path / "a.nc")]) == 0
    assert main(args + ["--material", str(path), "--out", str(tmp_path / "b.nc")]) == 0
    with xr.open_dataset(tmp_path / "a.nc", engine="h5netcdf") as a, \
            xr.open_dataset(tmp_path / "b.nc", engine="h5netcdf") as b:
        assert float(a["width"]) == float(b["width"])
        assert b.attrs["material"] == "my-beads"
    capsys.readouterr()
    path.write_text(text.replace('value = "0.53 mm"', 'value = "0.53 kg"'))
    assert main(args + ["--material", str(path), "--out", str(tmp_path / "c.nc")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("camber: error: grains.diameter (beads.toml): got '0.53 kg'")


@pytest.mark.timeout(60)  # refused, not evaluated: pint would never return on 9**9**9
@pytest.mark.parametrize("text", ["9**9**9 deg", "1 deg**9**9", "2**2 m", "(1) m",
                                  "1e999999 m", "nan m", "inf m", "1 m " + "m " * 200,
                                  "__import__('os') m", "1 m; 2 m"])
def test_the_quantity_parser_is_strict(text):
    from camber.units import parse_quantity

    with refused("--slope"):
        parse_quantity(text, "--slope", "m")
