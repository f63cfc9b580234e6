"""camber.section.physical_regime: a layer at rest is a result (u = 0, flux 0, said so), a slope
with no steady flow is refused before any work, naming the slope and mu_2."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from camber.cli import main
from camber.rheology import GranularSecondOrderFluid, LinearInI, MuI, NewtonianFluid
from camber.section.geometry import Parabola, Rectangle, Semicircle, Tabulated
from camber.section.physical_regime import flow_regime
from camber.section.solver import SectionProblem, solve_section
from tests.hostile.inputs import SECTION_MU_I_TOML, SECTION_TOML
from tests.section.cases import PARABOLA_CHANNEL_TOML

pytestmark = [pytest.mark.analytic, pytest.mark.cli]

MU_S, MU_2 = 0.3819, 0.6435


def _granular(n2: float = 0.0):
    return GranularSecondOrderFluid(friction=MuI(MU_S, MU_2, 0.279),
                                    second_normal_stress_difference=n2, grain_diameter=5.3e-4,
                                    grain_density=2500.0)


SHAPES = [Rectangle(0.05, 0.01), Rectangle(0.05, 0.01, 0.3), Semicircle(0.01),
          Parabola(0.05, 0.01), Tabulated((-0.02, 0.0, 0.02), (0.0, 0.01, 0.0))]


@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: type(s).__name__)
@pytest.mark.parametrize("degrees, kind", [(15, "at rest"), (20.9, "at rest"), (21, "flowing"),
                                           (32.7, "flowing"), (32.8, "no steady flow"),
                                           (60, "no steady flow")])
def test_regime_of_a_mu_i_layer(shape, degrees, kind):
    """At rest up to tan θ = mu_s = 0.3819 (20.90 deg), steady flows below
    tan θ = mu_2 = 0.6435 (32.76 deg), none above: for every bed shape and wall law."""
    problem = SectionProblem(shape, _granular(), math.radians(degrees), 1500.0)
    regime = flow_regime(problem)
    assert regime.kind == kind
    assert regime.limit == MU_2


def test_constant_n2_scales_the_limit_by_one_over_one_minus_n2():
    """M = μ_2 h(N2), h = 1/(1 − N2) for N2 >= −1 and 1/(2√(−N2)) below (the slab bound of the
    module docstring): a positive N2 raises the limit, a negative one lowers it."""
    for n2, factor in ((0.1, 1 / 0.9), (-0.1, 1 / 1.1), (-1.0, 0.5), (-4.0, 0.25)):
        problem = SectionProblem(Rectangle(0.05, 0.01), _granular(n2=n2), math.radians(25),
                                 1500.0)
        assert flow_regime(problem).limit == pytest.approx(MU_2 * factor, rel=1e-15)


def testslab_factor_is_the_largest_traction_over_directions():
    """h(N2) = max over n in [0, 1] of n/(1 − N2 n²), against a dense scan of n."""
    from camber.section.physical_regime import slab_factor

    n = np.linspace(0.0, 1.0, 200001)
    for n2 in (0.5, 0.1, 0.0, -0.3, -1.0, -2.5, -10.0):
        assert float(slab_factor(n2)) == pytest.approx(np.max(n / (1 - n2 * n**2)), rel=1e-9)


FALLING_N2_MATERIAL = """\
format = "camber-material/1"
name = "falling-n2"
summary = "Illustrative: mu(I) with an N2 that falls with I (not measured)"

[grains]
diameter = { value = "0.53 mm", provenance = "assumed", reference = "illustrative" }
density = { value = "2500 kg/m^3", provenance = "assumed", reference = "illustrative" }

[friction]
law = "jop-forterre-pouliquen"
mu_s = { value = 0.381, provenance = "assumed", reference = "illustrative" }
mu_2 = { value = 0.658, provenance = "assumed", reference = "illustrative" }
i_0 = { value = 0.322, provenance = "assumed", reference = "illustrative" }

[second_normal_stress_difference]
law = "linear"
a = { value = -0.128, provenance = "assumed", reference = "illustrative" }
b = { value = -0.16, provenance = "assumed", reference = "illustrative" }

[volume_fraction]
law = "constant"
value = { value = 0.6, provenance = "assumed", reference = "illustrative" }
"""

FALLING_N2_SECTION = PARABOLA_CHANNEL_TOML + """\
material = "{material}"
density = "1450 kg/m^3"
[grid]
nz = 16
ny = 4
"""


def _falling_n2_law(slope_b):
    return GranularSecondOrderFluid(friction=MuI(0.381, 0.658, 0.322), grain_diameter=5.3e-4,
                                    grain_density=2500.0, shear_rate_regularisation=1e-3,
                                    second_normal_stress_difference=LinearInI(-0.128, slope_b))


def test_an_n2_falling_with_i_can_bound_the_friction_at_a_finite_i():
    """μ(I) (μ_s = 0.381, μ_2 = 0.658, I_0 = 0.322) with N2 = −0.128 − 0.16 I: μ(I)/(1 − N2(I))
    rises to 0.4606 at I = 0.78 and falls after it, below tan 25° = 0.4663: no steady flow at
    25°. Checked against a dense scan of I; with N2 = −0.128 − 0.02 I the limit (0.5247 at
    I = 1.42) is above tan 25°."""
    i = np.linspace(0.0, 50.0, 500001)
    for slope_b, kind in ((-0.16, "no steady flow"), (-0.02, "flowing")):
        law = _falling_n2_law(slope_b)
        regime = flow_regime(SectionProblem(Parabola(0.2, 0.01), law, math.radians(25),
                                            1450.0))
        scan = law.friction.value(i) / (1 - law.second_normal_stress_difference.value(i))
        assert regime.limit == pytest.approx(scan.max(), rel=1e-9)
        assert regime.limit_inertial_number == pytest.approx(i[np.argmax(scan)], abs=2e-4)
        assert regime.kind == kind


def test_cli_n2_of_i_without_steady_flow_is_refused_before_any_work(tmp_path, capsys):
    """The same law from a material file: exit 2, one line naming the slope and the bound."""
    material = tmp_path / "m.toml"
    material.write_text(FALLING_N2_MATERIAL)
    cfg = tmp_path / "s.toml"
    cfg.write_text(FALLING_N2_SECTION.format(material=material))
    out = tmp_path / "s.nc"
    assert main(["section", str(cfg), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert ("flow.slope: got '25 deg'; allowed: a slope with tan(theta) < max over I of "
            "mu(I)/(1 - N2(I)) = 0.4606") in err
    assert not out.exists()


def test_a_newtonian_fluid_always_flows():
    problem = SectionProblem(Rectangle(0.05, 0.01), NewtonianFluid(viscosity=1.0),
                             math.radians(80), 1000.0)
    assert flow_regime(problem).kind == "flowing"


def test_solve_section_returns_the_exact_rest_state():
    problem = SectionProblem(Rectangle(0.05, 0.01), _granular(), math.radians(15), 1500.0)
    solution = solve_section(problem, 8, 4)
    assert solution.flux == 0.0 and solution.iterations == 0
    assert np.all(solution.velocity == 0.0)


def test_cli_layer_at_rest_is_a_result(tmp_path, capsys):
    cfg = tmp_path / "s.toml"
    cfg.write_text(SECTION_MU_I_TOML.replace('"25 deg"', '"15 deg"'))
    out = tmp_path / "s.nc"
    assert main(["section", str(cfg), "--out", str(out), "--quiet"]) == 0
    stdout = capsys.readouterr().out
    assert ("layer at rest: tan(theta) = 0.267949 <= mu_s = 0.3819, so the layer does not "
            "flow: u = 0 and flux 0 m^3/s") in stdout
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert float(ds["flux"]) == 0.0
        assert float(np.abs(ds["u"]).max()) == 0.0
        assert bool(ds["static"].all())
        assert ds.attrs["flow_regime"] == "at rest"


def test_cli_no_steady_flow_is_refused_before_any_work(tmp_path, capsys):
    cfg = tmp_path / "s.toml"
    cfg.write_text(SECTION_MU_I_TOML.replace('"25 deg"', '"40 deg"'))
    out = tmp_path / "s.nc"
    assert main(["section", str(cfg), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err == ("camber: error: flow.slope: got '40 deg'; allowed: a slope with tan(theta) "
                   "< mu_2 = 0.6435: at tan(theta) = 0.8391 there is no steady flow (the "
                   "friction of the law stays below mu_2, so the surface layer accelerates)\n")
    assert not out.exists()


def test_cli_newtonian_config_is_flowing(tmp_path, capsys):
    cfg = tmp_path / "s.toml"
    cfg.write_text(SECTION_TOML)
    assert main(["section", str(cfg), "--out", str(tmp_path / "s.nc"), "--quiet"]) == 0
    assert "layer at rest" not in capsys.readouterr().out
