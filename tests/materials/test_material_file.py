"""The camber-material/1 reader: the shipped glass-beads file reproduces the material camber had
before, float for float; every check refuses with the file and the field as written."""

import copy
import tomllib
from importlib import resources

import numpy as np
import pytest

from camber.errors import InputError
from camber.flow_rules import FlowRule
from camber.materials import (
    list_materials,
    load_material,
    material,
    material_from_mapping,
    read_material,
)
from camber.rheology import LinearInI, MuI, Saturating
from tests.refusals import refused

pytestmark = pytest.mark.unit


GLASS_TEXT = resources.files("camber.data").joinpath("materials/glass-beads.toml").read_text()


def _data():
    return tomllib.loads(GLASS_TEXT)


def _write(tmp_path, data, name="m.toml"):
    """A TOML file of ``data`` (tables of parameter tables), written by hand."""
    def value(v):
        if isinstance(v, str):
            return '"' + v.replace('"', '\\"') + '"'
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {value(x)}" for k, x in v.items()) + " }"
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)

    lines = [f"{k} = {value(v)}" for k, v in data.items() if not isinstance(v, dict)]
    for k, v in data.items():
        if isinstance(v, dict):
            lines.append(f"[{k}]")
            lines += [f"{kk} = {value(vv)}" for kk, vv in v.items()]
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


def test_glass_beads_is_bit_for_bit_the_former_material():
    """The numbers of the material camber defined in code before the file existed: μ_s = tan
    20.9°, μ_2 = tan 32.76° (JFP via public μ(I) codes), I_0 = 0.279, d = 0.53 mm, φ = 0.6,
    ρ_s = 2500 kg/m³, ζ1 = 20.9°, ζ2 = 32.76°, β = 0.136, L = 0.825 mm, Γ = 0, ζ3 = 22°
    [assumed], β* = 0.136, κ = 1e-3; compared with ==, not approximately."""
    m = material("glass-beads")
    assert m.friction == MuI.from_angles(20.9, 32.76, 0.279)
    assert m.friction.mu_s == float(np.tan(np.radians(20.9)))
    assert (m.grain_diameter, m.volume_fraction, m.grain_density) == (0.53e-3, 0.6, 2500.0)
    assert m.flow_rule == FlowRule(static_angle=float(np.radians(20.9)),
                                   limiting_angle=float(np.radians(32.76)), beta=0.136,
                                   length=0.825e-3, gamma=0.0)
    assert (m.start_angle, m.intermediate_froude_number, m.friction_exponent) == (
        float(np.radians(22.0)), 0.136, 1e-3)
    assert [(s.quantity, s.value, s.tag) for s in m.sources] == [
        ("mu_s", "tan 20.9 deg", "[S2]"), ("mu_2", "tan 32.76 deg", "[S2]"),
        ("i_0", "0.279", "[S2]"), ("d", "0.53 mm", "[R]"), ("phi", "0.6", "[R]"),
        ("rho_s", "2500 kg/m^3", "[R]"), ("zeta1", "20.9 deg", "[S2]"),
        ("zeta2", "32.76 deg", "[S2]"), ("beta", "0.136", "[S2]"), ("L", "0.825 mm", "[S2]"),
        ("Gamma", "0", "[R]"), ("zeta3", "22 deg", "[assumed]"), ("beta_star", "0.136", "[R]"),
        ("kappa", "1e-3", "[R]")]
    assert m.assumed_quantities == ("zeta3",)
    assert m.source("zeta3").provenance == "assumed"
    assert m.second_normal_stress_difference.value(0.3) == 0.0


def test_names_files_and_the_flow_rules_path_give_the_same_material(tmp_path):
    from camber.flow_rules.materials import material as old_path

    assert "glass-beads" in list_materials()
    copy_path = tmp_path / "beads.toml"
    copy_path.write_text(GLASS_TEXT)
    assert read_material(copy_path) == material("glass-beads") == old_path("glass-beads")
    assert load_material(str(copy_path)) == load_material("glass-beads")


def test_laws_of_every_form_are_read(tmp_path):
    data = _data()
    data["second_normal_stress_difference"] = {
        "law": "linear", "a": {"value": -0.13, "stderr": 0.01, "provenance": "measured",
                               "reference": "camber dem shear run.nc"},
        "b": {"value": -0.2, "stderr": 0.05, "provenance": "measured",
              "reference": "camber dem shear run.nc"},
        "covariance": [[1e-4, 0.0], [0.0, 2.5e-3]]}
    data["first_normal_stress_difference"] = {
        "law": "saturating",
        **{k: {"value": v, "provenance": "assumed", "reference": "test"}
           for k, v in (("c_0", 0.0), ("c_inf", -0.2), ("i_c", 0.3))}}
    data["volume_fraction"] = {"law": "linear",
                               "a": {"value": 0.6, "provenance": "assumed", "reference": "t"},
                               "b": {"value": -0.1, "provenance": "assumed", "reference": "t"}}
    m = read_material(_write(tmp_path, data))
    assert m.second_normal_stress_difference == LinearInI(-0.13, -0.2)
    assert m.first_normal_stress_difference == Saturating(0.0, -0.2, 0.3)
    assert m.phi == LinearInI(0.6, -0.1)
    assert m.source("n2.a").stderr == 0.01 and m.source("n2.a").tag == "[measured]"
    with pytest.raises(InputError, match="volume_fraction: got LinearInI.*a constant phi"):
        _ = m.bulk_density


def _set(path, value):
    def change(data):
        *parents, leaf = path.split(".")
        table = data
        for key in parents:
            table = table[key]
        if value is KeyError:
            del table[leaf]
        else:
            table[leaf] = value
        return data
    return change


@pytest.mark.parametrize(("change", "field", "allowed"), [
    (_set("colour", "blue"), "colour", "no such key"),
    (_set("grains.shape", "round"), "grains.shape", "no such key"),
    (_set("grains.diameter.unit", "mm"), "grains.diameter.unit", "no such key"),
    (_set("format", KeyError), "format", "required"),
    (_set("grains", KeyError), "grains", "required"),
    (_set("grains.density", KeyError), "grains.density", "required"),
    (_set("friction.mu_s.reference", KeyError), "friction.mu_s.reference", "required"),
    (_set("friction.mu_s.provenance", KeyError), "friction.mu_s.provenance", "required"),
    (_set("friction.i_0.tag", KeyError), "friction.i_0.tag", "with provenance = 'sourced'"),
    (_set("friction.i_0.tag", "S9"), "friction.i_0.tag", "one of S1"),
    (_set("friction.i_0.provenance", "guessed"), "friction.i_0.provenance", "one of sourced"),
    (_set("format", "camber-material/2"), "format", "camber-material/1"),
    (_set("name", "Glass Beads"), "name", "lower-case"),
    (_set("grains.diameter.value", "2500 kg/m^3"), "grains.diameter", "convertible to m"),
    (_set("grains.diameter.value", 0.53), "grains.diameter", "a bare number is ambiguous"),
    (_set("grains.density.value", "2.5 g"), "grains.density", "convertible to kg/m^3"),
    (_set("flow_rule.length.value", "3 s"), "flow_rule.length", "convertible to m"),
    (_set("friction.mu_s.value", "20.9 m"), "friction.mu_s", "friction angle"),
    (_set("grains.diameter.value", "-0.5 mm"), "grains.diameter", "d > 0"),
    (_set("grains.density.value", "0 kg/m^3"), "grains.density", "rho_s > 0"),
    (_set("friction.mu_s.value", -0.1), "friction.mu_s", "mu_s >= 0"),
    (_set("friction.mu_2.value", 0.2), "friction.mu_2", "mu_2 > mu_s"),
    (_set("friction.i_0.value", 0.0), "friction.i_0", "i_0 > 0"),
    (_set("friction.law", "pouliquen"), "friction.law", "one of"),
    (_set("volume_fraction.value.value", 1.2), "volume_fraction", "0 < phi(I) < 1"),
    (_set("volume_fraction.value.value", "1e3"), "volume_fraction", "0 < phi(I) < 1"),
    (_set("flow_rule.static_angle.value", "40 deg"), "flow_rule.limiting_angle", "zeta2 > zeta1"),
    (_set("hysteresis.friction_exponent.value", -1.0), "hysteresis.friction_exponent", ""),
    (_set("friction.i_0.value", "9**9**9"), "friction.i_0", "dimensionless"),
])
def test_every_check_names_the_file_and_the_field(tmp_path, change, field, allowed):
    path = _write(tmp_path, change(copy.deepcopy(_data())))
    with refused(field, allowed) as info:
        read_material(path)
    assert info.value.where == "m.toml"
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("law", [
    {"law": "constant", "value": 1.5},
    {"law": "constant", "value": 1.0},
    {"law": "linear", "a": 0.5, "b": 0.6},           # N2(1) = 1.1
    {"law": "saturating", "c_0": 0.0, "c_inf": 3.0, "i_c": 0.5},  # N2(1) = 2
])
def test_n2_reaching_one_on_the_unit_interval_is_refused(tmp_path, law):
    data = _data()
    data["second_normal_stress_difference"] = {
        k: (v if k == "law" else {"value": v, "provenance": "assumed", "reference": "t"})
        for k, v in law.items()}
    with refused("second_normal_stress_difference", "N2 < 1 at every 0 <= I <= 1"):
        read_material(_write(tmp_path, data))


def test_unknown_names_and_missing_files():
    with pytest.raises(InputError, match="material: got 'basalt'; allowed: one of glass-beads"):
        material("basalt")
    with pytest.raises(InputError, match="an existing camber-material/1 file"):
        load_material("no/such/file.toml")
    with pytest.raises(InputError, match="format"):
        material_from_mapping({"name": "x"}, "x.toml")
