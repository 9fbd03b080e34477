"""Figures 3-8 and 14 of the paper, PT parts: numerical solution as circles (stable branch
filled, unstable open), analytical solution as lines (stable solid, unstable dashed)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from . import figure_style, panel_label


def _series(ds: xr.Dataset, name: str):
    x, y = ds["hold_up"].values, ds[name].values
    stable = ds["stable"].values.astype(bool) if "stable" in ds else np.ones(x.size, bool)
    keep = np.isfinite(x) & np.isfinite(y) & (x > 0)
    return x[keep], y[keep], stable[keep]


def _against_hold_up(ax, analytic: xr.Dataset, numeric: xr.Dataset, name: str, label: str,
                     every: int = 3):
    x, y, stable = _series(analytic, name)
    for mask, style, lab in ((stable, "k-", "analytical, stable"), (~stable, "k--", "analytical, unstable")):
        ax.plot(np.where(mask, x, np.nan), np.where(mask, y, np.nan), style, lw=1.0, label=lab)
    x, y, stable = _series(numeric, name)
    pick = np.zeros(x.size, bool)
    pick[::every] = True
    ax.plot(x[pick & stable], y[pick & stable], "o", color="C0", ms=3.5, label="numerical, stable")
    ax.plot(x[pick & ~stable], y[pick & ~stable], "o", color="C0", mfc="none", ms=3.5,
            label="numerical, unstable")
    ax.set(xscale="log", xlabel="$M$", ylabel=label)


def _pair(analytic, numeric, names, labels, logy=(False, False)):
    with figure_style():
        fig, axes = plt.subplots(1, 2)
        for ax, name, label, log, letter in zip(axes, names, labels, logy, "ab"):
            _against_hold_up(ax, analytic, numeric, name, label)
            if log:
                ax.set_yscale("log")
            panel_label(ax, letter)
        axes[0].legend(loc="best")
    return fig


def fig03(analytic: xr.Dataset, numeric: xr.Dataset):
    """Figure 3: Q against M (St = 100, Sh = 0.05 in the paper)."""
    with figure_style():
        fig, ax = plt.subplots(figsize=(3.4, 2.8))
        _against_hold_up(ax, analytic, numeric, "flux", "$Q$")
        ax.set_yscale("log")
        ax.legend(loc="lower right")
    return fig


def fig04(analytic, numeric):
    """Figure 4: (a) impact angle, (b) impact speed against M."""
    return _pair(analytic, numeric, ("impact_angle", "impact_speed"),
                 (r"$\theta$ (deg)", r"$|\xi^-(0)|$"))


def fig05(analytic, numeric):
    """Figure 5: (a) jump height H, (b) jump length L against M."""
    return _pair(analytic, numeric, ("jump_height", "jump_length"), ("$H$", "$L$"), (True, True))


def fig06(analytic, numeric):
    """Figure 6: (a) concentration c(0), (b) particle shear stress s(0) at the bed against M."""
    return _pair(analytic, numeric, ("concentration_bed", "particle_stress_bed"),
                 ("$c(0)$", "$s(0)$"), (True, True))


def _profiles(numeric: xr.Dataset, names, labels, xlog=(False, False)):
    with figure_style():
        fig, axes = plt.subplots(1, 2)
        for k, hold_up in enumerate(numeric["profile_hold_up"].values):
            height = numeric["height_fraction"].values * float(numeric["profile_jump_height"][k])
            for ax, name in zip(axes, names):
                ax.plot(numeric["profile_" + name].values[k], height, color=f"C{k}",
                        label=f"$M = {hold_up:.2g}$")
        for ax, label, log, letter in zip(axes, labels, xlog, "ab"):
            ax.set(xlabel=label, ylabel="$y$", ylim=(0, None))
            if log:
                ax.set_xscale("log")
            panel_label(ax, letter)
        axes[0].legend(loc="upper left")
    return fig


def fig07(numeric):
    """Figure 7: profiles of (a) the fluid velocity U and (b) the mean particle velocity
    xi_x at the configured hold-ups (numerical PT)."""
    return _profiles(numeric, ("fluid_velocity", "particle_vx"), ("$U$", r"$\xi_x$"))


def fig08(numeric):
    """Figure 8: profiles of (a) the concentration c and (b) the particle shear stress s."""
    return _profiles(numeric, ("concentration", "particle_stress"), ("$c$", "$s$"), (True, False))


def fig14(numerics: list, analytics: list):
    """Figure 14: Q against M on the stable numerical branch for several (St, Sh), with the
    small-M law (C7) dashed."""
    markers = "sov^D"
    with figure_style():
        fig, ax = plt.subplots(figsize=(3.6, 2.9))
        for k, (nu, an) in enumerate(zip(numerics, analytics)):
            if nu.sizes.get("rebound_vy", 0) == 0:
                continue
            x, y, stable = _series(nu, "flux")
            # the members crowd towards M = 0 at the end: show three decades below M_max
            stable &= x > 1e-3 * x.max()
            label = f"St = {nu.attrs['St']:g}, Sh = {nu.attrs['Sh']:g}"
            ax.plot(x[stable][::2], y[stable][::2], markers[k % 5], mfc="none", color=f"C{k}",
                    ms=3.5, label=label)
            slope = float(an["flux_per_hold_up_c7"])
            span = np.geomspace(x[stable].min(), x[stable].max(), 50)
            ax.plot(span, slope * span, "--", color=f"C{k}", lw=0.9)
        ax.set(xscale="log", yscale="log", xlabel="$M$", ylabel="$Q$")
        ax.legend(loc="lower right")
    return fig


def work_precision(study: xr.Dataset):
    """Relative error of (a) M and (b) Q against wall time for each method and member,
    against the finest shooting solution (not drawn); the default settings are ringed."""
    with figure_style():
        fig, axes = plt.subplots(1, 2)
        methods = [str(m) for m in study["method"].values]
        members = [str(m) for m in study["member"].values]
        tol_default = study.attrs.get("default_tolerance")
        nodes_default = study.attrs.get("default_initial_nodes")
        for ax, name, letter in zip(axes, ("hold_up_error", "flux_error"), "ab"):
            for k, (method, member) in enumerate(sorted(set(zip(methods, members)))):
                pick = np.array([(a, b) == (method, member) for a, b in zip(methods, members)])
                pick &= study[name].values > 0       # the reference itself has no error
                err = study[name].values[pick]
                ax.plot(study["wall_time"].values[pick], err, "o" if method == "collocation" else "s",
                        color=f"C{k}", ms=3.5, label=f"{method}, {member}")
            default = np.array([m == "collocation" for m in methods]) & \
                (study["tolerance"].values == tol_default) & (study["initial_nodes"].values == nodes_default)
            ax.plot(study["wall_time"].values[default], np.maximum(study[name].values[default], 1e-16),
                    "o", mfc="none", mec="k", ms=8, label="default")
            ax.set(xscale="log", yscale="log", xlabel="wall time (s)",
                   ylabel="relative error of " + ("$M$" if letter == "a" else "$Q$"))
            panel_label(ax, letter)
        axes[0].legend(loc="upper right", fontsize=6.5)
    return fig
