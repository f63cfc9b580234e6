"""Valid inputs of every command, from which the hostile cases are made by one change each.

Each text here is accepted by its command (the happy path is tested elsewhere); a hostile case
changes one thing — a header, a cell, a key, a value, an option — so that its refusal must name
exactly that thing.
"""

from __future__ import annotations

import functools

import numpy as np

from camber.sweeps.models.section import BENCHMARK_SPEC
from tests.section.test_cli import CONFIG as SECTION_CLI_CONFIG
from tests.sweeps.test_section_sweep import SPEC as SECTION_SWEEP_SPEC

# -- camber predict: a surface-velocity profile ------------------------------------------------
_z = np.linspace(-60.0, 60.0, 25)
_u = 20.0 + 110.0 * np.exp(-(_z / 35.0) ** 2)
VELOCITY_ROWS = [f"{a:.3f},{b:.3f}" for a, b in zip(_z, _u, strict=True)]
VELOCITY_CSV = ("# source: synthetic profile for the hostile-input tests (not measured)\n"
                "z [mm],U [mm/s]\n" + "\n".join(VELOCITY_ROWS) + "\n")


def velocity_csv(header: str = "z [mm],U [mm/s]", rows: list[str] | None = None,
                 preamble: str = "# source: synthetic (hostile-input tests)\n") -> str:
    """A predict CSV with ``header`` and ``rows`` (default: the valid profile's rows)."""
    return preamble + header + "\n" + "\n".join(VELOCITY_ROWS if rows is None else rows) + "\n"


PREDICT = ["--n2", "-0.1", "--alpha", "1", "--slope", "32deg", "--height", "8mm",
           "--n-s", "9", "--n-z", "21"]

# -- camber fit: laboratory profiles (three runs of five points) ---------------------------------
FIT_HEADER = "run,flow_rate [g/s],z [mm],H [mm],U [mm/s],sigma_H [mm],sigma_U [mm/s]"


def fit_rows(constant_u: bool = False) -> list[str]:
    """Rows of three runs; with ``constant_u`` run Q31 has one speed at every point."""
    rows = []
    for run, q, uc in (("Q31", 31, 40.0), ("Q75", 75, 70.0), ("Q218", 218, 120.0)):
        for z in (-20.0, -10.0, 0.0, 10.0, 20.0):
            u = uc if constant_u and run == "Q31" else uc * (1 - (z / 30.0) ** 2)
            h = 4.5 + 0.04 * u
            rows.append(f"{run},{q},{z},{h:.4f},{u:.4f},0.1,0.3")
    return rows


def fit_csv(header: str = FIT_HEADER, rows: list[str] | None = None,
            preamble: str = "# source: synthetic (hostile-input tests), not measured\n"
                            "# slope: 32 deg\n") -> str:
    return preamble + header + "\n" + "\n".join(fit_rows() if rows is None else rows) + "\n"


FIT_CSV = fit_csv()

# -- camber section: a TOML configuration (the one of tests/section/test_cli on a coarser grid) --
def _coarse(text: str) -> str:
    return text.replace("nz = 24", "nz = 8").replace("ny = 12", "ny = 4")


SECTION_TOML = _coarse(SECTION_CLI_CONFIG).lstrip("\n")
#: the same channel with the glass-bead mu(I) law of the section sweep benchmark
SECTION_MU_I_TOML = SECTION_TOML.replace(
    'law = "newtonian"\nviscosity = "1 Pa s"\ndensity = "1000 kg/m^3"\n',
    BENCHMARK_SPEC[BENCHMARK_SPEC.index("law = "):BENCHMARK_SPEC.index("[base.grid]")])


def replace(text: str, old: str, new: str) -> str:
    """``text`` with the one occurrence of ``old`` replaced (a test-table typo fails loudly)."""
    if text.count(old) != 1:
        raise AssertionError(f"{old!r} occurs {text.count(old)} times")
    return text.replace(old, new)


# -- camber sweep: a thin-layer spec ------------------------------------------------------------
SWEEP_TOML = """model = "thin-layer"
description = "hostile-input tests"
[base]
alpha = 1.0
slope = "32 deg"
surface_velocity = "0.12 m/s"
velocity_width = "40 mm"
half_width = "60 mm"
centreline_height = "8 mm"
n_s = 9
n_z = 21
[sweep]
n2 = [-0.1, -0.05]
"""

SWEEP_SECTION_TOML = _coarse(SECTION_SWEEP_SPEC[:SECTION_SWEEP_SPEC.index("[sweep]")]
                             ).replace("nz = 12", "nz = 8").replace("ny = 6", "ny = 4") + \
    '[sweep]\n"flow.slope" = ["23 deg", "25 deg"]\n'

SWEEP_CHANNEL_TOML = """model = "channel"
[base]
slope = "22.5 deg"
mass_flux = "75 g/s"
nodes = 40
[sweep]
n2 = [-0.1, 0.0]
"""

NOT_UTF8 = b"# source: \xff\xfe latin-1 \xe9\n"

# -- camber dem shear / dem chute: TOML specs ---------------------------------------------------
DEM_SHEAR_SPEC = "inertial_number = [0.1, 0.3]\nparticles = 200\nstrain = 2.0\nseed = 3\n"
DEM_CHUTE_SPEC = 'slope = "24 deg"\nheight = 10.0\nbase = "10x6"\ntime = 40.0\nseed = 3\n'

# -- camber calibrate: a camber dem shear file (synthetic runs through the real file format) ----
#: imposed inertial numbers of the synthetic file (4 finished runs: mu(I) has 3 parameters)
DEM_INERTIAL_NUMBERS = (0.01, 0.03, 0.1, 0.3)


@functools.cache
def dem_dataset():
    """A valid ``camber dem shear`` Dataset from known laws (tests/calibration/synthetic.py;
    not measured), made once per process."""
    from tests.calibration.synthetic import synthetic_dem

    return synthetic_dem(np.random.default_rng(7), list(DEM_INERTIAL_NUMBERS), blocks=32)


@functools.cache
def dem_file(edit=None) -> bytes:
    """The bytes of the valid DEM file, or of the file after ``edit(ds) -> ds`` (a function
    that changes one thing)."""
    ds = dem_dataset().copy(deep=True)
    if edit is not None:
        ds = edit(ds)
    return bytes(ds.to_netcdf(engine="h5netcdf"))


def profile_netcdf() -> bytes:
    """The profile data of ``camber fit`` as NetCDF: a valid file of another format."""
    from camber.io.profiles import parse_profiles_csv

    return bytes(parse_profiles_csv(FIT_CSV).to_netcdf(engine="h5netcdf"))
