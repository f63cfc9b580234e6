"""The section model (camber.section) in a sweep: nested fields swept by dotted names, quantity
strings as numeric coordinates, cluster results equal to the serial loop, errors named."""

import numpy as np
import pytest

from camber.errors import InputError
from camber.sweeps import parse_spec, run_sweep
from camber.sweeps.models.section import MODEL, RECTANGLE_CHANNEL_BASE

# one shared Dask cluster per test process; with `pytest -n 2 --dist loadgroup` one in all
pytestmark = [pytest.mark.analytic, pytest.mark.xdist_group("sweeps-dask-cluster")]

SPEC = '''model = "section"
''' + RECTANGLE_CHANNEL_BASE + '''[base.rheology]
law = "newtonian"
viscosity = "1 Pa s"
density = "1000 kg/m^3"
[base.grid]
nz = 12
ny = 6
[sweep]
"geometry.width" = {from = "40 mm", to = "60 mm", steps = 3}
flow.slope = ["20 deg", "30 deg"]
'''


def test_section_sweep_equals_serial_loop(dask_client, tmp_path):
    spec = parse_spec(SPEC)
    assert [a.name for a in spec.axes] == ["geometry.width", "flow.slope"]
    result = run_sweep(spec, tmp_path / "results", client=dask_client, progress=False)
    ds = result.dataset
    assert result.finished == 6
    np.testing.assert_array_equal(ds["geometry.width"].values, [40.0, 50.0, 60.0])
    assert ds["geometry.width"].attrs["units"] == "mm"
    for case in spec.cases():
        serial = MODEL.solve(case.config)
        here = ds.isel({"geometry.width": case.index[0], "flow.slope": case.index[1]})
        for name in serial.data_vars:
            assert here[name].item() == serial[name].item(), name
    # Newtonian: Q grows with the slope (forcing rho g sin(theta)) and with the width
    assert (ds["flux"].diff("flow.slope") > 0).all()
    assert (ds["flux"].diff("geometry.width") > 0).all()
    assert (ds["relative_residual"] <= 1e-10).all()


@pytest.mark.parametrize("edit, field", [
    (('flow.slope = ["20 deg", "30 deg"]', 'flow.slope = ["20 kg", "30 deg"]'),
     "sweep.flow.slope[0]"),
    (('depth = "10 mm"', 'depth = "10 s"'), "base.geometry.depth"),
    (('nz = 12', 'nz = 12\nnx = 3'), "base.grid.nx"),
    (('flow.slope = ["20 deg", "30 deg"]', 'flow.angle = ["20 deg"]'), "sweep.flow.angle"),
])
def test_section_spec_errors_name_the_field(edit, field):
    with pytest.raises(InputError) as info:
        parse_spec(SPEC.replace(*edit))
    assert info.value.field == field
