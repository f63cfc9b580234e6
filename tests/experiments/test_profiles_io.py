"""The profile data format: reading, unit conversion, exact round trips, the demo file."""

import numpy as np
import pytest
import xarray as xr

from camber.data import demo_profiles_path
from camber.errors import InputError
from camber.experiments.synthetic import PAPER_FLOW_RATES_G_PER_S, demo_profiles
from camber.io.profiles import (
    parse_profiles_csv,
    read_profiles,
    runs_of,
    write_profiles_csv,
    write_profiles_netcdf,
)
from tests.refusals import refused

pytestmark = pytest.mark.analytic

SMALL = """# source: three made-up points
# slope: 32 deg
# grain_diameter: 0.45 mm
# H_stop: 4.5 mm
# operator: somebody
run,flow_rate [g/s],z [mm],H [mm],U [mm/s],sigma_H [mm],sigma_U [mm/s]
a,50,0,8.0,100,0.1,0.3
a,50,10,7.5,80,0.1,0.3
a,50,20,6.0,30,0.1,0.3
"""


def test_units_are_converted_to_si():
    ds = parse_profiles_csv(SMALL)
    assert ds["H"].attrs["units"] == "m" and ds["U"].attrs["units"] == "m s-1"
    np.testing.assert_allclose(ds["H"].values, [8.0e-3, 7.5e-3, 6.0e-3], rtol=1e-15)
    np.testing.assert_allclose(ds["U"].values, [0.1, 0.08, 0.03], rtol=1e-15)
    np.testing.assert_allclose(ds["flow_rate"].values, 0.05, rtol=1e-15)
    assert ds.attrs["slope_rad"] == pytest.approx(np.deg2rad(32.0), rel=1e-15)
    assert ds.attrs["grain_diameter_m"] == pytest.approx(0.45e-3, rel=1e-15)
    assert ds.attrs["H_stop_m"] == pytest.approx(4.5e-3, rel=1e-15)
    assert ds.attrs["operator"] == "somebody"


def test_other_units_give_the_same_dataset():
    """cm, m/min and kg/min instead of mm, mm/s and g/s: the same SI numbers."""
    text = SMALL.replace("H [mm]", "H [cm]").replace("U [mm/s]", "U [m/min]")
    text = text.replace("flow_rate [g/s]", "flow_rate [kg/min]")
    text = text.replace("a,50,0,8.0,100", "a,3,0,0.80,6")
    text = text.replace("a,50,10,7.5,80", "a,3,10,0.75,4.8")
    text = text.replace("a,50,20,6.0,30", "a,3,20,0.60,1.8")
    ds = parse_profiles_csv(text)
    ref = parse_profiles_csv(SMALL)
    for name in ("H", "U", "flow_rate", "z"):
        np.testing.assert_allclose(ds[name].values, ref[name].values, rtol=1e-14)


def test_round_trip_csv_dataset_netcdf_dataset_is_exact(tmp_path):
    first = read_profiles(demo_profiles_path())
    write_profiles_csv(first, tmp_path / "si.csv")
    second = read_profiles(tmp_path / "si.csv")
    xr.testing.assert_identical(first, second)
    write_profiles_netcdf(second, tmp_path / "p.nc")
    third = read_profiles(tmp_path / "p.nc")
    xr.testing.assert_identical(first, third)
    for name in ("z", "H", "U", "flow_rate", "sigma_H", "sigma_U"):
        assert np.array_equal(first[name].values, third[name].values)  # bit for bit
    write_profiles_csv(third, tmp_path / "again.csv")
    assert (tmp_path / "again.csv").read_text() == (tmp_path / "si.csv").read_text()


def test_writers_refuse_to_overwrite(tmp_path):
    ds = parse_profiles_csv(SMALL)
    target = tmp_path / "x.nc"
    write_profiles_netcdf(ds, target)
    with pytest.raises(InputError, match="does not exist yet"):
        write_profiles_netcdf(ds, target)
    write_profiles_netcdf(ds, target, force=True)
    write_profiles_csv(ds, tmp_path / "x.csv")
    with pytest.raises(InputError):
        write_profiles_csv(ds, tmp_path / "x.csv")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.csv", "x.nc"]  # no temporaries


def test_bundled_demo_file_equals_its_generator():
    """src/camber/data/demo_profiles.csv is what scripts/make_demo_profiles.py makes (to the
    printed 1 um / 1 um/s digits)."""
    shipped = read_profiles(demo_profiles_path())
    regenerated = demo_profiles()
    assert runs_of(shipped) == runs_of(regenerated)
    for name in ("z", "H", "U", "flow_rate", "sigma_H", "sigma_U"):
        np.testing.assert_allclose(shipped[name].values, regenerated[name].values,
                                   rtol=0, atol=1e-12)


def test_demo_data_is_labelled_synthetic_and_matches_the_paper_set_up():
    ds = read_profiles(demo_profiles_path())
    assert "synthetic" in ds.attrs["source"].lower()
    assert "make_demo_profiles.py" in ds.attrs["source"]
    q = sorted({round(float(v) * 1e3, 9) for v in ds["flow_rate"].values})
    assert q == list(PAPER_FLOW_RATES_G_PER_S)
    assert ds.attrs["slope_rad"] == pytest.approx(np.deg2rad(32.0))
    assert ds.attrs["grain_diameter_m"] == pytest.approx(0.45e-3)
    assert ds.attrs["H_stop_m"] == pytest.approx(4.5e-3)
    runs = np.asarray([str(r) for r in ds["run"].values])
    widths = {r: np.ptp(ds["z"].values[runs == r]) for r in runs_of(ds)}
    assert 0.23 <= max(widths.values()) <= 0.25          # widest flow about 250 mm
    assert list(widths.values()) == sorted(widths.values())  # widths grow with Q
    assert 0.05 < ds["U"].values.max() < 0.2             # centre velocities O(100 mm/s)
    margin = ds["U"].values < 5e-3                        # margins: U -> 0, H -> H_stop
    assert margin.sum() >= 6
    assert np.all(np.abs(ds["H"].values[margin] - 4.5e-3) < 1.0e-3)


def _netcdf(ds, path):
    ds.to_netcdf(path, engine="h5netcdf")
    return path


def test_netcdf_in_other_units_is_converted(tmp_path):
    ds = parse_profiles_csv(SMALL)
    mm = ds.copy()
    mm["H"] = ("point", ds["H"].values * 1e3, {"units": "mm"})
    mm["U"] = ("point", ds["U"].values * 1e3, {"units": "mm s-1"})
    mm["run"] = ("point", ds["run"].values.astype(str))
    back = read_profiles(_netcdf(mm, tmp_path / "mm.nc"))
    np.testing.assert_allclose(back["H"].values, ds["H"].values, rtol=1e-15)
    np.testing.assert_allclose(back["U"].values, ds["U"].values, rtol=1e-15)
    assert back["U"].attrs["units"] == "m s-1"


@pytest.mark.parametrize("change, field", [
    (lambda d: d.drop_vars("H"), "variable"),
    (lambda d: d.assign(U=("point", d["U"].values, {"units": "mm"})), "U.units"),
    (lambda d: d.assign(T=("point", d["U"].values, {"units": "K"})), "variable"),
    (lambda d: d.assign(run=("point", np.arange(3))), "run"),
    (lambda d: d.assign(H=("point", -d["H"].values, {"units": "m"})), "H"),
    (lambda d: d.assign(z=("point", [0.0, 0.0, 0.01], {"units": "m"})), "(run, z)"),
])
def test_bad_netcdf_is_rejected(change, field, tmp_path):
    ds = parse_profiles_csv(SMALL)
    ds["run"] = ("point", ds["run"].values.astype(str))
    bad = change(ds)
    with refused(field):
        read_profiles(_netcdf(bad, tmp_path / "bad.nc"))


def test_generator_script_reproduces_the_bundled_file_byte_for_byte(tmp_path):
    """scripts/make_demo_profiles.py (seeded) writes exactly the committed demo_profiles.csv."""
    import importlib.util
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "scripts" / "make_demo_profiles.py"
    spec = importlib.util.spec_from_file_location("make_demo_profiles", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.main(["--out", str(tmp_path / "demo.csv")])
    assert (tmp_path / "demo.csv").read_bytes() == demo_profiles_path().read_bytes()
