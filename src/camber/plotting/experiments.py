"""Figures of laboratory profile data and their fits (paper Figs. 4-5), Agg backend.

Every figure made from a data set whose ``source`` says "synthetic" carries the word SYNTHETIC
in its title and as a label on the axes, so that a figure cut out of a report cannot be mistaken
for measurements.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from camber.experiments.schema import run_labels, runs_of  # noqa: E402
from camber.plotting.png import png_bytes, save_png  # noqa: E402  (re-exported)

__all__ = ["is_synthetic", "profiles_figure", "collapse_figure", "shear_ratio_figure",
           "exponent_figure", "bootstrap_figure", "png_bytes", "save_png"]

_MM = 1e3


def is_synthetic(ds) -> bool:
    """True when the data set's ``source`` says it is synthetic."""
    return "synthetic" in str(ds.attrs.get("source", "")).lower()


def _label_provenance(fig, ds, title: str) -> None:
    """The figure's title; for synthetic data also "SYNTHETIC" in the title and a "synthetic"
    label above each panel's top-right corner (outside the data area, so no point is hidden)."""
    if is_synthetic(ds):
        fig.suptitle(f"{title}\nSYNTHETIC data (not measurements)", color="firebrick")
        for ax in fig.axes:
            ax.set_title("synthetic", loc="right", color="firebrick", fontsize=8)
    else:
        fig.suptitle(title)


def _run_colours(ds):
    runs = runs_of(ds)
    cmap = plt.get_cmap("viridis")
    return {r: cmap(k / max(len(runs) - 1, 1)) for k, r in enumerate(runs)}


def profiles_figure(ds):
    """Fig. 4: H(z) (upper, H_stop dashed) and U(z) (lower) for every run."""
    colours = _run_colours(ds)
    fig, (ax_h, ax_u) = plt.subplots(2, 1, figsize=(7, 7), sharex=True, constrained_layout=True)
    run = run_labels(ds)
    z, H, U = ds["z"].values * _MM, ds["H"].values * _MM, ds["U"].values * _MM
    Q = ds["flow_rate"].values * 1e3
    for r, c in colours.items():
        k = run == r
        order = np.argsort(z[k])
        label = f"{r} ({Q[k][0]:g} g/s)"
        ax_h.plot(z[k][order], H[k][order], ".-", color=c, ms=3, lw=0.8, label=label)
        ax_u.plot(z[k][order], U[k][order], ".-", color=c, ms=3, lw=0.8, label=label)
    if "H_stop_m" in ds.attrs:
        ax_h.axhline(ds.attrs["H_stop_m"] * _MM, ls="--", color="k", lw=1,
                     label=f"H_stop = {ds.attrs['H_stop_m'] * _MM:.3g} mm")
    ax_h.set_ylabel("H [mm]")
    ax_u.set_ylabel("U [mm/s]")
    ax_u.set_xlabel("z [mm]")
    ax_h.legend(fontsize=7, ncol=2)
    _label_provenance(fig, ds, "Cross-slope height and surface velocity (cf. paper Fig. 4)")
    return fig


def collapse_figure(ds, fits=(), mask=None, title="H against U: collapse and fits "
                                                   "(cf. paper Fig. 5)"):
    """Fig. 5: H against U for all runs, masked-out points hollow, fitted curves overlaid.

    ``fits`` is a sequence of (label, HeightVelocityFit); ``title`` names the fitted law, so
    that two collapse figures of one report are told apart.
    """
    colours = _run_colours(ds)
    fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    run = run_labels(ds)
    H, U = ds["H"].values * _MM, ds["U"].values * _MM
    keep = np.ones(U.size, bool) if mask is None else np.asarray(mask, bool)
    for r, c in colours.items():
        k = run == r
        ax.plot(U[k & keep], H[k & keep], "o", color=c, ms=3, label=r)
        if mask is not None:
            ax.plot(U[k & ~keep], H[k & ~keep], "o", mfc="none", color=c, ms=3)
    grid = np.linspace(max(U[U > 0].min(), 1e-3), U.max(), 300) / _MM
    styles = ["-", "--", "-.", ":"]
    for j, (label, fit) in enumerate(fits):
        ax.plot(grid * _MM, fit.height(grid) * _MM, styles[j % 4], color="0.25", lw=1.6,
                label=label)
    if "H_stop_m" in ds.attrs:
        ax.axhline(ds.attrs["H_stop_m"] * _MM, ls="--", color="k", lw=0.8, label="H_stop")
    ax.set_xlabel("U [mm/s]")
    ax.set_ylabel("H [mm]")
    if mask is not None:
        ax.plot([], [], "o", mfc="none", color="0.4", ms=3, label="outside validity mask")
    ax.legend(fontsize=7, ncol=2)
    _label_provenance(fig, ds, title)
    return fig


def shear_ratio_figure(ds, ratio, threshold):
    """The validity criterion H |U_z| / U against z per run, with the threshold."""
    colours = _run_colours(ds)
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    run = run_labels(ds)
    z = ds["z"].values * _MM
    shown = np.where(np.isfinite(ratio), ratio, np.nan)
    for r, c in colours.items():
        k = run == r
        order = np.argsort(z[k])
        ax.semilogy(z[k][order], shown[k][order], ".-", color=c, ms=3, lw=0.8, label=r)
    ax.axhline(threshold, color="firebrick", ls="--", label=f"threshold {threshold:g}")
    ax.set_xlabel("z [mm]")
    ax.set_ylabel("H |U_z| / U")
    ax.legend(fontsize=7, ncol=3)
    _label_provenance(fig, ds, "Validity of the thin-layer theory: |U_z| << U/H")
    return fig


def exponent_figure(ds, predicted, fitted, bound=None):
    """λ predicted by Eq. 20 over an N2 range, against the fitted λ with their 95 % intervals.

    ``predicted``: list of (N2, λ); ``fitted``: list of (label, value, (lo, hi)). λ > 0 for
    N2 < 0, so the λ axis is logarithmic and positive. Left: the theory's λ(N2) and its bound;
    right: each fitted λ as a point with its 95 % interval (error bar and shaded band across
    both panels), so that intervals narrower than the point still show as a band.
    """
    fig, (ax, fits_ax) = plt.subplots(1, 2, figsize=(7.5, 4.2), sharey=True,
                                      gridspec_kw={"width_ratios": [3, 1.4]},
                                      constrained_layout=True)
    values = [v for _, v, _ in fitted] + ([bound] if bound is not None else [])
    if predicted:
        n2, lam = np.array(predicted).T
        positive = lam > 0
        ax.plot(n2[positive], lam[positive], "k-", lw=1.5, label="theory: λ(N2), Eq. 20")
        values += list(lam[positive])
    for j, (label, value, (lo, hi)) in enumerate(fitted):
        colour = f"C{j}"
        for a in (ax, fits_ax):
            a.axhspan(lo, hi, color=colour, alpha=0.3, lw=0)
        fits_ax.errorbar([j], [value], yerr=[[value - lo], [hi - value]], fmt="o", ms=5,
                         color=colour, capsize=4, lw=1.5, label=label)
        fits_ax.annotate(f"{value:.3g}", (j, hi), textcoords="offset points", xytext=(0, 4),
                         ha="center", fontsize=7, color=colour)
    if bound is not None:
        for a in (ax, fits_ax):
            a.axhline(bound, color="firebrick", ls=":", lw=1.2)
        ax.plot([], [], color="firebrick", ls=":", label=f"bound m/(1 − 2m) = {bound:.3g}")
    positive = [v for v in values if v > 0]
    if positive:
        ax.set_ylim(min(positive) / 2, max(positive) * 2)
    ax.set_yscale("log")
    ax.set_xlabel("N2")
    ax.set_ylabel("λ")
    ax.legend(fontsize=7, loc="center left")
    fits_ax.set_xticks(range(len(fitted)))
    fits_ax.set_xticklabels([f"{j + 1}" for j in range(len(fitted))], fontsize=8)
    fits_ax.set_xlim(-0.6, len(fitted) - 0.4)
    fits_ax.set_xlabel("fit (95 % interval)")
    if fitted:
        fits_ax.legend([f"{j + 1}: {label}" for j, (label, _, _) in enumerate(fitted)],
                       fontsize=6, loc="lower center", handlelength=1)
    _label_provenance(fig, ds, "Height exponent λ: theory (Eq. 20) against the fitted λ")
    return fig


def bootstrap_figure(ds, fits):
    """Histograms of the bootstrap-over-runs lambda for each (label, fit) with a bootstrap."""
    fig, ax = plt.subplots(figsize=(7, 3.5), constrained_layout=True)
    for j, (label, fit) in enumerate(fits):
        if fit.bootstrap is None:
            continue
        col = fit.bootstrap.samples[:, fit.parameter_names.index("lambda")]
        ax.hist(col[np.isfinite(col)], bins=30, alpha=0.5, color=f"C{j}", label=label)
        ax.axvline(fit.parameter("lambda").value, color=f"C{j}")
    ax.set_xlabel("lambda (bootstrap over runs)")
    ax.set_ylabel("replicates")
    if any(fit.bootstrap is not None for _, fit in fits):
        ax.legend(fontsize=7)
    else:  # --bootstrap 0: say so instead of an empty legend
        ax.text(0.5, 0.5, "no bootstrap replicates (--bootstrap 0)", transform=ax.transAxes,
                ha="center", va="center")
    _label_provenance(fig, ds, "Bootstrap distribution of lambda")
    return fig
