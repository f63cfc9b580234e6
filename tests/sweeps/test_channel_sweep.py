"""The channel model (camber.channel) in a sweep: cluster results equal the serial loop, and a
slope without steady flow is a failed case carrying the channel's own message."""

import pytest

from camber.errors import InputError
from camber.sweeps import parse_spec, run_sweep
from camber.sweeps.models.channel import MODEL
from tests.refusals import refused

# one shared Dask cluster per test process; with `pytest -n 2 --dist loadgroup` one in all
pytestmark = [pytest.mark.analytic, pytest.mark.xdist_group("sweeps-dask-cluster")]

SPEC = '''model = "channel"
[base]
material = "glass-beads"
nodes = 40
[sweep]
mass_flux = ["0.5 g/s"]
slope = ["25 deg", "40 deg"]
n2 = [-0.1]
'''


def test_channel_sweep_equals_serial_loop_and_records_impossible_slopes(dask_client, tmp_path):
    spec = parse_spec(SPEC)
    result = run_sweep(spec, tmp_path / "results", client=dask_client, progress=False)
    ds = result.dataset
    assert (result.finished, result.failed) == (1, 1)
    assert (ds["status"].sel(slope=40.0) == "failed").all()
    assert all("InputError: slope: got" in str(e) and "zeta1 < theta < zeta2" in str(e)
               for e in ds["error"].sel(slope=40.0).values.ravel())
    for case in spec.cases():
        if case.index[1] == 1:
            with pytest.raises(InputError):
                MODEL.solve(case.config)
            continue
        serial = MODEL.solve(case.config)
        here = ds.isel(dict(zip(("mass_flux", "slope", "n2"), case.index, strict=True)))
        for name in serial.data_vars:
            assert here[name].item() == serial[name].item(), name
    # N2 < 0 raises the centre (lambda > 0, Eq. 21)
    assert (ds["surface_deflection"].sel(slope=25.0) > 0).all()
    assert (ds["height_exponent"].sel(slope=25.0) > 0).all()


def test_unknown_material_is_a_spec_error():
    with refused("base.material"):
        parse_spec(SPEC.replace('material = "glass-beads"', 'material = "sand-ish"'))
