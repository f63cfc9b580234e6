"""Sweep spec validation: errors name the field as written in the spec; ranges and zips expand."""

import numpy as np
import pytest

from camber.errors import InputError
from camber.sweeps import parse_spec
from tests.refusals import refused

pytestmark = pytest.mark.unit

TOY = 'model = "tests.sweeps.toy_model:MODEL"\n'


def spec(text):
    return parse_spec(TOY + text)


def test_range_with_units_is_a_linspace_in_the_unit_of_from():
    s = spec('[sweep]\nslope = {from = "28deg", to = "34deg", steps = 13}')
    (axis,) = s.axes
    coord = axis.coordinates[0]
    assert coord.units == "deg"
    np.testing.assert_array_equal(coord.values, np.linspace(28.0, 34.0, 13))
    slopes = [c.config.slope for c in s.cases()]
    np.testing.assert_allclose(slopes, np.deg2rad(np.linspace(28.0, 34.0, 13)), rtol=1e-15)


def test_to_may_use_another_unit_and_log_scale():
    s = spec('[sweep]\nlength = {from = "10 mm", to = "0.1 m", steps = 3, scale = "log"}')
    np.testing.assert_allclose(s.axes[0].coordinates[0].values, [10.0, 10**1.5, 100.0],
                               rtol=1e-14)
    np.testing.assert_allclose([c.config.length for c in s.cases()], [0.01, 10**-1.5, 0.1],
                               rtol=1e-14)


def test_outer_product_of_sweep_axes_and_zip_groups_in_c_order():
    s = spec('[sweep]\na = [1.0, 2.0]\nslope = ["30 deg", "0.6 rad"]\n'
             '[zip.run]\nlabel = ["x", "y", "z"]\nlength = ["1 m", "2 m", "300 cm"]')
    assert s.shape == (2, 2, 3)
    assert [a.name for a in s.axes] == ["a", "slope", "run"]
    cases = s.cases()
    assert len(cases) == 12 and len({c.case_id for c in cases}) == 12
    assert cases[5].index == (0, 1, 2)
    assert (cases[5].config.a, cases[5].config.label, cases[5].config.length) == (1.0, "z", 3.0)
    assert cases[5].config.slope == 0.6
    # a list's coordinate is in the unit of its first value
    np.testing.assert_allclose(s.axes[1].coordinates[0].values, [30.0, np.rad2deg(0.6)])


def test_case_identity_depends_on_values_not_on_how_they_are_written():
    one = spec('[base]\nlength = "1000 mm"\n[sweep]\na = [1.0, 2.0]').cases()
    two = spec('[base]\nlength = "1 m"\n[sweep]\na = [1, 2.0]').cases()
    three = spec('[base]\nlength = "1.001 m"\n[sweep]\na = [1.0, 2.0]').cases()
    assert [c.case_id for c in one] == [c.case_id for c in two]
    assert not {c.case_id for c in one} & {c.case_id for c in three}


@pytest.mark.parametrize("text, field, allowed", [
    ('[base]\nbogus = 1', "base.bogus", "a field the model knows"),
    ('[sweep]\nbogus = [1, 2]', "sweep.bogus", "a field of the model"),
    ('[zip.run]\nbogus = [1, 2]', "zip.run.bogus", "a field of the model"),
    ('[sweep]\nslope = {from = "28 m", to = "34 m", steps = 3}', "sweep.slope.from",
     "units of [angle]"),
    ('[sweep]\nslope = ["30 deg", "2 s"]', "sweep.slope[1]", "units of [angle]"),
    ('[sweep]\nlength = [1.0, 2.0]', "sweep.length[0]", "a bare number is ambiguous"),
    ('[base]\nlength = "3 kg"', "base.length", "units of [length]"),
    ('[base]\nlength = "3 furlongz"', "base.length", "cannot parse"),
    ('[sweep]\nslope = []', "sweep.slope", "a non-empty list"),
    ('[sweep]\nslope = {from = "30deg", to = "30deg", steps = 4}', "sweep.slope",
     "an empty range"),
    ('[sweep]\nslope = {from = "30deg", to = "31deg", steps = 0}', "sweep.slope.steps",
     "an integer >= 1"),
    ('[sweep]\nslope = {from = "30deg", to = "31deg", steps = 1}', "sweep.slope.steps",
     "at least 2"),
    ('[sweep]\nslope = {from = "30deg", to = "31deg"}', "sweep.slope.steps", "required"),
    ('[sweep]\nslope = {from = "30deg", to = "31deg", steps = 3, by = 2}', "sweep.slope.by",
     "one of"),
    ('[sweep]\na = [1.0, 1.0]', "sweep.a", "distinct values"),
    ('[sweep]\na = 3', "sweep.a", "a list of values"),
    ('[zip.run]\na = [1, 2]\nlabel = ["x"]', "zip.run", "one common length"),
    ('[sweep]\na = [1, 2]\n[zip.run]\na = [3, 4]', "zip.run.a", "swept once"),
    ('[sweep]\na = ["one", "two"]', "sweep.a[0]", "a number"),
    ('[sweep]\nlength.x = [1, 2]', "sweep.length.x", "no sub-fields"),
    ('wibble = 1', "wibble", "top-level keys"),
])
def test_validation_errors_name_the_field(text, field, allowed):
    with refused(field, allowed):
        spec(text)


@pytest.mark.parametrize("text, match", [
    ('model = "nope"', "model: got 'nope'"),
    ('model = "thin-layer"\n[sweep\n', "valid TOML"),
    ('[base]\n', "model: got None"),
], ids=["unknown_model", "bad_toml", "no_model"])
def test_unknown_model_and_bad_toml(text, match):
    with pytest.raises(InputError, match=match):
        parse_spec(text)
