"""Figures of ``camber dem shear`` (μ, φ, N1, N2 against I, and the series with the transient)
of ``camber dem chute`` (the depth profiles and the kinetic-energy series), and of
``camber calibrate`` (the fitted laws over the DEM points with their 95 % bands)."""

from __future__ import annotations

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

from camber.plotting.png import png_bytes  # noqa: E402

__all__ = ["render_shear_figure", "render_calibration_figure", "render_chute_figure"]

_PANELS = (("friction_coefficient", r"$\mu = \sigma_{xy}/p$"),
           ("volume_fraction", r"$\phi$"),
           ("n1", r"$N_1 = (\sigma_{xx}-\sigma_{yy})/p$"),
           ("n2", r"$N_2 = (\sigma_{yy}-\sigma_{zz})/p$"))


def render_shear_figure(ds) -> bytes:
    """PNG: the four steady averages against the measured I (± 2 standard errors), and for each
    run μ(strain) by block with the discarded transient shaded."""
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), constrained_layout=True)
    I = ds["inertial_number_measured"].values
    for ax, (name, label) in zip(axes.flat[[0, 1, 3, 4]], _PANELS, strict=True):
        ax.errorbar(I, ds[name].values, yerr=2 * ds[name + "_stderr"].values, fmt="o",
                    capsize=3)
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(r"$I = \dot\gamma d\sqrt{\rho_s/p}$")
        ax.set_ylabel(label)
    ax = axes[0, 2]
    for i in range(ds.sizes["inertial_number"]):
        row = ds.isel(inertial_number=i)
        s = row["stress"]
        mu = s.sel(component="xy") / -s.sel(component="zz")
        (line,) = ax.plot(row["sample_strain"], mu, lw=0.6,
                          label=f"I = {float(row.inertial_number):g}")
        ax.axvspan(0, float(row["transient_strain"]), color=line.get_color(), alpha=0.12)
    ax.set_xlabel("strain")
    ax.set_ylabel(r"block $\mu$ (shaded: transient)")
    ax.legend(fontsize=7)
    ax = axes[1, 2]
    for i in range(ds.sizes["inertial_number"]):
        row = ds.isel(inertial_number=i)
        s = row["stress"]
        P = -(s.sel(component="xx") + s.sel(component="yy") + s.sel(component="zz")) / 3
        ax.plot(row["sample_strain"], P, lw=0.6)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xlabel("strain")
    ax.set_ylabel(r"block mean pressure $P/P_0$")
    fig.suptitle(f"camber dem shear: N = {ds.attrs.get('dem_particles')}, "
                 f"mu_p = {ds.attrs.get('dem_friction')}, seed {ds.attrs.get('dem_seed')} "
                 "(LAMMPS; error bars 2 s.e.)", fontsize=10)
    return png_bytes(fig, dpi=120)


def render_calibration_figure(points: dict, fits: dict) -> bytes:
    """PNG: each quantity's DEM points (± 1.96 s.e.) and its chosen law with the 95 % band.

    ``points[name] = (I, y, stderr)``; ``fits[name] = (I_grid, best, low, high, label)``.
    """
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), constrained_layout=True)
    for ax, (name, label) in zip(axes.flat, _PANELS, strict=True):
        if name not in points:
            ax.set_visible(False)
            continue
        I, y, e = points[name]
        ax.errorbar(I, y, yerr=1.96 * np.asarray(e), fmt="o", capsize=3, label="DEM (camber)")
        grid, best, low, high, law = fits[name]
        ax.plot(grid, best, label=law)
        ax.fill_between(grid, low, high, alpha=0.25, label="95 % band")
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(r"$I = \dot\gamma d\sqrt{\rho_s/p}$")
        ax.set_ylabel(label)
        ax.legend(fontsize=7)
    fig.suptitle("camber calibrate: laws fitted to camber dem shear measurements", fontsize=10)
    return png_bytes(fig, dpi=120)


def render_chute_figure(ds) -> bytes:
    """PNG of a ``camber dem chute`` file: u, φ, σ_xy against the weight integral, μ, I, N1 and
    N2 against the height (± 2 standard errors), and the kinetic energy per grain against time
    with the discarded transient shaded."""
    fig, axes = plt.subplots(2, 4, figsize=(15, 7), constrained_layout=True)
    y = ds["height"].values
    panels = (("velocity", r"$u\ /\ (gd)^{1/2}$"), ("volume_fraction", r"$\phi$"),
              ("stress_xy", r"$\sigma_{xy}\ /\ \rho_s g d$"),
              ("friction_coefficient", r"$\mu = \sigma_{xy}/p$"),
              ("inertial_number", r"$I$"), ("n1", r"$N_1$"), ("n2", r"$N_2$"))
    for ax, (name, label) in zip(axes.flat, panels, strict=False):
        ax.errorbar(ds[name].values, y, xerr=2 * ds[name + "_stderr"].values, fmt="o-",
                    ms=3, capsize=2)
        ax.set_xlabel(label)
        ax.set_ylabel("height above the base / d")
    axes.flat[2].plot(ds["weight_shear_stress"].values - ds["momentum_rate"].values, y, "k--",
                      lw=1, label=r"$\rho_s g \sin\theta \int_y \phi\,dy'$ − d/dt$\int_y \phi u$")
    axes.flat[2].legend(fontsize=7)
    ax = axes.flat[7]
    ax.plot(ds["time"].values, ds["kinetic_energy"].values, lw=0.8)
    ax.axvspan(0, float(ds["transient_time"]), color="C1", alpha=0.15)
    ax.set_xlabel(r"time / $(d/g)^{1/2}$")
    ax.set_ylabel("kinetic energy per grain (shaded: transient)")
    steady = "steady" if float(ds["steady"]) else "NOT steady"
    fig.suptitle(f"camber dem chute: slope {ds.attrs.get('dem_slope')} deg, H = "
                 f"{ds.attrs.get('dem_height')} d, {int(ds['flowing_grains'])} grains, seed "
                 f"{ds.attrs.get('dem_seed')} ({steady}; LAMMPS; error bars 2 s.e.)", fontsize=10)
    return png_bytes(fig, dpi=120)
