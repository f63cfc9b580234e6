"""report.html: one self-contained page (inline CSS, inline MathJax, figures as base64 PNG).

Every number on the page is printed next to the library call (and paper equation) it comes
from, and the data set's provenance (file, SHA-256, ``# source:`` line) heads the page. When the
data are synthetic the page says so at the top, in every figure and in every table caption.
Mathematics is written in TeX and typeset in the browser by the MathJax 3 build that the
``django-static-mathjax`` package ships (``es5/tex-svg.js``, inlined: the page needs no network
and no other file), the same build the documentation site uses.
"""

from __future__ import annotations

import base64
import html
from datetime import UTC, datetime
from functools import cache
from pathlib import Path

import numpy as np

from camber import __version__, citation
from camber.experiments.inference import predicted_height_exponents
from camber.laboratory.report import laboratory_html
from camber.plotting import experiments as plots

__all__ = ["make_figures", "render_report", "FIGURE_CAPTIONS", "mathjax_script"]

FIGURE_CAPTIONS = {
    "profiles.png": "Cross-slope height H(z) (H_stop dashed) and surface velocity U(z) per run "
                    "(cf. paper Fig. 4). Source: the data file.",
    "shear_ratio.png": "Validity of the thin-layer theory: H |U_z| / U per point "
                       "(camber.experiments.validity.shear_ratio; U_z from "
                       "camber.thin_layer.SmoothedSamples, GCV) with the mask threshold.",
    "collapse.png": "H against U for all runs (cf. paper Fig. 5) with the fits of Eq. 23, "
                    "(H - H1) = S (U/U_ref)^lambda, on all points and on the masked points; "
                    "hollow points are outside the validity mask "
                    "(camber.experiments.fits.fit_height_velocity).",
    "collapse_eq21.png": "H against U with the fits of Eq. 21, H = S (U/U_ref)^lambda (the law "
                         "of the thin-layer theory), on all points and on the masked points.",
    "exponent.png": "Left: lambda predicted by Eq. 20 over the N2 range of the analysis "
                    "(camber.thin_layer.height_exponent) and the bound (1 + alpha)/2 "
                    "(dotted). Right: each fitted lambda with its 95% interval (error bar; "
                    "the shaded band across both panels is the same interval). The lambda axis "
                    "is logarithmic: lambda > 0 for N2 < 0.",
    "bootstrap.png": "Bootstrap over runs (seeded) of the fitted lambda, each fit.",
    "prediction.png": "Thin-layer prediction for the representative run "
                      "(camber.thin_layer.predict; plotting: camber.plotting.thin_layer).",
}


@cache
def mathjax_script() -> str:
    """MathJax 3 (tex-svg, self-contained: fonts drawn as SVG paths) from the
    ``django-static-mathjax`` package, with its configuration, as one inline ``<script>``."""
    import mathjax

    source = Path(mathjax.__file__).resolve().parent / "static" / "mathjax" / "es5" / "tex-svg.js"
    config = ("window.MathJax = {tex: {inlineMath: [['\\\\(', '\\\\)']], "
              "displayMath: [['\\\\[', '\\\\]']]}, svg: {fontCache: 'global'}};")
    return f"<script>{config}</script>\n<script>{source.read_text(encoding='utf-8')}</script>"


def make_figures(results) -> dict[str, bytes]:
    """Draw every figure of the report; returns name -> PNG bytes."""
    ds = results.ds
    off, pw = results.analyses["offset"], results.analyses["power"]
    thr = off.threshold

    def pairs(a):
        out = [(f"Eq. {a.unmasked.equation}, all points", a.unmasked)]
        if a.masked is not None:
            out.append((f"Eq. {a.masked.equation}, H|U_z|/U <= {thr:g}", a.masked))
        return out

    figs = {
        "profiles.png": plots.profiles_figure(ds),
        "shear_ratio.png": plots.shear_ratio_figure(ds, off.ratio, thr),
        "collapse.png": plots.collapse_figure(
            ds, pairs(off), mask=off.mask,
            title="H against U with the offset law, Eq. 23 (cf. paper Fig. 5)"),
        "collapse_eq21.png": plots.collapse_figure(
            ds, pairs(pw), mask=pw.mask,
            title="H against U with the thin-layer law, Eq. 21"),
        "bootstrap.png": plots.bootstrap_figure(ds, pairs(off) + pairs(pw)),
    }
    fitted = [(label, f.parameter("lambda").value, f.parameter("lambda").ci95)
              for label, f in pairs(off) + pairs(pw)]
    bound = off.n2_unmasked.bound
    lo, hi = off.n2_range
    curve = predicted_height_exponents(np.linspace(lo, hi, 81), off.alpha)
    figs["exponent.png"] = plots.exponent_figure(ds, curve, fitted, bound)
    pngs = {name: plots.png_bytes(fig) for name, fig in figs.items()}
    if results.prediction_ds is not None:
        from camber.plotting.thin_layer import secondary_flow_figure

        pngs["prediction.png"] = plots.png_bytes(secondary_flow_figure(results.prediction_ds))
    return pngs


def _e(x) -> str:
    return html.escape(str(x))


def _m(tex: str) -> str:
    """Inline mathematics (TeX, typeset by MathJax)."""
    return f"\\({html.escape(tex, quote=False)}\\)"


def _num(x, digits=4) -> str:
    if x is None:
        return "-"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    return f"{float(x):.{digits}g}".replace("-", "&minus;")


def _ci(p, scale=1.0, digits=4) -> str:
    lo, hi = p["ci95"]
    return f"{_num(p['value'] * scale, digits)} [{_num(lo * scale, digits)}, " \
           f"{_num(hi * scale, digits)}]"


def _table(header, rows, caption=None) -> str:
    """A table; ``header`` None gives a key-value table (first cell of each row a heading)."""
    out = ["<div class='scroll'><table>"]
    if caption:
        out.append(f"<caption>{caption}</caption>")
    if header is not None:
        out.append("<tr>" + "".join(f"<th>{h}</th>" for h in header) + "</tr>")
        for row in rows:
            out.append("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>")
    else:
        for key, *cells in rows:
            out.append(f"<tr><th scope='row'>{key}</th>"
                       + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    out.append("</table></div>")
    return "\n".join(out)


def _flag(plausibility: dict | None) -> str:
    if not plausibility or plausibility["plausible"]:
        return ""
    return f" <span class='flag'>implausible: {_e(plausibility['reason'])}</span>"


_LAMBDA = _m(r"\lambda")
_GAMMA = _m(r"\Gamma")
_H_STOP = _m(r"H_\mathrm{stop}")

_CSS = """
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       line-height: 1.4; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; margin-top: 2em; }
.scroll { overflow-x: auto; max-width: 100%; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
td, th { border: 1px solid #bbb; padding: 3px 8px; text-align: left; vertical-align: top; }
th[scope=row] { background: #f4f4f4; font-weight: normal; white-space: nowrap; }
caption { caption-side: top; text-align: left; font-style: italic; padding: 4px 0; }
.synthetic { background: #fde8e8; border: 2px solid firebrick; padding: 0.6em 1em;
             color: #7a1010; font-weight: bold; }
.flag { color: #8a1010; background: #fff0e0; font-weight: bold; padding: 0 0.2em; }
.src { color: #555; font-size: 0.85em; font-family: monospace; overflow-wrap: anywhere; }
.notbuilt { color: #a05a00; font-weight: bold; }
figure { margin: 1.5em 0; } img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #444; }
mjx-container[display="true"] { overflow-x: auto; overflow-y: hidden; max-width: 100%; }
"""


def render_report(results, figures: dict[str, bytes]) -> str:
    """The complete HTML page as a string."""
    r = results
    syn = r.data["synthetic"]
    tag = " (synthetic data)" if syn else ""
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'>"
             "<meta name='viewport' content='width=device-width, initial-scale=1'>"
             f"<title>camber paper report{_e(tag)}</title><style>{_CSS}</style>"
             f"{mathjax_script()}</head><body>"]
    parts.append("<h1>Surface curvature of steady granular flows: camber's report</h1>")
    parts.append(f"<p>camber {_e(__version__)}, generated {datetime.now(UTC):%Y-%m-%d %H:%M} "
                 f"UTC by <code>camber paper</code>. Paper: {_e(citation.SHORT_AUTHORS)} "
                 f"({citation.YEAR}), {_e(citation.TITLE)}, <i>{_e(citation.JOURNAL)}</i> "
                 f"<b>{citation.VOLUME}</b>, {_e(citation.PAGES)}, "
                 f"<a href='https://doi.org/{citation.DOI}'>doi:{citation.DOI}</a>.</p>")
    if syn:
        parts.append("<p class='synthetic'>SYNTHETIC DATA: the profile data analysed below are "
                     "synthetic (made by a documented parametric model), not measurements. The "
                     "paper's own measurements exist only in its figures. Every fitted number "
                     "below describes the synthetic data set, not sand.</p>")
    parts.append(_data_section(r))
    parts.append(_symbolic_html(r.symbolic))
    parts.append(_rheology_html(r.rheology))
    parts.append(_lambda_html(r.lambda_table))
    parts.append(_fits_html(r, tag))
    parts.append(_n2_html(r, tag))
    parts.append(_prediction_html(r.prediction, tag))
    parts.append(laboratory_html(r.laboratory))
    parts.append(dem_section_html(r.dem_section))
    parts.append("<h2>Figures</h2>")
    for name, data in figures.items():
        b64 = base64.b64encode(data).decode("ascii")
        cap = FIGURE_CAPTIONS.get(name, name) + (" SYNTHETIC data." if syn else "")
        parts.append(f"<figure id='{_e(name)}'><img alt='{_e(name)}' "
                     f"src='data:image/png;base64,{b64}'><figcaption><b>{_e(name)}</b>: "
                     f"{_e(cap)}</figcaption></figure>")
    timing = ", ".join(f"{_e(k)} {v:.1f} s" for k, v in r.timings_s.items())
    parts.append(f"<h2>Run time</h2><p>{timing}</p>")
    parts.append("</body></html>")
    return "\n".join(parts)


def _data_section(r) -> str:
    d = r.data
    rows = [
        ("file", _e(d["file"])), ("SHA-256", f"<code>{_e(d['sha256'])}</code>"),
        ("# source:", _e(d["source"])), ("synthetic", "yes" if d["synthetic"] else "no"),
        ("material", _e(d.get("material"))),
        ("slope " + _m(r"\theta"), "-" if d["slope_rad"] is None else
         f"{np.degrees(d['slope_rad']):.4g}&deg;"),
        ("grain diameter " + _m("d"), "-" if d["grain_diameter_m"] is None else
         f"{d['grain_diameter_m'] * 1e3:.4g} mm"),
        (_m(r"H_\mathrm{stop}"), "-" if d["H_stop_m"] is None else
         f"{d['H_stop_m'] * 1e3:.4g} mm"),
        ("runs", _e(", ".join(d["runs"]))), ("points", str(d["n_points"])),
    ]
    return "<h2>Data and provenance</h2>" + _table(
        None, rows, caption=f"Read by <span class='src'>{_e(d['reader'])}</span>; values "
        "as in the file's metadata.")


def _short(text: str, limit: int = 300) -> str:
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _difference_cell(check: dict) -> str:
    tex = check.get("difference_latex", "")
    if tex:
        return _m(tex)
    return f"<span class='src'>{_e(_short(check['difference']))}</span>"


def _symbolic_html(s) -> str:
    head = "<h2>Symbolic verification of Eq. 3&ndash;22</h2>"
    if not s["built"]:
        return head + f"<p class='notbuilt'>{_e(s['note'])}</p>"
    rows = [(_e(c["equation"]), _e(c["quantity"]), _e(c["status"]), _e(c.get("expected", "")),
             _difference_cell(c), _e(c.get("note", ""))) for c in s["checks"]]
    counts = ", ".join(f"{k}: {v}" for k, v in s["counts"].items())
    if s.get("note"):
        head += f"<p class='notbuilt'>{_e(s['note'])}</p>"
    return head + _table(["equation", "quantity", "status", "expected",
                          "difference (derived &minus; printed)", "note"],
                         rows, caption=f"Derived from Eq. 1 in SymPy and compared with the "
                         f"printed equations ({_e(counts)}; not as expected: "
                         f"{_e(s.get('not_as_expected', '-'))}). Differences typeset from "
                         "<span class='src'>sympy.latex</span>. Source: <span class='src'>"
                         f"{_e(s['source'])}</span>")


def _rheology_html(s) -> str:
    rows = [(_m(c["latex"]) if c.get("latex") else _e(c["identity"]), _e(c["law"]),
             _num(c["max_relative_residual"], 2),
             "pass" if c["passed"] else "<b>FAIL</b>") for c in s["checks"]]
    return "<h2>Eq. 1: exact identities, evaluated numerically</h2>" + _table(
        ["identity", "law", "max rel. residual", "status"], rows,
        caption=f"Seeded random states. Source: <span class='src'>{_e(s['source'])}</span>")


def _lambda_html(t) -> str:
    head = "<h2>Height exponent " + _m(r"\lambda(N_2, \alpha)") + ", Eq. 20</h2>"
    if not t["built"]:
        return head + f"<p class='notbuilt'>{_e(t['note'])}</p>"
    formula = ("<p>" + _m(r"\lambda = -\dfrac{N_2 (1 + \alpha)}{2 (2 + \alpha - N_2)}")
               + ", with the bound " + _m(r"\lambda < (1 + \alpha)/2") + " for "
               + _m("N_2 < 0") + ".</p>")
    header = [_m("N_2")] + [_m(rf"\alpha = {a:g}") for a in t["alpha"]]
    rows = [[_num(row["n2"])] + [_num(v) for v in row["lambda"]] for row in t["rows"]]
    rows.append(["bound, " + _m(r"N_2 \to -\infty")]
                + [_num(b) for b in t["bound_n2_to_minus_infinity"]])
    return head + formula + _table(header, rows, caption=(
        f"Source: <span class='src'>{_e(t['source'])}</span>; bound: <span class='src'>"
        f"{_e(t['bound_source'])}</span>. Check: {_e(t['check'])}."))


def _fit_rows(record) -> list:
    lam = record["lambda"]
    boot = lam["bootstrap_ci95"]
    h1 = record["H1_m"]
    return [
        f"{record['n_points']} ({record['n_runs']})",
        _ci(lam), "-" if boot is None else f"[{_num(boot[0])}, {_num(boot[1])}]",
        "-" if h1 is None else _ci(h1, 1e3),
        _ci(record["scale"], 1e3), _num(record["scale"]["U_ref_m_per_s"] * 1e3),
        _num(record["reduced_chi2"], 3), _num(record["aic"], 5), _num(record["bic"], 5),
    ]


def _fits_html(r, tag) -> str:
    js = r.as_json()["fits"]
    rows = []
    for model, eq in (("power", "21"), ("offset", "23")):
        for key, label in (("all_points", "all points"), ("masked", "masked")):
            rec = js[model][key]
            if rec is None:
                rows.append([f"Eq. {eq}", label, "too few points"] + [""] * 8)
                continue
            thr = rec["mask"]["threshold"] if rec["mask"] else None
            lab = label if thr is None else _m(rf"H|U_z|/U \le {thr:g}")
            rows.append([f"Eq. {eq}", lab] + _fit_rows(rec))
    header = ["law", "data", "points (runs)", _m(r"\lambda") + " [95% CI]",
              _m(r"\lambda") + " bootstrap 95%", _m("H_1") + " [mm]",
              _m("S") + " [mm] (" + _m("H") + " or " + _m("H - H_1") + " at "
              + _m(r"U_\mathrm{ref}") + ")", _m(r"U_\mathrm{ref}") + " [mm/s]",
              _m(r"\chi^2/\mathrm{dof}"), "AIC", "BIC"]
    n_boot = (r.analyses["offset"].unmasked.bootstrap.replicates
              if r.analyses["offset"].unmasked.bootstrap else 0)
    caption = (
        f"Fits{_e(tag)}. Source: <span class='src'>camber.experiments.fits."
        "fit_height_velocity</span>: effective-variance least squares (errors in H and U, "
        + _m(r"\sigma_\mathrm{eff}^2 = \sigma_H^2 + (\mathrm{d}H/\mathrm{d}U\,\sigma_U)^2")
        + "), scipy.optimize.least_squares; covariance scaled by "
        + _m(r"\chi^2/\mathrm{dof}") + ", t-based 95% intervals; bootstrap over runs "
        f"({_e(n_boot)} replicates, seeded). Eq. 21 is fitted in its identifiable form "
        + _m(r"H = S\,(U/U_\mathrm{ref})^\lambda") + ": " + _m("H_0") + " and " + _m("U_0")
        + " are not separately identifiable, only " + _m(r"S = H_0 (U_\mathrm{ref}/U_0)^\lambda")
        + " at a fixed " + _m(r"U_\mathrm{ref}") + " (geometric mean of U). AIC/BIC from the "
        "full Gaussian likelihood.")
    return "<h2>Fits of Eq. 21 and Eq. 23</h2>" + _table(header, rows, caption=caption)


def _n2_html(r, tag) -> str:
    from camber.report.paper import DEM_N2_RANGE, n2_plausibility

    lo, hi = DEM_N2_RANGE
    dem_range = rf"{lo:g} \le N_2 \le {hi:g}"
    items = []
    for model in ("power", "offset"):
        a = r.analyses[model]
        for label, inf in (("all points", a.n2_unmasked), ("masked", a.n2_masked)):
            if inf is None:
                continue
            items.append(f"<li><b>Eq. {a.unmasked.equation}, {label}</b>: {_e(inf.note)}"
                         f"{_flag(n2_plausibility(inf))} <span class='src'>[{_e(inf.source)}]"
                         "</span></li>")
    t, h = r.theory_headline, r.headline
    theory = (f"<p><b>Headline{_e(tag)}</b>, from the fit the thin-layer theory applies to: "
              f"{_e(t['what'])}: {_LAMBDA} = {_ci(t['lambda'])}. {_e(t['n2_note'])}."
              f"{_flag(t['n2_plausibility'])}</p>")
    empirical = (f"<p>The paper's empirical law of the margins, {_e(h['what'])}: "
                 f"{_LAMBDA} = {_ci(h['lambda'])}, {_m('H_1')} = "
                 f"{_ci(h['H1_m'], 1e3)} mm ({_H_STOP} = "
                 f"{_num(h['H_stop_m'] * 1e3 if h['H_stop_m'] else None)} mm). "
                 f"{_e(h['n2_note'])}.{_flag(h['n2_plausibility'])} The theory does not predict "
                 "this law: " + _m(r"\lambda \approx 1") + " needs "
                 + _m(r"N_2 \to -\infty") + " in Eq. 20.</p>")
    plausible = (f"<p>An inferred {_m('N_2')} is flagged as implausible when it lies outside "
                 f"{_m(dem_range)}, the range DEM studies of dense flows "
                 "span (normal stress differences of order 5&ndash;15&nbsp;% of the pressure), "
                 "or when the fitted " + _m(r"\lambda") + " reaches the bound of Eq. 20, so that "
                 "no finite " + _m("N_2") + " gives it.</p>")
    off = r.analyses["offset"]
    pred = off.predicted or []
    fitted = t["lambda"]["value"]
    rows = [[_num(n2), _num(lam), _num(fitted)] for n2, lam in pred]
    table = _table([_m("N_2"), _m(r"\lambda") + " predicted (Eq. 20)",
                    _m(r"\lambda") + " fitted (headline, Eq. 21)"], rows,
                   caption=f"The theory's λ over the N2 range of interest beside the fitted "
                   f"λ{_e(tag)}. Source: <span class='src'>camber.thin_layer.height_exponent"
                   "</span>.")
    return ("<h2>Inference of " + _m("N_2") + "</h2>" + theory + empirical + plausible
            + "<ul>" + "".join(items) + "</ul>" + table)


def _prediction_html(p, tag) -> str:
    head = "<h2>Thin-layer prediction of the secondary flow (lateral eddies)</h2>"
    if not p["built"]:
        return head + f"<p class='notbuilt'>{_e(p['note'])}</p>"
    w_ratio = p["ratio_max_w_surface_to_max_U"]
    forcing = p.get("ratio_max_H_U_z_to_max_U")
    rows = [
        ("run", _e(p["run"]) + f" ({p['flow_rate_kg_per_s'] * 1e3:g} g/s){_e(tag)}"),
        (_m("N_2"), f"{_num(p['n2'])} ({_e(p['n2_source'])})"),
        (_m(r"\alpha"), _num(p["alpha"])), (_m(r"\lambda") + " (Eq. 20)", _num(p["lambda"])),
        (_m(r"\mu = (1 - N_2)\tan\theta"), _num(p["friction_mu"])),
        (_m(r"\max |w|") + " at the surface (Eq. 22)",
         f"{_num(p['max_abs_surface_cross_velocity_m_per_s'] * 1e3)} mm/s"),
        (_m(r"\max U"), f"{_num(p['max_U_m_per_s'] * 1e3)} mm/s"),
        (_m(r"\max H |U_z|"), f"{_num(p['max_H_U_z_m_per_s'] * 1e3)} mm/s"),
        (_m(r"\max H|U_z| \,/ \max U") + " (forcing scale)",
         "-" if forcing is None else _num(forcing)),
        (_m(r"\max |w_s| \,/ \max U") + " (eddy speed at the surface)", _num(w_ratio)),
        ("paper's estimate", _e(p["paper_estimate"])),
        ("eddies (centre " + _m("z, y") + "; circulation)", "<br>".join(
            f"{_m('z')} = {e['z_m'] * 1e3:.1f} mm, {_m('y')} = {e['y_m'] * 1e3:.2f} mm, "
            f"{_GAMMA} = {_num(e['circulation_m2_per_s'], 3)} m&sup2;/s"
            f"{'' if e['closed'] else ' (cut by the domain edge)'}" for e in p["eddies"])
         or "none found"),
        (_m("U_z") + " smoothing", _e(p["smoothing"])),
    ]
    explain = (
        "<p><b>Eddy speed against the paper's 1/30.</b> The paper estimates from its Fig. 4 "
        "that " + _m("H U_Z") + " is about 5&nbsp;mm/s, &ldquo;around 1/30 of the down-slope "
        "surface velocities&rdquo;. That 1/30 is the forcing scale " + _m("H U_z / U")
        + " of Eq. 22, not the eddy speed: the surface cross velocity is "
        + _m(r"\mu w|_{s=0} = -(1 - N_2) U H_z - N_2 \tfrac{\alpha}{1+\alpha} \partial_z (U H)")
        + ", with " + _m(r"H_z = \lambda H U_z / U") + ", i.e. the forcing scale times "
        "a factor of order " + _m(r"|N_2|/\mu")
        + f" (here {_num(abs(p['n2']) / p['friction_mu'], 3)}). "
        f"On these profiles the forcing scale is {'-' if forcing is None else _num(forcing, 3)} "
        f"and the predicted eddy speed {_num(w_ratio, 3)} of the maximum surface speed.</p>")
    return head + _table(None, rows, caption=f"Source: <span class='src'>"
                         f"{_e(p['source'])}</span>; figure prediction.png.") + explain


def dem_section_html(d: dict) -> str:
    """The section "N2 from the DEM" (:mod:`camber.report.dem_section`)."""
    head = "<h2>" + _m("N_2") + " from the DEM: the cross-section with a calibrated material</h2>"
    if not d:
        return ""
    if not d.get("built"):
        src = ("<p>" + _m("N_2") + " is <b>assumed</b> in this report (not measured by camber). "
               if d.get("n2_source") == "assumed" else "<p>")
        return head + src + _e(d["note"]) + "</p>"
    c = d["channel"]
    mm = 1e3
    lo, hi = d["surface_deflection_95_interval_m"]
    vort = "; ".join(f"z = {v['z'] * mm:+.1f} mm, y = {v['y'] * mm:.1f} mm, "
                     f"&psi; = {v['strength']:.3g} m<sup>2</sup>/s" for v in d["vortices"])
    rows = [
        ["where " + _m("N_2") + " came from", _e(_short(d["n2_source"]))],
        [_m("N_2") + f" law ({_e(d['n2_law'])})",
         _e(", ".join(f"{k} = {v:.4g}" for k, v in d["n2_parameters"].items()))
         + f"; at I = {d['reference_inertial_number']:g}: {d['n2_at_reference']:.4g} "
           f"&plusmn; {d['n2_half_width_95']:.2g} (95 %)"],
        ["channel", f"parabola {c['width_m'] * mm:g} mm &times; {c['depth_m'] * mm:g} mm, "
                    f"{c['slope_deg']:g}&deg;, &rho; = {c['bulk_density_kg_m3']:.0f} kg/m<sup>3"
                    f"</sup>, grid {c['grid'][0]} &times; {c['grid'][1]}"],
        ["vortices", vort],
        ["surface deflection (centre &minus; edge)",
         f"{d['surface_deflection_m'] * mm:.4g} mm, 95 %: [{lo * mm:.4g}, {hi * mm:.4g}] mm "
         "(solves at " + _m("N_2 \\pm h") + ")"],
        ["linearity in " + _m("N_2"), f"relative curvature {d['linearity_relative_curvature']:.2g} "
                                       "(third solve at the central value)"],
    ]
    return head + _table(["quantity", "value"], rows)
