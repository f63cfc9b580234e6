"""The hostile-input table: one row per malformed input, for every command of camber.

Each :class:`Hostile` row gives the command line (``{d}`` is the case's own empty folder), the
files to create there first (text, bytes, or a function returning them, called when the row
runs), the exit status expected and a fragment the one
error line must contain — the field as the user wrote it. ``tests/hostile/test_refusals.py``
runs every row and checks, for all of them: exactly one line on stderr, starting
``camber: error:``, nothing on stdout, no file created, and every file that was there before
byte-identical afterwards.

A row that camber does not yet pass carries ``xfail`` (the reason); it is run as a strict
expected failure, so that fixing it turns the suite red until the mark is removed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

from tests.hostile import inputs as I  # noqa: N812

BAD_PROFILES = Path(__file__).resolve().parents[1] / "data" / "bad"
UNWRITABLE = "/proc/camber-hostile"  # a folder no process can create files in (even root)


@dataclass(frozen=True)
class Hostile:
    """One hostile input and the refusal it must get."""

    id: str
    argv: tuple[str, ...]
    message: str
    files: dict[str, str | bytes | Callable[[], bytes]] = field(default_factory=dict)
    exit: int = 2
    xfail: str | None = None
    isolate: bool = False  # run in a subprocess with a timeout (a hang would stop pytest)

    def command(self) -> str:
        return self.argv[0]


CASES: list[Hostile] = []


def case(id, argv, message, files=None, exit=2, xfail=None, isolate=False):  # noqa: A002
    CASES.append(Hostile(id, tuple(argv), message, dict(files or {}), exit, xfail, isolate))


# ================================================================================ camber predict
V = "{d}/v.csv"
OUT = "{d}/p.nc"


def predict(id, argv_extra=(), message="", csv=I.VELOCITY_CSV, base=I.PREDICT, out=OUT,  # noqa: A002
            files=None, **kw):
    f = {"v.csv": csv} if csv is not None else {}
    f.update(files or {})
    argv = ["predict", V, *base, *argv_extra]
    if out is not None:
        argv += ["--out", out]
    case(f"predict/{id}", argv, message, f, **kw)


def with_cell(k: int, column: int, value: str) -> list[str]:
    """The valid profile's rows with cell ``column`` of row ``k`` replaced by ``value``."""
    rows = [r.split(",") for r in I.VELOCITY_ROWS]
    rows[k][column] = value
    return [",".join(r) for r in rows]


def predict_header(id, header, message, rows=None, **kw):  # noqa: A002
    predict(id, message=message, csv=I.velocity_csv(header, rows), **kw)


def predict_rows(id, rows, message, header="z [mm],U [mm/s]", **kw):  # noqa: A002
    predict(id, message=message, csv=I.velocity_csv(header, rows), **kw)


case("predict/missing-file", ["predict", "{d}/nope.csv", *I.PREDICT, "--out", OUT], "nope.csv")
case("predict/directory-as-file", ["predict", "{d}/vdir", *I.PREDICT, "--out", OUT], "vdir",
     {"vdir/keep.txt": "x"})
predict("not-utf8", message="UTF-8", csv=I.NOT_UTF8 + b"z [mm],U [mm/s]\n1,2\n")
predict("empty-file", message="header", csv="")
predict("only-comments", message="header", csv="# source: nothing else\n")
predict_header("header-only", "z [mm],U [mm/s]", "v.csv, line 2", rows=[])
predict_header("column-without-unit", "z,U [mm/s]", "z")
predict_header("missing-U", "z [mm],H [mm]", "column U",
               rows=[r.split(",")[0] + ",8.0" for r in I.VELOCITY_ROWS])
predict_header("missing-z", "x [mm],U [mm/s]", "column z")
predict_header("unknown-unit", "z [mm],U [blargs/s]", "U [blargs/s]")
predict_header("U-in-length", "z [mm],U [mm]", "U [mm]")
predict_header("z-in-speed", "z [mm/s],U [mm/s]", "z [mm/s]")
predict_header("z-offset-unit", "z [degC],U [mm/s]", "z [degC]")
predict_header("bad-header-cell", "z [mm],U [mm/s] extra", "U [mm/s] extra")
predict_header("unbalanced-bracket", "z [mm,U [mm/s]", "z [mm")
predict_header("duplicate-z-column", "z [mm],U [mm/s],z [m]",
               "got 'z [m]'; allowed: each column once",
               rows=[f"{r},{float(r.split(',')[0]) / 1000:.6f}" for r in I.VELOCITY_ROWS])
predict_header("duplicate-U-column", "z [mm],U [mm/s],U [m/s]", "also column 2, 'U [mm/s]'",
               rows=[f"{r},{float(r.split(',')[1]) / 1000:.6f}" for r in I.VELOCITY_ROWS])
predict_rows("non-numeric-cell", with_cell(5, 1, "abc"), "abc")
predict_rows("nan-cell", with_cell(5, 1, "nan"), "nan")
predict_rows("inf-cell", with_cell(5, 0, "inf"), "inf")
predict_rows("short-row", I.VELOCITY_ROWS[:5] + ["1.0"] + I.VELOCITY_ROWS[6:], "line 8")
predict_rows("two-points", I.VELOCITY_ROWS[:2], "U")
predict_rows("negative-U", with_cell(5, 1, "-20"), "U")
predict_rows("negative-U-column-as-written", with_cell(5, 1, "-20"), "U [mm/s] (")
predict_rows("negative-U-as-written", with_cell(5, 1, "-20"), "v.csv, line 8): got '-20'")
predict_rows("repeated-z", I.VELOCITY_ROWS[:5] + [I.VELOCITY_ROWS[4]] + I.VELOCITY_ROWS[6:], "z")
predict_rows("all-U-zero", [r.split(",")[0] + ",0" for r in I.VELOCITY_ROWS], "U")
predict_rows("huge-number", with_cell(5, 1, "1e400"), "1e400")
predict_rows("two-runs-no-run-option", [f"A,{r}" for r in I.VELOCITY_ROWS]
             + [f"B,{r}" for r in I.VELOCITY_ROWS], "--run", header="run,z [mm],U [mm/s]")
predict("unknown-run", ["--run", "C"], "--run",
        csv=I.velocity_csv("run,z [mm],U [mm/s]", [f"A,{r}" for r in I.VELOCITY_ROWS]))
predict("run-without-run-column", ["--run", "A"], "--run")
predict_rows("negative-H-column", [r + ",-8" for r in I.VELOCITY_ROWS], "H",
             header="z [mm],U [mm/s],H [mm]", base=[a for a in I.PREDICT if a not in
                                                    ("--height", "8mm")])
for label, slope, fragment in [
        ("slope-no-unit", "32", "--slope"), ("slope-zero", "0deg", "--slope"),
        ("slope-90", "90deg", "--slope"), ("slope-negative", "-5deg", "--slope"),
        ("slope-text", "steep", "steep"), ("slope-length", "32 m", "32 m"),
        ("slope-nan", "nan deg", "--slope"), ("slope-empty", "", "--slope")]:
    base = list(I.PREDICT)
    base[base.index("--slope") + 1] = slope
    predict(label, message=fragment, base=base)
_tower = list(I.PREDICT)
_tower[_tower.index("--slope") + 1] = "9**9**9 deg"
predict("slope-power-tower", message="--slope", base=_tower)
_expr = list(I.PREDICT)
_expr[_expr.index("--slope") + 1] = "(30+2) deg"
predict("slope-expression", message="--slope", base=_expr)
for label, height, fragment in [("height-negative", "-8mm", "--height"),
                                ("height-no-unit", "8", "--height"),
                                ("height-time", "8 s", "8 s"), ("height-zero", "0 mm", "--height")]:
    base = list(I.PREDICT)
    base[base.index("--height") + 1] = height
    predict(label, message=fragment, base=base)
predict("height-and-H-column", message="--height",
        csv=I.velocity_csv("z [mm],U [mm/s],H [mm]", [r + ",8" for r in I.VELOCITY_ROWS]))
predict("no-height", message="--height", base=[a for a in I.PREDICT if a not in ("--height",
                                                                                  "8mm")])
predict("profile-unknown", ["--profile", "plug"], "--profile",
        base=[a for a in I.PREDICT if a not in ("--alpha", "1")])
predict("profile-and-alpha", ["--profile", "bagnold"], "--profile")
predict("out-exists", message="--out", files={"p.nc": b"an earlier result"})
predict("out-is-directory", message="--out", out="{d}/outdir", files={"outdir/keep": "x"})
predict("out-folder-missing", message="--out", out="{d}/no/such/p.nc")
predict("out-unwritable", message="--out", out=UNWRITABLE + ".nc")
predict("plot-same-as-out", ["--plot", OUT], "--plot")
predict("plot-exists", ["--plot", "{d}/p.png"], "--plot", files={"p.png": b"old figure"})
predict("plot-folder-missing", ["--plot", "{d}/no/p.png"], "--plot")
predict("plot-unwritable", ["--plot", UNWRITABLE + ".png"], "--plot")
for label, option, value, fragment in [
        ("alpha-zero", "--alpha", "0", "alpha"), ("alpha-negative", "--alpha", "-1", "alpha"),
        ("alpha-nan", "--alpha", "nan", "alpha"), ("mu-negative", "--mu", "-0.5", "mu"),
        ("smoothing-negative", "--smoothing", "-1", "smoothing"),
        ("n-s-one", "--n-s", "1", "n_s"), ("n-z-two", "--n-z", "2", "n_z"),
        ("n2-nan", "--n2", "nan", "n2"), ("n2-inf", "--n2", "inf", "n2")]:
    base = list(I.PREDICT)
    if option in base:
        base[base.index(option) + 1] = value
        predict(label, message=fragment, base=base)
    else:
        predict(label, [option, value], fragment)
predict("n2-not-a-number", message="--n2",
        base=["--n2", "minus", *I.PREDICT[2:]])
predict("unknown-option", ["--colour", "red"], "--colour")

# ================================================================================ camber fit
D = "{d}/data.csv"
FOUT = "{d}/fit"


def fit(id, extra=(), message="", csv=I.FIT_CSV, out=FOUT, files=None, **kw):  # noqa: A002
    f = {"data.csv": csv} if csv is not None else {}
    f.update(files or {})
    case(f"fit/{id}", ["fit", D, "--bootstrap", "0", "--out", out, *extra], message, f, **kw)


#: the profile-data corpus (also read by tests/experiments): file -> the field the error names
_CORPUS = {
    "missing_column.csv": "header", "unknown_column.csv": "header",
    "unparseable_unit.csv": "H [", "wrong_dimension_speed_in_mm.csv": "U [",
    "nan_value.csv": "H [mm]", "inf_value.csv": "U [mm/s]", "duplicate_run_z.csv": "(run, z)",
    "negative_H.csv": "H", "negative_U.csv": "U", "too_few_points_in_run.csv": "run",
    "non_numeric_cell.csv": "z [mm]", "missing_source.csv": "# source",
    "empty_source.csv": "# source", "no_header.csv": "header", "empty.csv": "header",
    "column_without_unit.csv": "z", "ragged_row.csv": "row",
    "metadata_wrong_dimension.csv": "# slope", "slope_out_of_range.csv": "# slope",
    "duplicate_column.csv": "header", "inconsistent_flow_rate.csv": "flow_rate",
    "metadata_without_colon.csv": "metadata", "zero_sigma.csv": "sigma_H",
    "duplicate_metadata_key.csv": "# slope", "run_label_with_unit.csv": "run [",
    "empty_run_label.csv": "run", "not_utf8.csv": "UTF-8", "corrupt_netcdf.nc": "NetCDF",
}
for name, fragment in _CORPUS.items():
    data = (BAD_PROFILES / name).read_bytes()
    case(f"fit/corpus-{name}", ["fit", "{d}/" + name, "--bootstrap", "0", "--out", FOUT],
         fragment, {name: data})
case("fit/missing-file", ["fit", "{d}/nope.csv", "--out", FOUT], "nope.csv")
case("fit/directory-as-file", ["fit", "{d}/ddir", "--out", FOUT], "ddir", {"ddir/x": "x"})
fit("U-without-spread", message="run Q31", csv=I.fit_csv(rows=I.fit_rows(constant_u=True)))
fit("slope-metadata-no-unit", message="# slope",
    csv=I.fit_csv(preamble="# source: synthetic\n# slope: 32\n"))
fit("slope-metadata-out-of-range", message="95 deg",
    csv=I.fit_csv(preamble="# source: synthetic\n# slope: 95 deg\n"))
fit("slope-metadata-expression", message="# slope",
    csv=I.fit_csv(preamble="# source: synthetic\n# slope: (30+2) deg\n"))
fit("grain-diameter-negative", message="# grain_diameter",
    csv=I.fit_csv(preamble="# source: synthetic\n# grain_diameter: -0.45 mm\n"))
fit("metadata-power-tower", message="# slope",
    csv=I.fit_csv(preamble="# source: synthetic\n# slope: 9**9**9 deg\n"))
for label, extra, fragment in [
        ("model-unknown", ["--model", "cubic"], "--model"),
        ("bootstrap-negative", ["--bootstrap", "-1"], "--bootstrap"),
        ("alpha-zero", ["--alpha", "0"], "--alpha"),
        ("alpha-negative", ["--alpha", "-2"], "--alpha"),
        ("mask-threshold-zero", ["--mask-threshold", "0"], "--mask-threshold"),
        ("mask-threshold-negative", ["--mask-threshold", "-0.3"], "--mask-threshold"),
        ("sigma-h-text", ["--sigma-h", "small"], "--sigma-h"),
        ("sigma-h-negative", ["--sigma-h", "-0.1 mm"], "--sigma-h"),
        ("sigma-h-time", ["--sigma-h", "0.1 s"], "--sigma-h"),
        ("sigma-h-no-unit", ["--sigma-h", "0.1"], "--sigma-h"),
        ("sigma-u-length", ["--sigma-u", "0.3 mm"], "--sigma-u"),
        ("sigma-u-zero", ["--sigma-u", "0 mm/s"], "--sigma-u"),
        ("n2-range-text", ["--n2-range", "low,high"], "--n2-range"),
        ("n2-range-three", ["--n2-range", "-0.3,-0.2,0"], "--n2-range"),
        ("n2-range-reversed", ["--n2-range", "0,-0.2"], "--n2-range"),
        ("n2-range-nan", ["--n2-range", "nan,0"], "--n2-range"),
        ("profile-unknown", ["--profile", "plug"], "--profile")]:
    fit(label, extra, fragment)
fit("out-is-file", message="--out", out="{d}/fitfile", files={"fitfile": b"a file"})
fit("fit-json-exists", message="fit.json", files={"fit/fit.json": b"{}"})
for png in ("profiles.png", "collapse.png", "shear_ratio.png"):
    fit(f"{png}-exists", message=png, files={f"fit/{png}": b"an earlier figure"})
fit("out-unwritable", message="--out", out=UNWRITABLE)
fit("out-parent-is-file", message="--out", out="{d}/afile/fit", files={"afile": b"x"})
fit("unknown-option", ["--colour", "red"], "--colour")

# ================================================================================ camber channel
COUT = "{d}/c.nc"
CHANNEL = ["--flux", "75g/s", "--slope", "22.5deg", "--nodes", "40"]


def channel(id, replace_=None, extra=(), message="", out=COUT, files=None, **kw):  # noqa: A002
    argv = list(CHANNEL)
    for option, value in (replace_ or {}).items():
        argv[argv.index(option) + 1] = value
    case(f"channel/{id}", ["channel", *argv, *extra, "--out", out], message, files, **kw)


for label, value, fragment in [
        ("flux-no-unit", "75", "--flux"), ("flux-negative", "-75 g/s", "--flux"),
        ("flux-zero", "0 g/s", "--flux"), ("flux-length", "75 m", "75 m"),
        ("flux-text", "lots", "lots"), ("flux-nan", "nan g/s", "--flux"),
        ("flux-inf", "inf g/s", "--flux"), ("flux-volume", "75 l/s", "--flux"),
        ("flux-empty", "", "--flux")]:
    channel(label, {"--flux": value}, message=fragment)
channel("flux-power-tower", {"--flux": "9**9**9 g/s"}, message="--flux")
for label, value, fragment in [
        ("slope-no-unit", "22.5", "--slope"), ("slope-length", "22.5 m", "--slope"),
        ("slope-text", "gentle", "gentle")]:
    channel(label, {"--slope": value}, message=fragment)
for label, value in [("slope-negative", "-22.5 deg"), ("slope-zero", "0 deg"),
                     ("slope-vertical", "90 deg"), ("slope-above-zeta2", "40 deg")]:
    channel(label, {"--slope": value}, message="--slope")
channel("material-unknown", extra=["--material", "unobtainium"], message="unobtainium")
_GLASS = (Path(__file__).resolve().parents[2] / "src" / "camber" / "data" / "materials"
          / "glass-beads.toml").read_text(encoding="utf-8")
for table in ("friction", "volume_fraction"):  # a TOML list where a law's name belongs
    text = _GLASS.replace(f"[{table}]\nlaw = ", f"[{table}]\nlaw = [] # ", 1)
    assert text != _GLASS
    channel(f"material-{table}-law-list", extra=["--material", "{d}/m.toml"],
            message=f"{table}.law", files={"m.toml": text})
channel("nodes-too-few", {"--nodes": "3"}, message="--nodes")
channel("start-angle-text", extra=["--start-angle", "steep"], message="--start-angle")
channel("start-angle-length", extra=["--start-angle", "22 mm"], message="--start-angle")
channel("kappa-negative", extra=["--kappa", "-1e-3"], message="kappa")
channel("beta-star-negative", extra=["--beta-star", "-0.1"], message="beta")
channel("lateral-factor-negative", extra=["--lateral-factor", "-1"], message="lateral")
channel("flux-negative-as-written", {"--flux": "-75 g/s"}, message="--flux: got '-75 g/s'")
channel("n2-positive", extra=["--n2", "0.5"], message="n2")
channel("n2-nan", extra=["--n2", "nan"], message="n2")
channel("out-exists", message="--out", files={"c.nc": b"earlier"})
channel("out-is-directory", message="--out", out="{d}/cdir", files={"cdir/x": "x"})
channel("out-folder-missing", message="--out", out="{d}/no/c.nc")
channel("out-unwritable", message="--out", out=UNWRITABLE + ".nc")
channel("plot-exists", extra=["--plot", "{d}/c.png"], message="--plot",
        files={"c.png": b"old"})
channel("curves-exists", extra=["--curves", "{d}/k.png"], message="--curves",
        files={"k.png": b"old"})
channel("plot-same-as-out", extra=["--plot", COUT], message="--plot")
channel("unknown-option", extra=["--colour", "red"], message="--colour")

# ================================================================================ camber section
S = "{d}/s.toml"
SOUT = "{d}/s.nc"


def section(id, toml=I.SECTION_TOML, message="", extra=(), out=SOUT, files=None, **kw):  # noqa: A002
    f = {"s.toml": toml} if toml is not None else {}
    f.update(files or {})
    case(f"section/{id}", ["section", S, "--out", out, "--quiet", *extra], message, f, **kw)


def section_edit(id, old, new, message, base=I.SECTION_TOML, **kw):  # noqa: A002
    section(id, I.replace(base, old, new), message, **kw)


case("section/missing-config", ["section", "{d}/nope.toml", "--out", SOUT], "nope.toml")
case("section/directory-as-config", ["section", "{d}/cdir", "--out", SOUT], "cdir",
     {"cdir/x": "x"})
section("not-utf8", I.NOT_UTF8 + I.SECTION_TOML.encode(), "UTF-8")
section("invalid-toml", "[geometry\nshape = 1\n", "TOML")
section("empty-config", "", "geometry")
section("unknown-table", I.SECTION_TOML + "[physics]\nx = 1\n", "physics")
section_edit("unknown-key", 'shape = "rectangle"', 'shape = "rectangle"\ncolour = "red"',
             "geometry.colour")
section_edit("missing-slope", 'slope = "25 deg"', 'gravity = "9.81 m/s^2"', "flow.slope")
section_edit("shape-unknown", '"rectangle"', '"hexagon"', "geometry.shape")
section_edit("width-negative", '"50 mm"', '"-50 mm"', "geometry.width: got '-50 mm'")
#: one value of the valid config replaced: (field, its value there, {label: the bad value})
for name, valid, bad in [
        ("geometry.width", '"50 mm"', {
            "zero": '"0 mm"', "no-unit": '"50"', "number": "50", "mass": '"50 kg"',
            "text": '"wide"', "nan": '"nan mm"', "expression": '"(25+25) mm"',
            "power-tower": '"9**9**9 mm"'}),
        ("flow.slope", '"25 deg"', {
            "no-unit": '"25"', "zero": '"0 deg"', "vertical": '"90 deg"', "length": '"25 m"'})]:
    for label, value in bad.items():
        section_edit(f"{name.rpartition('.')[2]}-{label}", valid, value, name)
section_edit("depth-negative", '"10 mm"', '"-10 mm"', "geometry.depth: got '-10 mm'")
section_edit("gravity-negative", 'slope = "25 deg"', 'slope = "25 deg"\ngravity = "-9.81 m/s^2"',
             "flow.gravity")
section_edit("gravity-length", 'slope = "25 deg"', 'slope = "25 deg"\ngravity = "9.81 m"',
             "flow.gravity")
section_edit("law-unknown", '"newtonian"', '"bingham"', "rheology.law")
section_edit("law-unknown-allowed", '"newtonian"', '"bingham"', "allowed: one of 'newtonian'")
section_edit("nz-float-allowed", "nz = 8", "nz = 8.5", "got 8.5; allowed: an integer")
section_edit("viscosity-missing", 'viscosity = "1 Pa s"\n', "", "rheology.viscosity")
section_edit("viscosity-negative", '"1 Pa s"', '"-1 Pa s"', "rheology.viscosity")
section_edit("viscosity-length", '"1 Pa s"', '"1 m"', "rheology.viscosity")
section_edit("density-negative", '"1000 kg/m^3"', '"-1000 kg/m^3"', "rheology.density")
section_edit("density-weight", '"1000 kg/m^3"', '"1000 kg"', "rheology.density")
section_edit("nz-string", "nz = 8", 'nz = "8"', "grid.nz")
section_edit("nz-one", "nz = 8", "nz = 1", "grid.nz")
section_edit("nz-float", "nz = 8", "nz = 8.5", "grid.nz")
section_edit("nz-bool", "nz = 8", "nz = true", "grid.nz")
section_edit("ny-negative", "ny = 4", "ny = -3", "grid.ny")
section_edit("grid-enormous", "nz = 8\nny = 4", "nz = 100000\nny = 100000", "grid",
             isolate=True)
section_edit("grid-missing", "[grid]\nnz = 8\nny = 4\n", "", "grid")
section("tolerance-negative", I.SECTION_TOML + "[solver]\ntolerance = -1e-10\n",
        "solver.tolerance")
section("tolerance-text", I.SECTION_TOML + '[solver]\ntolerance = "tight"\n', "solver.tolerance")
section("linear-solver-unknown", I.SECTION_TOML + '[solver]\nlinear_solver = "cg"\n',
        "solver.linear_solver")
section("max-iterations-zero", I.SECTION_TOML + "[solver]\nmax_iterations = 0\n",
        "solver.max_iterations")
section("newton-unknown", I.SECTION_TOML + '[solver]\nnewton = "broyden"\n', "solver.newton")
section("secondary-enabled-text", I.SECTION_TOML + '[secondary]\nenabled = "yes"\n',
        "secondary.enabled")
section("secondary-unknown-key", I.SECTION_TOML + "[secondary]\norder = 2\n", "secondary.order")
section_edit("wall-friction-semicircle", 'shape = "rectangle"\nwidth = "50 mm"\n',
             'shape = "semicircle"\nwall_friction = 0.3\n', "geometry.wall_friction")
section_edit("wall-friction-negative", 'shape = "rectangle"',
             'shape = "rectangle"\nwall_friction = -0.3', "geometry.wall_friction")
section_edit("secondary-with-wall-friction", 'shape = "rectangle"',
             'shape = "rectangle"\nwall_friction = 0.3', "geometry.wall_friction",
             extra=["--secondary"])
section_edit("secondary-odd-cells", "nz = 8", "nz = 9", "grid.nz", extra=["--secondary"])
section_edit("tabulated-without-lists", 'shape = "rectangle"', 'shape = "tabulated"',
             "geometry.z")
section_edit("tabulated-unequal-lists", 'shape = "rectangle"\nwidth = "50 mm"\ndepth = "10 mm"',
             'shape = "tabulated"\nz = ["-25 mm", "0 mm", "25 mm"]\n'
             'bed_depth = ["0 mm", "10 mm"]', "geometry")
section_edit("tabulated-z-not-increasing",
             'shape = "rectangle"\nwidth = "50 mm"\ndepth = "10 mm"',
             'shape = "tabulated"\nz = ["-25 mm", "10 mm", "0 mm", "25 mm"]\n'
             'bed_depth = ["0 mm", "5 mm", "5 mm", "0 mm"]', "geometry.z")
section_edit("tabulated-z-no-unit", 'shape = "rectangle"\nwidth = "50 mm"\ndepth = "10 mm"',
             'shape = "tabulated"\nz = ["-25", "0 mm", "25 mm"]\n'
             'bed_depth = ["0 mm", "10 mm", "0 mm"]', "geometry.z[0]")
M = I.SECTION_MU_I_TOML
section_edit("mu-s-missing", "mu_s = 0.3819\n", "", "rheology.mu_s", base=M)
section_edit("mu-s-above-mu-2", "mu_s = 0.3819", "mu_s = 0.7", "mu_s = 0.7", base=M)
section_edit("i-0-negative", "i_0 = 0.279", "i_0 = -0.279", "rheology.i_0", base=M)
section_edit("grain-diameter-negative", '"0.53 mm"', '"-0.53 mm"', "rheology.grain_diameter",
             base=M)
section_edit("n1-with-mu-i", "i_0 = 0.279", "i_0 = 0.279\nn1 = -0.1", "rheology.n1", base=M)
section_edit("regularisation-negative", "i_0 = 0.279",
             'i_0 = 0.279\nshear_rate_regularisation = "-1 1/s"',
             "rheology.shear_rate_regularisation", base=M)
section_edit("above-mu-2", '"25 deg"', '"40 deg"', "flow.slope", base=M)
section_edit("above-mu-2-semicircle", 'shape = "rectangle"\nwidth = "50 mm"',
             'shape = "semicircle"', "mu_2", base=M.replace('"25 deg"', '"45 deg"'))
section_edit("n2-too-large", 'law = "mu_i"', 'law = "granular_second_order"\nn2 = 0.9',
             "rheology.n2", base=M)
section_edit("n2-not-finite", 'law = "mu_i"', 'law = "granular_second_order"\nn2 = nan',
             "rheology.n2", base=M)
section("out-exists", message="--out", files={"s.nc": b"earlier"})
section("out-is-directory", message="--out", out="{d}/odir", files={"odir/x": "x"})
section("out-folder-missing", message="--out", out="{d}/no/s.nc")
section("out-unwritable", message="--out", out=UNWRITABLE + ".nc")
section("plot-same-as-out", message="--plot", extra=["--plot", SOUT])
section("plot-exists", message="--plot", extra=["--plot", "{d}/s.png"], files={"s.png": b"o"})
section("plot-unwritable", message="--plot", extra=["--plot", UNWRITABLE + ".png"])
section("unknown-option", message="--colour", extra=["--colour", "red"])

# ================================================================================ camber sweep
SP = "{d}/spec.toml"
SW = "{d}/res"


def sweep(id, toml=I.SWEEP_TOML, message="", extra=(), out=SW, files=None, **kw):  # noqa: A002
    f = {"spec.toml": toml} if toml is not None else {}
    f.update(files or {})
    case(f"sweep/{id}", ["sweep", SP, "--out", out, "--quiet", "--workers", "1", *extra],
         message, f, **kw)


def sweep_edit(id, old, new, message, base=I.SWEEP_TOML, **kw):  # noqa: A002
    sweep(id, I.replace(base, old, new), message, **kw)


case("sweep/missing-spec", ["sweep", "{d}/nope.toml", "--out", SW], "nope.toml")
case("sweep/directory-as-spec", ["sweep", "{d}/sdir", "--out", SW], "sdir", {"sdir/x": "x"})
sweep("not-utf8", I.NOT_UTF8 + I.SWEEP_TOML.encode(), "UTF-8")
sweep("invalid-toml", "model = \n", "TOML")
sweep("empty-spec", "", "model")
sweep("unknown-top-level", I.SWEEP_TOML.replace("[base]", "colour = 1\n[base]"), "colour")
sweep_edit("model-unknown", '"thin-layer"', '"thick-layer"', "thick-layer")
sweep_edit("model-colon-only", '"thin-layer"', '":x"', ":x")
sweep_edit("model-relative", '"thin-layer"', '".x:y"', ".x:y")
sweep_edit("model-not-a-model", '"thin-layer"', '"os:path"', "os:path")
sweep_edit("model-missing-module", '"thin-layer"', '"no_such_module:MODEL"', "no_such_module")
sweep_edit("model-number", '"thin-layer"', "3", "model")
sweep_edit("description-number", '"hostile-input tests"', "3", "description")
sweep_edit("base-not-table", "[base]\nalpha = 1.0\n",
           "base = 3\n[base2]\nalpha = 1.0\n", "base")
sweep_edit("base-unknown-field", "alpha = 1.0", "alpha = 1.0\ncolour = 2", "base.colour")
sweep_edit("base-slope-no-unit", '"32 deg"', '"32"', "base.slope")
sweep_edit("base-slope-length", '"32 deg"', '"32 m"', "base.slope")
sweep_edit("base-slope-text", '"32 deg"', '"steep"', "base.slope")
sweep_edit("base-slope-power-tower", '"32 deg"', '"9**9**9 deg"', "base.slope")
sweep_edit("base-alpha-text", "alpha = 1.0", 'alpha = "one"', "base.alpha")
sweep_edit("base-alpha-string-number", "alpha = 1.0", 'alpha = "1.0"', "base.alpha")
sweep_edit("base-alpha-bool", "alpha = 1.0", "alpha = true", "base.alpha")
sweep_edit("base-n-s-string", "n_s = 9", 'n_s = "9"', "base.n_s")
sweep_edit("base-n-s-too-small", "n_s = 9", "n_s = 2", "base.n_s")
sweep_edit("half-width-negative", '"60 mm"', '"-60 mm"', "base.half_width")
sweep_edit("velocity-negative", '"0.12 m/s"', '"-0.12 m/s"', "base.surface_velocity")
SWEPT = "n2 = [-0.1, -0.05]"  # the [sweep] line of the valid spec
#: the [sweep] line replaced: {label: (the new line, the field named)}
for label, (line, name) in {
        "list-empty": ("n2 = []", "sweep.n2"), "list-repeated": ("n2 = [-0.1, -0.1]", "sweep.n2"),
        "sweep-scalar": ("n2 = -0.1", "sweep.n2"), "sweep-value-text": ('n2 = [-0.1, "x"]',
                                                                       "sweep.n2"),
        "sweep-unknown-field": ("colour = [1, 2]", "sweep.colour"),
        "range-steps-zero": ("n2 = {from = -0.2, to = 0, steps = 0}", "sweep.n2.steps"),
        "range-steps-text": ('n2 = {from = -0.2, to = 0, steps = "3"}', "sweep.n2.steps"),
        "range-steps-float": ("n2 = {from = -0.2, to = 0, steps = 2.5}", "sweep.n2.steps")}.items():
    sweep_edit(label, SWEPT, line, name)
sweep_edit("range-steps-enormous", "n2 = [-0.1, -0.05]",
           "n2 = {from = -0.2, to = 0, steps = 100000000}", "sweep.n2.steps", isolate=True)
sweep_edit("cases-enormous", "n2 = [-0.1, -0.05]",
           "n2 = {from = -0.2, to = 0, steps = 1000}\nslope = {from = \"28 deg\", to = "
           "\"34 deg\", steps = 1001}", "at most 1000000 cases", isolate=True)
sweep_edit("range-missing-to", "n2 = [-0.1, -0.05]", "n2 = {from = -0.2, steps = 3}",
           "sweep.n2.to")
sweep_edit("range-unknown-key", "n2 = [-0.1, -0.05]",
           "n2 = {from = -0.2, to = 0, steps = 3, step = 1}", "sweep.n2.step")
sweep_edit("range-scale-unknown", "n2 = [-0.1, -0.05]",
           'n2 = {from = -0.2, to = 0, steps = 3, scale = "cubic"}', "sweep.n2.scale")
sweep_edit("range-log-negative", "n2 = [-0.1, -0.05]",
           'n2 = {from = -0.2, to = -0.01, steps = 3, scale = "log"}', "sweep.n2.scale")
sweep_edit("range-mixed-dimensions", "n2 = [-0.1, -0.05]",
           'slope = {from = "30 deg", to = "1 m", steps = 3}', "sweep.slope")
sweep_edit("range-angle-length", "n2 = [-0.1, -0.05]",
           'slope = {from = "30 mm", to = "40 mm", steps = 3}', "sweep.slope")
sweep_edit("range-equal-ends", "n2 = [-0.1, -0.05]", "n2 = {from = -0.1, to = -0.1, steps = 3}",
           "sweep.n2")
sweep("zip-unequal", I.SWEEP_TOML + '[zip.run]\nsurface_velocity = ["0.1 m/s", "0.2 m/s"]\n'
      'centreline_height = ["8 mm"]\n', "zip.run")
sweep("zip-empty", I.SWEEP_TOML + "[zip.run]\n", "zip.run")
sweep("zip-name-clash", I.SWEEP_TOML + '[zip.n2]\nsurface_velocity = ["0.1 m/s"]\n', "zip.n2")
sweep("swept-twice", I.SWEEP_TOML + '[zip.run]\nn2 = [-0.2]\n', "zip.run.n2")
SS = I.SWEEP_SECTION_TOML
sweep_edit("section-nz-string", "nz = 8", 'nz = "8"', "base.grid.nz", base=SS)
sweep_edit("section-width-negative", '"50 mm"', '"-50 mm"', "base.geometry.width", base=SS)
sweep_edit("section-swept-width-negative", '"flow.slope" = ["23 deg", "25 deg"]',
           '"geometry.width" = ["50 mm", "-50 mm"]', "sweep.geometry.width", base=SS)
sweep_edit("section-law-unknown", 'law = "newtonian"', 'law = "bingham"',
           "base.rheology.law", base=SS)
sweep_edit("channel-material-unknown", "nodes = 40", 'nodes = 40\nmaterial = "unobtainium"',
           "unobtainium", base=I.SWEEP_CHANNEL_TOML)
sweep_edit("channel-flux-negative", '"75 g/s"', '"-75 g/s"', "base.mass_flux (",
           base=I.SWEEP_CHANNEL_TOML)
sweep_edit("channel-flux-negative-as-written", '"75 g/s"', '"-75 g/s"', "got '-75 g/s'",
           base=I.SWEEP_CHANNEL_TOML)
# a swept value outside what the model can use refuses the whole spec (not a failed case)
sweep_edit("swept-n2-above-one", "n2 = [-0.1, -0.05]", "n2 = [-0.1, -0.05, 0.2, 1.5]",
           "sweep.n2[3] (")
sweep_edit("swept-n2-above-one-value", "n2 = [-0.1, -0.05]", "n2 = [-0.1, 1.5]",
           "got 1.5; allowed: N2 < 1")
sweep_edit("swept-n2-range-above-one", "n2 = [-0.1, -0.05]",
           "n2 = {from = -0.5, to = 2.5, steps = 4}", "sweep.n2[2] (")
sweep_edit("swept-n2-names-the-spec", "n2 = [-0.1, -0.05]", "n2 = [-0.1, 1.5]", "spec.toml; case")
sweep("zip-n2-above-one", I.SWEEP_TOML.replace("n2 = [-0.1, -0.05]", "alpha = [1.0, 2.0]")
      .replace("[base]", "[base]\nn2 = -0.1") + "[zip.run]\nn2 = [-0.1, 1.5]\n"
      'centreline_height = ["6 mm", "8 mm"]\n', "zip.run.n2[1] (")
sweep_edit("channel-swept-n2-positive", "n2 = [-0.1, 0.0]", "n2 = [-0.1, 0.0, 0.5]",
           "sweep.n2[2] (", base=I.SWEEP_CHANNEL_TOML)
sweep_edit("channel-swept-flux-negative", "n2 = [-0.1, 0.0]",
           'mass_flux = ["75 g/s", "-75 g/s"]', "sweep.mass_flux[1] (",
           base=I.SWEEP_CHANNEL_TOML.replace('mass_flux = "75 g/s"\n', ""))
sweep_edit("channel-swept-material-unknown", "n2 = [-0.1, 0.0]",
           'material = ["glass-beads", "unobtainium"]', "sweep.material[1]",
           base=I.SWEEP_CHANNEL_TOML)
sweep("dem-shear-swept-inertial-number", 'model = "dem-shear"\n[sweep]\n'
      "inertial_number = [0.1, 3.0]\n", "sweep.inertial_number[1] (")
sweep_edit("channel-n2-positive", "nodes = 40", "nodes = 40\nn2 = 0.5", "base.n2",
           base=I.SWEEP_CHANNEL_TOML.replace("n2 = [-0.1, 0.0]", "lateral_factor = [1.0, 0.5]"))
sweep("workers-zero", message="--workers", extra=["--workers", "0"])
sweep("workers-and-scheduler", message="--workers",
      extra=["--scheduler", "tcp://127.0.0.1:1"])
sweep("out-is-file", message="--out", out="{d}/resfile", files={"resfile": b"x"})
sweep("out-not-empty", message="--out", files={"res/notes.txt": "mine"})
sweep("out-other-spec", message="--out",
      files={"res/sweep.toml": "# sweep_id = 0123456789abcdef01234567\nmodel = \"x\"\n"})
sweep("out-unwritable", message="--out", out=UNWRITABLE)
sweep("unknown-option", message="--colour", extra=["--colour", "red"])

# ================================================================================ camber paper
POUT = "{d}/paper"


def paper(id, extra=(), message="", out=POUT, files=None, **kw):  # noqa: A002
    case(f"paper/{id}", ["paper", "--out", out, "--bootstrap", "0", *extra], message, files,
         **kw)


paper("data-missing", ["--data", "{d}/nope.csv"], "nope.csv")
paper("data-not-utf8", ["--data", "{d}/bad.csv"], "UTF-8",
      files={"bad.csv": (BAD_PROFILES / "not_utf8.csv").read_bytes()})
paper("data-no-source", ["--data", "{d}/bad.csv"], "# source",
      files={"bad.csv": (BAD_PROFILES / "missing_source.csv").read_bytes()})
paper("out-is-file", message="--out", out="{d}/pfile", files={"pfile": b"x"})
paper("report-exists", message="--out", files={"paper/report.html": "<p>earlier</p>"})
paper("results-exists", message="--out", files={"paper/results.json": "{}"})
paper("figure-exists", message="--out", files={"paper/profiles.png": b"old"})
paper("bootstrap-negative", ["--bootstrap", "-5"], "--bootstrap")
paper("alpha-zero", ["--alpha", "0"], "--alpha")
paper("mask-threshold-negative", ["--mask-threshold", "-1"], "--mask-threshold")
paper("sigma-h-text", ["--sigma-h", "tiny"], "--sigma-h")
paper("sigma-u-length", ["--sigma-u", "1 mm"], "--sigma-u")
paper("verify-timeout-negative", ["--verify-timeout", "-1"], "--verify-timeout")
paper("out-unwritable", message="--out", out=UNWRITABLE)
paper("unknown-option", ["--colour", "red"], "--colour")

# ================================================================================ camber verify
case("verify/json-is-directory", ["verify", "--json", "{d}/jdir"], "--json", {"jdir/x": "x"})
case("verify/json-folder-missing", ["verify", "--json", "{d}/no/v.json"], "--json")
case("verify/json-exists", ["verify", "--json", "{d}/v.json"], "--json", {"v.json": "{}"})
case("verify/latex-exists", ["verify", "--latex", "{d}/v.tex"], "--latex", {"v.tex": "old"})
case("verify/latex-folder-missing", ["verify", "--latex", "{d}/no/v.tex"], "--latex")
case("verify/json-and-latex-same", ["verify", "--json", "{d}/v.out", "--latex", "{d}/v.out"],
     "--latex")
case("verify/json-unwritable", ["verify", "--json", UNWRITABLE + ".json"], "--json")
case("verify/unknown-option", ["verify", "--colour", "red"], "--colour")

# ================================================================================ camber dem
DSPEC = "{d}/spec.toml"
DOUT = "{d}/dem.nc"


def dem(id, command, spec, message, extra=(), out=DOUT, files=None, **kw):  # noqa: A002
    """A ``camber dem shear|chute SPEC`` row; every one is refused before LAMMPS starts."""
    f = {"spec.toml": spec} if spec is not None else {}
    f.update(files or {})
    case(f"dem/{command}-{id}", ["dem", command, DSPEC, "--out", out, "--quiet", *extra],
         message, f, **kw)


for command, valid in (("shear", I.DEM_SHEAR_SPEC), ("chute", I.DEM_CHUTE_SPEC)):
    case(f"dem/{command}-missing-spec", ["dem", command, "{d}/nope.toml", "--out", DOUT],
         "nope.toml")
    case(f"dem/{command}-directory-as-spec", ["dem", command, "{d}/sdir", "--out", DOUT],
         "not a directory", {"sdir/x": "x"})
    dem("not-utf8", command, I.NOT_UTF8 + valid.encode(), "UTF-8")
    dem("invalid-toml", command, valid + "seed = \n", "valid TOML")
    dem("unknown-key", command, valid + "colour = 3\n", "colour")
    dem("seed-float", command, valid.replace("seed = 3", "seed = 1.5"), "seed")
    dem("seed-text", command, valid.replace("seed = 3", 'seed = "3"'), "seed")
    dem("seed-bool", command, valid.replace("seed = 3", "seed = true"), "seed")
    dem("friction-negative", command, valid + "friction = -0.5\n", "friction")
    dem("friction-text", command, valid + 'friction = "rough"\n', "friction")
    dem("restitution-above-one", command, valid + "restitution = 1.5\n", "restitution")
    dem("polydispersity-list", command, valid + "polydispersity = [0.1]\n", "polydispersity")
    dem("stiffness-nan", command, valid + "stiffness = nan\n", "stiffness")
    dem("out-exists", command, valid, "--out", files={"dem.nc": b"earlier"})
    dem("out-is-directory", command, valid, "--out", out="{d}/odir", files={"odir/x": "x"})
    dem("out-folder-missing", command, valid, "--out", out="{d}/no/dem.nc")
    dem("plot-same-as-out", command, valid, "--plot", extra=["--plot", DOUT])
    dem("plot-exists", command, valid, "--plot", extra=["--plot", "{d}/p.png"],
        files={"p.png": b"old"})
S_ = I.DEM_SHEAR_SPEC
dem("empty-spec", "shear", "", "--inertial-number")
dem("inertial-number-text", "shear", S_.replace("[0.1, 0.3]", '"fast"'), "--inertial-number")
dem("inertial-number-above-two", "shear", S_.replace("[0.1, 0.3]", "[0.1, 3.0]"),
    "--inertial-number")
dem("inertial-number-zero", "shear", S_.replace("[0.1, 0.3]", "[0.0, 0.3]"), "--inertial-number")
dem("inertial-number-repeated", "shear", S_.replace("[0.1, 0.3]", "[0.1, 0.1]"),
    "--inertial-number")
dem("inertial-number-table", "shear", S_.replace("[0.1, 0.3]", "{a = 1}"), "--inertial-number")
dem("particles-too-few", "shear", S_.replace("particles = 200", "particles = 10"),
    "particles (")
dem("particles-float", "shear", S_.replace("particles = 200", "particles = 200.5"),
    "particles (")
dem("strain-negative", "shear", S_.replace("strain = 2.0", "strain = -2.0"), "strain (")
dem("workers-text", "shear", S_ + 'workers = "2"\n', "--workers")
dem("particles-option-too-few", "shear", S_, "--particles: got 10",
    extra=["--particles", "10"])
C_ = I.DEM_CHUTE_SPEC
dem("empty-spec", "chute", "", "--slope")
dem("slope-no-unit", "chute", C_.replace('"24 deg"', '"24"'), "slope (")
dem("slope-length", "chute", C_.replace('"24 deg"', '"24 m"'), "slope (")
dem("slope-number", "chute", C_.replace('"24 deg"', "24"), "slope (")
dem("height-text", "chute", C_.replace("height = 10.0", 'height = "tall"'), "height")
dem("height-too-small", "chute", C_.replace("height = 10.0", "height = 1.0"), "height")
dem("height-nan", "chute", C_.replace("height = 10.0", "height = nan"), "height")
dem("base-malformed", "chute", C_.replace('"10x6"', '"10 by 6"'), "base (")
dem("base-too-small", "chute", C_.replace('"10x6"', '"1x1"'), "base")
dem("time-negative", "chute", C_.replace("time = 40.0", "time = -20.0"), "time")
dem("time-text", "chute", C_.replace("time = 40.0", 'time = "long"'), "time")
dem("bin-height-too-large", "chute", C_ + "bin_height = 50.0\n", "bin_height")

# ================================================================================ camber calibrate
DEM = "{d}/dem.nc"
MOUT = "{d}/material.toml"


def calibrate(id, message, dem_file=I.dem_file, extra=(), out=MOUT, files=None,  # noqa: A002
              **kw):
    """A ``camber calibrate DEM --out MATERIAL`` row; ``dem_file`` makes the DEM file's bytes
    when the row runs (None: no file)."""
    f = {"dem.nc": dem_file} if dem_file is not None else {}
    f.update(files or {})
    case(f"calibrate/{id}", ["calibrate", DEM, "--out", out, *extra], message, f, **kw)


def _set(name, index, value, ds):
    ds[name][index] = value
    return ds


def _attr(name, key, value, ds):
    """Attribute ``key`` of variable ``name`` (None: of the file) set to ``value`` (None:
    removed)."""
    attrs = (ds if name is None else ds[name]).attrs
    if value is None:
        attrs.pop(key, None)
    else:
        attrs[key] = value
    return ds


def _drop(name, ds):
    return ds.drop_vars(name)


def _retype(name, dtype, ds):
    ds[name] = ds[name].astype(dtype)
    return ds


def _status(values, ds):
    ds["status"] = ("inertial_number", list(values))
    return ds


def _imposed(values, ds):
    return ds.assign_coords(inertial_number=("inertial_number", list(values),
                                             ds["inertial_number"].attrs))


def _first(n, ds):
    return ds.isel(inertial_number=slice(0, n))


def _transpose(name, ds):
    ds[name] = ds[name].transpose(*reversed(ds[name].dims))
    return ds


def _dem(*edit):
    """The DEM file after one edit (made when the row runs, cached)."""
    return partial(I.dem_file, partial(*edit))


case("calibrate/missing-file", ["calibrate", "{d}/nope.nc", "--out", MOUT], "nope.nc")
case("calibrate/directory-as-file", ["calibrate", "{d}/ddir", "--out", MOUT], "not a directory",
     {"ddir/x": "x"})
calibrate("empty-file", "0 bytes", dem_file=b"")
calibrate("text-file", "HDF5 signature", dem_file="inertial_number,mu\n0.1,0.4\n")
calibrate("not-utf8-bytes", "HDF5 signature", dem_file=I.NOT_UTF8 * 4)
calibrate("truncated", "truncated or corrupt", dem_file=lambda: I.dem_file()[:4096])
calibrate("truncated-half", "truncated or corrupt",
          dem_file=lambda: I.dem_file()[:len(I.dem_file()) // 2])
calibrate("hdf5-signature-only", "truncated or corrupt",
          dem_file=b"\x89HDF\r\n\x1a\n" + b"0" * 64)
calibrate("format-missing", "got None; allowed: 'camber-dem-shear/1'",
          dem_file=_dem(_attr, None, "format", None))
calibrate("profile-data-netcdf", "got 'camber-profiles-1'; allowed: 'camber-dem",
          dem_file=I.profile_netcdf)
calibrate("format-other", "got 'camber-dem-shear/2'",
          dem_file=_dem(_attr, None, "format", "camber-dem-shear/2"))
calibrate("variable-missing", "'n2'", dem_file=_dem(_drop, "n2"))
calibrate("stderr-missing", "n2_stderr", dem_file=_dem(_drop, "n2_stderr"))
calibrate("series-missing", "stress", dem_file=_dem(_drop, "stress"))
calibrate("units-wrong", "got 'Pa'; allowed: '1' (the format's reduced units)",
          dem_file=_dem(_attr, "friction_coefficient", "units", "Pa"))
calibrate("units-si-pressure", "got 'Pa'; allowed: 'P0'",
          dem_file=_dem(_attr, "pressure", "units", "Pa"))
calibrate("units-missing", "shear_rate.units (",
          dem_file=_dem(_attr, "shear_rate", "units", None))
calibrate("values-text", "got 'values of type <U", dem_file=_dem(_retype, "n2", str))
calibrate("dimensions-transposed", "got \"dimensions ('component', 'sample', 'inertial_number')\"",
          dem_file=_dem(_transpose, "stress"))
calibrate("nan-value", "n2 (", dem_file=_dem(_set, "n2", 1, float("nan")))
calibrate("nan-value-names-the-run", "inertial_number = 0.03",
          dem_file=_dem(_set, "n2", 1, float("nan")))
calibrate("inf-value", "friction_coefficient (", dem_file=_dem(_set, "friction_coefficient", 0,
                                                              float("inf")))
calibrate("zero-stderr", "n1_stderr (", dem_file=_dem(_set, "n1_stderr", 2, 0.0))
calibrate("negative-stderr", "volume_fraction_stderr (",
          dem_file=_dem(_set, "volume_fraction_stderr", 0, -0.01))
calibrate("measured-I-negative", "inertial_number_measured (",
          dem_file=_dem(_set, "inertial_number_measured", 3, -0.3))
calibrate("imposed-I-nan", "inertial_number (", dem_file=_dem(_imposed, (float("nan"), 0.03,
                                                                          0.1, 0.3)))
calibrate("imposed-I-repeated", "inertial_number (", dem_file=_dem(_imposed, (0.01, 0.03, 0.1,
                                                                              0.1)))
calibrate("two-runs", "at least 3 finished runs", dem_file=_dem(_first, 2))
calibrate("two-finished", "at least 3 finished runs",
          dem_file=_dem(_status, ("finished", "failed", "failed", "finished")))
calibrate("status-unknown", "status", dem_file=_dem(_status, ("finished", "done", "finished",
                                                             "finished")))
calibrate("grain-diameter-negative", "--grain-diameter", extra=["--grain-diameter", "-0.5 mm"])
calibrate("grain-diameter-time", "--grain-diameter", extra=["--grain-diameter", "0.5 s"])
calibrate("grain-density-text", "--grain-density", extra=["--grain-density", "heavy"])
calibrate("name-invalid", "--name", extra=["--name", "Bad Name"])
calibrate("out-exists", "--out", files={"material.toml": "earlier"})
calibrate("out-is-directory", "--out", out="{d}/odir", files={"odir/x": "x"})
calibrate("out-folder-missing", "--out", out="{d}/no/material.toml")
calibrate("out-unwritable", "--out", out=UNWRITABLE + ".toml")
calibrate("plot-same-as-out", "--plot", extra=["--plot", MOUT])
calibrate("plot-exists", "--plot", extra=["--plot", "{d}/c.png"], files={"c.png": b"old"})

# ================================================================================ camber itself
case("camber/unknown-command", ["frobnicate"], "frobnicate")
case("camber/missing-argument", ["sweep"], "spec")
# an option the parser cannot convert: the option, the value as typed, what is allowed
for command, option, value, allowed in [
        ("channel", "--n2", "minus", "a number"), ("channel", "--nodes", "4.5", "an integer"),
        ("channel", "--lateral-factor", "", "a number"), ("channel", "--margins", "sideways",
                                                          "one of 'auto'"),
        ("sweep", "--workers", "two", "an integer"), ("fit", "--bootstrap", "many",
                                                      "an integer"),
        ("paper", "--verify-timeout", "soon", "a number"),
        ("dem", "--seed", "x", "an integer"), ("dem", "--strain", "long", "a number"),
        ("dem", "--particles", "1e3", "an integer")]:
    argv = {"channel": ["channel", *CHANNEL, "--out", COUT],
            "sweep": ["sweep", SP, "--out", SW], "fit": ["fit", D, "--out", FOUT],
            "paper": ["paper", "--out", POUT],
            "dem": ["dem", "shear", "--inertial-number", "0.1", "--out", "{d}/s.nc"]}[command]
    case(f"{command}/{option[2:]}-not-converted", [*argv, option, value],
         f"{option}: got {value!r}; allowed: {allowed}")
case("camber/bad-integer-option", ["predict", "{d}/v.csv", "--n2", "-0.1", "--slope", "32deg",
                                   "--out", "{d}/p.nc", "--n-s", "many"], "--n-s",
     {"v.csv": I.VELOCITY_CSV})
