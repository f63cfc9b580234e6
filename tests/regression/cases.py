"""The regression cases: camber command lines as a user types them, and the files they write.

Each case is one ``camber`` command run in-process through :func:`camber.cli.main`. In ``argv``,
``{inputs}`` stands for ``tests/regression/inputs`` and ``{out}`` for a fresh output folder; the
files named in ``outputs`` (NetCDF ``.nc`` or ``.json``, relative to ``{out}``) are stored under
``tests/regression/reference/<case>/`` by ``python -m tests.regression.generate`` and compared
by ``tests/regression/test_regression.py`` (every variable, coordinate, attribute and JSON
number to 1e-12 relative). Figures (PNG) are not compared.

The grids are coarse on purpose: the cases pin the numbers the code produces today, so that a
restructuring of the code can be shown to leave them unchanged; they are not accuracy studies.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

INPUTS = Path(__file__).resolve().parent / "inputs"
REFERENCE = Path(__file__).resolve().parent / "reference"


@dataclass(frozen=True)
class Case:
    """One command line, the exit status it returns and the output files it writes."""

    name: str
    argv: tuple[str, ...]
    outputs: tuple[str, ...]
    exit_code: int = 0
    what: str = ""
    slow: bool = False  # kept out of make test (pytest -m slow runs it)

    def command(self, inputs: Path | str = "{inputs}", out: Path | str = "{out}") -> list[str]:
        """``argv`` with the input and output folders filled in."""
        return [a.format(inputs=inputs, out=out) for a in self.argv]

    def shell(self) -> str:
        """The command as typed in a shell (placeholders kept), for the reference index."""
        return "camber " + " ".join(a if " " not in a else f"'{a}'" for a in self.argv)


def _section(name: str, config: str, what: str, *extra: str) -> Case:
    return Case(name, ("section", f"{{inputs}}/{config}", "--out", "{out}/section.nc",
                       *extra, "--quiet"), ("section.nc",), what=what)


CASES: tuple[Case, ...] = (
    Case("verify_json", ("verify", "--json", "{out}/verify.json"), ("verify.json",),
         what="symbolic derivation of Eq. 3-22 from Eq. 1 vs the paper (the full table)",
         slow=True),  # about 20 s of CPU without a cached table: the whole SymPy table
    Case("predict_demo_q104",
         ("predict", "{inputs}/demo_profiles.csv", "--run", "Q104", "--n2", "-0.1",
          "--slope", "32deg", "--out", "{out}/predict.nc", "--n-s", "17", "--n-z", "41"),
         ("predict.nc",),
         what="thin-layer prediction (Eq. 15-22) from the bundled synthetic demo profiles, "
              "power-law depth profile"),
    Case("predict_demo_bagnold",
         ("predict", "{inputs}/demo_profiles.csv", "--run", "Q50", "--n2", "-0.05",
          "--slope", "32deg", "--profile", "bagnold", "--smoothing", "1e-7",
          "--out", "{out}/predict.nc", "--n-s", "17", "--n-z", "41"),
         ("predict.nc",),
         what="thin-layer prediction with the Bagnold depth profile and a given smoothing"),
    Case("fit_power",
         ("fit", "{inputs}/profiles_small.csv", "--model", "power", "--bootstrap", "20",
          "--seed", "7", "--no-mask", "--out", "{out}"),
         ("fit.json",),
         what="Eq. 21 fit of 3 runs of the demo profiles, seeded bootstrap, N2 inferred"),
    Case("fit_offset_masked",
         ("fit", "{inputs}/profiles_small.csv", "--model", "offset", "--bootstrap", "20",
          "--mask-threshold", "0.3", "--profile", "bagnold", "--out", "{out}"),
         ("fit.json",),
         what="Eq. 23 fit, masked by the validity threshold, Bagnold profile, default seed"),
    Case("channel_glass_beads",
         ("channel", "--flux", "75g/s", "--slope", "22.6deg", "--material", "glass-beads",
          "--n2", "-0.1", "--nodes", "40", "--out", "{out}/channel.nc"),
         ("channel.nc",),
         what="down-slope channel between levees, glass beads, Q = 75 g/s on 22.6 deg, N2 = -0.1"),
    Case("channel_flux_out_of_range",
         ("channel", "--flux", "75g/s", "--slope", "32deg", "--material", "glass-beads",
          "--nodes", "40", "--out", "{out}/channel.nc"),
         (), exit_code=2,
         what="refused: 75 g/s is beyond the widest resolved channel at 32 deg (exit 2, nothing "
              "written)"),
    _section("section_rectangle_newtonian", "rectangle_newtonian.toml",
             "Newtonian fluid, rectangle, no-slip walls"),
    _section("section_rectangle_coulomb_mu_i", "rectangle_coulomb_mu_i.toml",
             "mu(I), rectangle with Coulomb side walls (mu_w = 0.3)"),
    _section("section_semicircle_mu_i", "semicircle_mu_i.toml", "mu(I), semicircle"),
    _section("section_parabola_second_order", "parabola_second_order.toml",
             "granular second-order fluid (constant N1, N2), parabola"),
    _section("section_tabulated_newtonian", "tabulated_newtonian.toml",
             "Newtonian fluid, tabulated bed"),
    _section("section_second_order_fluid", "second_order_fluid_rectangle.toml",
             "second-order fluid (alpha_1, alpha_2), rectangle"),
    _section("section_secondary_parabola", "secondary_parabola.toml",
             "secondary flow and surface deflection (part 2), granular N2 = -0.02, parabola",
             "--secondary"),
    Case("sweep_thin_layer",
         ("sweep", "{inputs}/sweep_thin_layer.toml", "--out", "{out}/results", "--workers", "1",
          "--quiet"),
         ("results/results.nc",),
         what="thin-layer sweep over 3 values of N2 on a 1-worker local Dask cluster"),
    Case("paper_results",
         ("paper", "--data", "{inputs}/profiles_small.csv", "--out", "{out}", "--bootstrap",
          "20", "--verify-timeout", "0"),
         ("results.json", "rheology_checks.json"),
         what="the paper's analysis (fits, N2, eddy prediction, Eq. 1 identities incl. "
              "N1(I), N2(I) linear in I); symbolic part skipped (verify_json covers it)"),
)

# Attributes (NetCDF, of the Dataset and of every variable) and keys (JSON, at any depth) that
# carry wall times, timestamps, versions or file paths: the only things the comparison leaves out.
EXCLUDED_ATTRIBUTES: frozenset[str] = frozenset({
    "history",         # timestamp and camber version (predict)
    "source",          # camber version and the producing module's dotted path (CF 'source')
    "camber_version",  # version (sweep)
    "input_file",      # path of the input CSV (predict)
})
EXCLUDED_JSON_KEYS: frozenset[str] = frozenset({
    "seconds",         # wall time (verify: per row and in total)
    "timings_s",       # wall times (paper)
    "camber_version",  # version (paper)
    "file",            # path of the input data file (fit, paper: data.file)
})
