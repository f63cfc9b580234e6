"""law.stress and law.stress_reference refuse bad input with an error naming the field, the value
and what is allowed, and locate the first bad point of a large array."""

import numpy as np
import pytest

from camber.errors import InputError
from camber.rheology import GranularSecondOrderFluid, NewtonianFluid, SecondOrderFluid
from tests.laws import JFP

pytestmark = pytest.mark.unit

LAW = GranularSecondOrderFluid(friction=JFP, grain_diameter=5e-4, grain_density=2500.0)
SHEAR = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])


@pytest.mark.parametrize("law", [LAW, SecondOrderFluid(1.0, 0.1, 0.2), NewtonianFluid(1.0)])
@pytest.mark.parametrize("args, match", [
    ((np.zeros((3, 2)), 1.0), r"velocity_gradient: got 'array of shape \(3, 2\)'"),
    ((np.stack([SHEAR] * 4), np.ones(3)), r"pressure: got 'array of shape \(3,\)'"),
    ((SHEAR * np.nan, 1.0), "velocity_gradient.*non-finite"),
    ((SHEAR, np.inf), "pressure.*non-finite"),
    ((SHEAR, -1.0), "pressure: got -1.0; allowed: p >= 0"),
    ((SHEAR + np.diag([1e-3, 0, 0]), 1.0), r"tr L = 1.000e-03.*incompressible"),
])
def test_bad_input_raises_named_error(law, args, match):
    with pytest.raises(InputError, match=match):
        law.stress(*args)


def test_bad_convected_shape():
    with pytest.raises(InputError, match="convected_strain_rate"):
        LAW.stress(SHEAR, 1.0, np.zeros((2, 3, 3)))


@pytest.mark.analytic
def test_zero_shear_raises_unless_regularised():
    lg = np.stack([SHEAR, np.zeros((3, 3))])
    with pytest.raises(InputError, match=r"at index \(1,\).*\|A\| = 0.*shear_rate_regularisation"):
        LAW.stress(lg, 1.0)
    with pytest.raises(InputError, match=r"\|A\| = 0"):
        LAW.stress_reference(lg, 1.0)
    reg = GranularSecondOrderFluid(friction=JFP, grain_diameter=5e-4, grain_density=2500.0,
                                   shear_rate_regularisation=1e-3)
    s = reg.stress(lg, 1.0)
    np.testing.assert_allclose(s[1], -np.eye(3))  # no shear: isotropic −p 1
    np.testing.assert_allclose(s, reg.stress_reference(lg, 1.0), rtol=1e-13)


@pytest.mark.parametrize("method", ["stress", "stress_reference"])
def test_bad_point_located_in_a_later_chunk(rng, method):
    """Errors from the chunked kernel name the index of the first bad point, past chunk 1."""
    lg = np.zeros((3, 10_000, 3, 3))
    lg[..., 0, 1] = 1.0
    lg[2, 1234, 0, 0] = 0.5  # compressible
    with pytest.raises(InputError, match=r"at index \(2, 1234\).*tr L = 5.000e-01"):
        getattr(LAW, method)(lg, 1.0)
    lg[2, 1234, 0, 0] = 0.0
    lg[1, 17, 1, 2] = np.inf
    with pytest.raises(InputError, match=r"at index \(1, 17\).*non-finite"):
        getattr(LAW, method)(lg, 1.0)


def test_round_off_trace_accepted(rng):
    """A traceless gradient built in floating point (tr L ~ 1e-16 |L|) is accepted."""
    lg = rng.normal(size=(1000, 3, 3)) * 1e3
    lg[:, 2, 2] = -lg[:, 0, 0] - lg[:, 1, 1]
    assert np.isfinite(LAW.stress(lg, 10.0)).all()
