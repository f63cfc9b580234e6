"""``camber section CONFIG.toml --out section.nc --plot section.png --secondary``.

The command of docs/numerics/section_cli.md: the part-2 Dataset on disk, the printed summary
read back against it, the figure, the ``[secondary]`` table of the config, and bad input /
overwrite refusal leaving nothing behind.

The physics checked here is that of validation 3 (docs/numerics/section_secondary.md; paper: the
surface is highest at the centre for N2 < 0; Gadal, Johnson & Gray 2026: two counter-rotating
vortices [not seen in full text]) on a small grid: the command must deliver what the library
delivers, and print exactly what it writes.
"""

import contextlib
import io
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from camber.cli import main
from camber.section.config import GLASS_BEADS_RHEOLOGY
from tests.section.cases import PARABOLA_CHANNEL_TOML

pytestmark = pytest.mark.cli

# granular second-order fluid (Eq. 1, μ(I) of JFP 2005 glass beads [S2], constant N2 < 0) in a
# smooth parabolic channel, W/h = 20; 32 × 8 part-1 cells
CONFIG = PARABOLA_CHANNEL_TOML + GLASS_BEADS_RHEOLOGY + """n2 = -0.02
[grid]
nz = 32
ny = 8
"""

UNITS = {"v": "m s-1", "w": "m s-1", "stream_function": "m2 s-1", "z_fine": "m", "y_fine": "m",
         "pressure_correction": "Pa", "surface_deflection": "m", "vortex_z": "m",
         "vortex_y": "m", "vortex_strength": "m2 s-1", "weak_cell_z": "m", "weak_cell_y": "m",
         "weak_cell_strength": "m2 s-1"}

NUMBER = r"([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)"
# printed with 6 significant digits: relative rounding error at most 5e-6
PRINTED = 5e-6


def _run(argv):
    """main(argv) with its stdout and stderr captured (usable in a module fixture)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("secondary_cli")
    cfg = folder / "channel.toml"
    cfg.write_text(CONFIG)
    out, png = folder / "s.nc", folder / "s.png"
    code, stdout, stderr = _run(["section", str(cfg), "--out", str(out), "--plot", str(png),
                                 "--secondary", "--quiet"])
    assert code == 0, stderr
    ds = xr.load_dataset(out, engine="h5netcdf")
    return ds, stdout, png


def test_dataset_has_the_secondary_variables_with_units(run):
    ds, _, _ = run
    for name, units in UNITS.items():
        assert name in ds, name
        assert ds[name].attrs["units"] == units, name
    # part 1 is still all there
    for name in ("u", "p", "inertial_number", "static", "surface_velocity", "flux"):
        assert name in ds
    assert ds.attrs["secondary_relative_residual"] < 1e-10
    assert "secondary_net_cross_flux_m3_s" in ds.attrs
    assert "[rheology]" in ds.attrs["config"]


def test_printed_numbers_are_the_datasets(run):
    """Every number of the summary is read back from stdout and compared with the NetCDF file
    (6 significant digits printed: 5e-6 relative)."""
    ds, stdout, _ = run
    head = re.search(r"secondary flow: (\d+) vortices \(regions above 1 % of max\|psi\|\), "
                     r"max\|psi\| = " + NUMBER + r" m\^2/s \(max\|psi\|/\(max u \* depth\) = "
                     + NUMBER, stdout)
    assert head, stdout
    assert int(head.group(1)) == ds.sizes["vortex"] == 2
    assert ds.attrs["vortex_threshold_fraction_of_max_psi"] == 0.01
    psi_max = np.abs(ds["stream_function"].values).max()
    assert float(head.group(2)) == pytest.approx(psi_max, rel=PRINTED)
    # every listed vortex is above the threshold, every weak cell below it
    assert np.all(np.abs(ds["vortex_strength"].values) > 0.01 * psi_max)
    assert np.all(np.abs(ds["weak_cell_strength"].values) <= 0.01 * psi_max)
    relative = psi_max / (ds["u"].values.max() * np.ptp(ds["y"].values))
    assert float(head.group(3)) == pytest.approx(relative, rel=5e-3)  # 3 digits printed

    for kind, prefix in (("vortex", "vortex"), ("weak_cell", "weak cell")):
        lines = re.findall(r"  " + prefix + r" (\d+): centre z = " + NUMBER + " mm, y = "
                           + NUMBER + " mm, strength psi = " + NUMBER + r" m\^2/s \((\w+), "
                           + NUMBER + " % of max", stdout)
        assert len(lines) == ds.sizes[kind]
        for k, (index, z, y, strength, turn, percent) in enumerate(lines):
            assert int(index) == k + 1
            assert float(z) == pytest.approx(ds[f"{kind}_z"].values[k] * 1e3, rel=PRINTED)
            assert float(y) == pytest.approx(ds[f"{kind}_y"].values[k] * 1e3, rel=PRINTED)
            assert float(strength) == pytest.approx(ds[f"{kind}_strength"].values[k],
                                                    rel=PRINTED)
            assert turn == ("anticlockwise" if float(strength) > 0 else "clockwise")
            assert float(percent) == pytest.approx(100 * abs(float(strength)) / psi_max,
                                                   rel=1e-2)
    weak = re.search(r"weak cells \(< 1 % of max\|psi\|, not vortices\): (\d+)", stdout)
    assert (int(weak.group(1)) if weak else 0) == ds.sizes["weak_cell"]

    h = ds["surface_deflection"].values
    dh = re.search(r"Delta h = h\(centre\) - h\(edge\) = " + NUMBER + r" mm \(centre higher\)",
                   stdout)
    assert dh, stdout
    assert float(dh.group(1)) == pytest.approx((h[h.size // 2] - h[0]) * 1e3, rel=PRINTED)
    assert ds.attrs["surface_deflection_centre_minus_edge_m"] == h[h.size // 2] - h[0]

    flux = re.search(r"net cross flux: " + NUMBER + r" m\^3/s", stdout)
    assert float(flux.group(1)) == pytest.approx(ds.attrs["secondary_net_cross_flux_m3_s"],
                                                 rel=PRINTED, abs=0)
    residual = re.search(r"linear solve: \|r\|/\|b\| = " + NUMBER, stdout)
    assert float(residual.group(1)) == pytest.approx(ds.attrs["secondary_relative_residual"],
                                                     rel=PRINTED, abs=0)
    # the part-1 line is still printed first
    assert stdout.startswith("wrote ") and "flux" in stdout.splitlines()[0]


def test_two_counter_rotating_vortices_and_surface_highest_at_centre(run):
    """N2 < 0: exactly two vortices (regions above 1 % of max|ψ|, the definition of docs §1;
    weaker corner cells are listed apart as weak cells), opposite strengths, mirror-image
    centres; the surface is highest at the centre; zero net cross flux to round-off (relative
    to max|w| · area)."""
    ds, _, _ = run
    strength = ds["vortex_strength"].values
    psi_max = np.abs(ds["stream_function"].values).max()
    assert strength.size == 2
    (left, right), (z_left, z_right) = strength, ds["vortex_z"].values
    assert left * right < 0 and z_left < 0 < z_right
    assert left < 0  # clockwise on the left (inward at the surface, down at the centre line):
    # ψ < 0 in the convention w = ∂ψ/∂y of docs/theory/model.md
    assert abs(left + right) <= 1e-8 * abs(left)
    assert abs(z_left + z_right) <= 1e-9 * abs(z_left)
    assert max(abs(left), abs(right)) == pytest.approx(psi_max, rel=1e-12)
    h = ds["surface_deflection"].values
    assert np.argmax(h) == h.size // 2 and ds.attrs["surface_deflection_centre_minus_edge_m"] > 0
    area = float(ds["area"])
    assert abs(ds.attrs["secondary_net_cross_flux_m3_s"]) <= 1e-10 * np.abs(ds["w"]).max() * area


def test_command_delivers_the_library_solution(run):
    """The NetCDF equals the library called directly on the same problem (every key reaches the
    solver): solve_section + solve_secondary + secondary_dataset."""
    import tomllib

    from camber.section.config import SectionConfig
    from camber.section.secondary import secondary_dataset, solve_secondary
    from camber.section.solver import SolverOptions, solve_section

    ds, _, _ = run
    cfg = SectionConfig.model_validate(tomllib.loads(CONFIG))
    base = solve_section(cfg.problem(), cfg.grid.nz, cfg.grid.ny, SolverOptions(verbose=False))
    direct = secondary_dataset(base, solve_secondary(base))
    for name in ("stream_function", "surface_deflection", "vortex_strength", "w"):
        np.testing.assert_allclose(ds[name].values, direct[name].values, rtol=1e-9,
                                   atol=1e-9 * np.abs(direct[name].values).max())


def test_figure_is_png_and_states_its_exaggeration(run):
    """The PNG records the exaggeration factor (text chunk), the same number as the Dataset
    attribute and the printed one; it brings the largest deflection to 10 % of the depth
    within the 2-significant-digit rounding (≤ 5 %), unless clamped at 1 (true scale)."""
    from PIL import Image

    from camber.plotting.section import EXAGGERATION_KEY

    ds, stdout, png = run
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with Image.open(png) as image:
        stored = float(image.text[EXAGGERATION_KEY])
        assert image.size[0] > 800 and image.size[1] > 800
    printed = float(re.search(r"surface deflection drawn x" + NUMBER, stdout).group(1))
    assert stored == printed == ds.attrs["plot_surface_deflection_exaggeration"]
    depth = float(np.ptp(ds["y"].values))
    drawn = stored * np.abs(ds["surface_deflection"].values).max() / depth
    assert stored > 1  # max|δh| is 1.5 % of the depth here: really exaggerated
    assert 0.1 * 0.95 <= drawn <= 0.1 * 1.05


def test_toml_table_turns_it_on_and_zero_n2_gives_no_secondary_flow(tmp_path):
    """``[secondary] enabled = true`` without the flag; N2 = 0: S ≡ 0, so v = w = 0, δh = 0
    exactly, no vortex, and the figure says the surface is flat (no factor recorded)."""
    from PIL import Image

    from camber.plotting.section import EXAGGERATION_KEY

    text = CONFIG.replace("n2 = -0.02", "n2 = 0.0").replace("nz = 32\nny = 8", "nz = 16\nny = 4")
    cfg = tmp_path / "c.toml"
    cfg.write_text(text + "[secondary]\nenabled = true\n")
    out, png = tmp_path / "s.nc", tmp_path / "s.png"
    code, stdout, stderr = _run(["section", str(cfg), "--out", str(out), "--plot", str(png),
                                 "--quiet"])
    assert code == 0, stderr
    ds = xr.load_dataset(out, engine="h5netcdf")
    assert np.abs(ds["v"]).max() == 0 and np.abs(ds["w"]).max() == 0
    assert np.abs(ds["surface_deflection"]).max() == 0 and ds.sizes["vortex"] == 0
    assert "secondary flow: 0 vortices" in stdout and "= 0 mm (flat)" in stdout
    assert "plot_surface_deflection_exaggeration" not in ds.attrs
    with Image.open(png) as image:
        assert EXAGGERATION_KEY not in image.text


def test_without_secondary_the_part1_dataset_is_written(tmp_path):
    """No flag and no table (or ``enabled = false``): part 1 only, nothing of part 2 printed."""
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.replace("nz = 32\nny = 8", "nz = 16\nny = 4")
                   + "[secondary]\nenabled = false\n")
    out = tmp_path / "s.nc"
    code, stdout, _ = _run(["section", str(cfg), "--out", str(out), "--quiet"])
    assert code == 0 and "secondary flow" not in stdout
    ds = xr.load_dataset(out, engine="h5netcdf")
    assert "stream_function" not in ds and "u" in ds


@pytest.mark.parametrize("extra, flag, field", [
    ("[secondary]\nenable = true\n", [], "secondary.enable"),
    ("[secondary]\nenabled = \"yes\"\n", [], "secondary.enabled"),
    ("[secondary]\nenabled = 1\n", ["--secondary"], "secondary.enabled"),
    ("", ["--secondary"], "geometry.wall_friction"),
    ("[secondary]\nenabled = true\n", [], "geometry.wall_friction"),
    ("", ["--secondary"], "grid.nz"),
])
def test_bad_input_names_the_field_exit_2_nothing_left(tmp_path, extra, flag, field):
    text = CONFIG + extra
    if field == "geometry.wall_friction":  # Coulomb side walls: no secondary flow for them
        text = text.replace('shape = "parabola"\nwidth = "200 mm"',
                            'shape = "rectangle"\nwidth = "50 mm"\nwall_friction = 0.3')
    if field == "grid.nz":  # the secondary-flow pressure needs even counts: refused before part 1
        text = text.replace("nz = 32", "nz = 33")
    cfg = tmp_path / "c.toml"
    cfg.write_text(text)
    out, png = tmp_path / "s.nc", tmp_path / "s.png"
    code, stdout, stderr = _run(["section", str(cfg), "--out", str(out), "--plot", str(png),
                                 "--quiet", *flag])
    assert code == 2
    assert field in stderr and stderr.count("\n") == 1
    if field == "geometry.wall_friction":  # the error says what asked for the secondary flow
        assert ("--secondary" if flag else "secondary.enabled") in stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.toml"]


def test_plot_and_out_must_differ(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG)
    out = tmp_path / "s.nc"
    code, _, stderr = _run(["section", str(cfg), "--out", str(out), "--plot", str(out),
                            "--secondary", "--quiet"])
    assert code == 2 and "--plot" in stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.toml"]


@pytest.mark.parametrize("existing", ["s.nc", "s.png"])
def test_refuses_to_overwrite_without_force(tmp_path, existing):
    """Either output existing: exit 2 before any work, that file kept, the other not created;
    with --force both are replaced."""
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.replace("nz = 32\nny = 8", "nz = 16\nny = 4"))
    out, png = tmp_path / "s.nc", tmp_path / "s.png"
    (tmp_path / existing).write_text("keep")
    argv = ["section", str(cfg), "--out", str(out), "--plot", str(png), "--secondary", "--quiet"]
    code, _, stderr = _run(argv)
    assert code == 2 and "--force" in stderr
    assert (tmp_path / existing).read_text() == "keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["c.toml", existing])
    code, _, stderr = _run([*argv, "--force"])
    assert code == 0, stderr
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert "stream_function" in xr.load_dataset(out, engine="h5netcdf")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.toml", "s.nc", "s.png"]


def test_help_documents_the_flag_and_the_table():
    code, stdout, _ = _run(["section", "--help"])
    assert code == 0
    text = " ".join(stdout.split())
    assert "--secondary" in text and "[secondary] enabled = true" in text
    assert "docs/numerics/section_cli.md" in text


def test_console_script_exit_status_for_coulomb_walls(tmp_path):
    """The installed ``camber`` script: --secondary with Coulomb side walls exits 2 with the
    field named on stderr and writes nothing."""
    import subprocess
    import sys

    text = CONFIG.replace('shape = "parabola"\nwidth = "200 mm"',
                          'shape = "rectangle"\nwidth = "50 mm"\nwall_friction = 0.3')
    cfg = tmp_path / "c.toml"
    cfg.write_text(text)
    script = Path(sys.executable).parent / "camber"
    run = subprocess.run([str(script), "section", str(cfg), "--out", str(tmp_path / "x.nc"),
                          "--plot", str(tmp_path / "x.png"), "--secondary"],
                         capture_output=True, text=True)
    assert run.returncode == 2 and "geometry.wall_friction" in run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.toml"]
