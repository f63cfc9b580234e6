"""The thin-layer model swept on a 2-worker LocalCluster equals the plain serial loop, bitwise.

12 cases: N2 in {-0.3, -0.2, -0.1} x alpha in {1, 1.5, 2, 3}, all finished. The serial loop
calls the model's ``solve`` in this process. A swept N2 outside the theory (N2 = 1.5: the
leading-order pressure needs N2 < 1) refuses the whole spec before any case runs, naming the
swept value as written (``sweep.n2[3]``).
"""

import numpy as np
import pytest

from camber.errors import InputError
from camber.sweeps import parse_spec, run_sweep
from camber.sweeps.models.thin_layer import BENCHMARK_BASE, MODEL
from tests.refusals import refused

# one shared Dask cluster per test process; with `pytest -n 2 --dist loadgroup` one in all
pytestmark = [pytest.mark.analytic, pytest.mark.xdist_group("sweeps-dask-cluster")]

SPEC = f'''model = "thin-layer"
description = "test: thin-layer sweep over N2 and alpha"
[base]
{BENCHMARK_BASE}
n_s = 17
n_z = 41
[sweep]
n2 = [-0.3, -0.2, -0.1]
alpha = {{from = 1, to = 3, steps = 5}}
'''


@pytest.fixture(scope="module")
def sweep(dask_client, tmp_path_factory):
    spec = parse_spec(SPEC.replace("{from = 1, to = 3, steps = 5}", "[1.0, 1.5, 2.0, 3.0]"))
    out = tmp_path_factory.mktemp("thin_layer") / "results"
    return spec, run_sweep(spec, out, client=dask_client, progress=False)


def test_cluster_sweep_equals_serial_loop(sweep):
    spec, result = sweep
    ds = result.dataset
    assert result.total == 12 and result.finished == 12 and result.failed == 0
    assert dict(ds.sizes) == {"n2": 3, "alpha": 4}
    names = [v for v in ds.data_vars if v not in ("status", "error", "case_id")]
    assert "height_exponent" in names and "eddy_strength" in names
    expected = {name: np.full(spec.shape, np.nan) for name in names}
    for case in spec.cases():
        serial = MODEL.solve(case.config)
        for name in names:
            expected[name][case.index] = serial[name].item()
    for name in names:
        np.testing.assert_array_equal(ds[name].values, expected[name], err_msg=name)
    assert (ds["error"].values == "").all() and (ds["status"].values == "finished").all()


@pytest.mark.parametrize("values, field, written", [
    ("[-0.3, -0.2, -0.1, 1.5]", "sweep.n2[3]", 1.5),
    ("{from = -0.5, to = 2.5, steps = 4}", "sweep.n2[2]", 1.5),
])
def test_a_swept_n2_outside_the_theory_refuses_the_spec(values, field, written):
    """N2 < 1 (positive leading-order pressure): a swept N2 = 1.5 is refused before any case
    runs, naming the swept value by its position and the spec file."""
    text = SPEC.replace("n2 = [-0.3, -0.2, -0.1]", f"n2 = {values}")
    with pytest.raises(InputError) as info:
        parse_spec(text, where="study.toml")
    assert (info.value.field, info.value.value) == (field, written)
    assert "N2 < 1" in info.value.allowed and info.value.where.startswith("study.toml; case ")


def test_lambda_is_eq_20_and_the_surface_is_raised_at_the_centre_for_negative_n2(sweep):
    """λ (Eq. 20) from the swept grid equals camber.thin_layer.height_exponent; N2 < 0 gives
    λ > 0 and a centre-peaked U(z) a centre raised above the edges (the paper's prediction)."""
    from camber.thin_layer import height_exponent

    _, result = sweep
    ok = result.dataset
    n2, alpha = np.meshgrid(ok["n2"].values, ok["alpha"].values, indexing="ij")
    np.testing.assert_allclose(ok["height_exponent"].values, height_exponent(n2, alpha),
                               rtol=1e-14)
    assert (ok["surface_deflection"] > 0).all()
    assert (ok["eddy_count"] >= 1).all()
    assert (ok["max_net_cross_flux"] < 1e-10 * ok["surface_deflection"]
            * ok["max_surface_cross_velocity"] * 1e6).all()


def test_spec_with_a_range_over_alpha_is_accepted():
    spec = parse_spec(SPEC)
    assert spec.shape == (3, 5)
    np.testing.assert_array_equal(spec.axes[1].coordinates[0].values, [1.0, 1.5, 2.0, 2.5, 3.0])


@pytest.mark.parametrize("text, field, allowed", [
    ('n2 = -0.1', "base", "alpha is required"),
    ('n2 = -0.1\nprofile = "bagnold"\nalpha = 2.0', "base", "alpha is fixed"),
    ('n2 = -0.1\nalpha = 1.0\nprofile = "exponential"', "base.profile", "'power-law'"),
    ('n2 = -0.1\nalpha = 1.0\n[sweep]\nslope = ["30 mm"]', "sweep.slope[0]", "[angle]"),
    ('n2 = -0.1\nalpha = 1.0\n[sweep]\nhalf_width = ["3 m/s"]', "sweep.half_width[0]",
     "[length]"),
])
def test_thin_layer_config_errors(text, field, allowed):
    with refused(field, allowed):
        parse_spec(f'model = "thin-layer"\n[base]\n{BENCHMARK_BASE}\n' + text)


def test_missing_field_is_named():
    with refused("base.slope") as info:
        parse_spec('model = "thin-layer"\n[base]\nn2 = -0.1\nalpha = 1.0')
    assert info.value.value is None
