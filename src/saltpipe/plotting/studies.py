"""Figures of the studies beyond the paper's model (results/studies/): one function per
study, taking its datasets and returning a Figure."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.ticker import NullFormatter

from . import (HOLD_UP_LABEL, FLUX_LABEL, TEXT_WIDTH, decimal_log_ticks, figure_style, law_band,
               legend_below, panel_label, scaled)

#: arm of the fluid-torque study -> (label, colour, marker)
TORQUE_ARMS = {"none": ("DC, no fluid torque (eq. 2.13)", "C1", "s"),
               "stokes": ("DC, Stokes fluid torque", "C2", "D")}
PT_COLOR = "C0"

#: panels of the fluid-torque figure: (DC variable, PT variable, axis label, log y)
_TORQUE_PANELS = (
    ("flux", "pt_stable_flux", FLUX_LABEL, True),
    ("jump_height", "pt_stable_jump_height", scaled("H", "length"), False),
    ("jump_length", "pt_stable_jump_length", scaled("L", "length"), True),
    ("particle_stress_bed", "pt_stable_particle_stress_bed", scaled("s(0)", "stress"), True),
    ("small_angle_e", "pt_stable_e", None, False),
    ("small_angle_impact_spin", None, None, False),
)


def fluid_torque_study(study: xr.Dataset):
    """The fluid-torque study (results/studies/fluid_torque/<case>.nc) against M: Q, H, L,
    s(0), the restitution e of the DC bounces at small impact angles and their median spin
    at arrival omega r / xi_x, for both arms (with their statistical errors) and the stable
    numerical PT at the same hold-ups (a line; for e, the PT's rebound law at its own
    impact angle)."""
    angle = float(study.attrs.get("small_impact_angle", 5.0))
    labels = {"small_angle_e": rf"$e$, impacts below ${angle:g}^\circ$",
              "small_angle_impact_spin": rf"$\omega r / \xi_x^-$ at arrival (${angle:g}^\circ$)"}
    with figure_style():
        fig, axes = plt.subplots(3, 2, figsize=(TEXT_WIDTH, 6.2))
        for k, (ax, (name, pt_name, label, logy)) in enumerate(zip(axes.flat, _TORQUE_PANELS)):
            for i, arm in enumerate(study["fluid_torque"].values):
                arm = str(arm)
                text, color, marker = TORQUE_ARMS.get(arm, (arm, f"C{i + 3}", "o"))
                row = study.sel(fluid_torque=arm)
                x = row["hold_up"].values.astype(float)
                y = row[name].values.astype(float)
                err = (row[name + "_err"].values.astype(float) if name + "_err" in row
                       else np.zeros(y.size))
                err = np.where(np.isfinite(err), err, 0.0)
                keep = np.isfinite(x) & np.isfinite(y) & (x > 0)
                lower = np.minimum(err, 0.9 * np.abs(y)) if logy else err
                # the arms side by side: a small shift in M so that the bars do not overlap
                shift = 1.0 + 0.04 * (i - 0.5)
                ax.errorbar(x[keep] * shift, y[keep], yerr=(lower[keep], err[keep]), fmt=marker,
                            color=color, ms=3.5, elinewidth=0.6, capsize=1.5, label=text, zorder=3)
            if pt_name is not None and pt_name in study:
                x = study.sel(fluid_torque=str(study["fluid_torque"].values[0]))["hold_up"].values
                y = study[pt_name].values.astype(float)
                keep = np.isfinite(x) & np.isfinite(y) & (x > 0)
                ax.plot(x[keep], y[keep], "-", color=PT_COLOR, lw=1.0, label="numerical PT, stable")
            if name == "small_angle_impact_spin":
                ax.axhline(-1.0, color="0.5", ls=":", lw=0.8, label="rolling")
                ax.axhline(0.0, color="0.5", ls="-", lw=0.5)
            ax.set(xscale="log", xlabel=HOLD_UP_LABEL, ylabel=label or labels[name])
            _decade_at_least(ax, study["hold_up"].values)
            ax.xaxis.set_minor_formatter(NullFormatter())
            if logy:
                ax.set_yscale("log")
                decimal_log_ticks(ax.yaxis)
            panel_label(ax, "abcdef"[k])
        legend_below(fig, ncols=2, fontsize=7)
        St, Sh = study.attrs.get("St"), study.attrs.get("Sh")
        if St is not None and Sh is not None:
            fig.suptitle(f"Fluid torque on the spin: St = {float(St):g}, Sh = {float(Sh):g}",
                         fontsize=9)
    return fig


def _decade_at_least(ax, hold_ups):
    """An M axis spanning at least a decade around the runs (so that it has labelled ticks)."""
    m = np.asarray(hold_ups, float).ravel()
    m = m[np.isfinite(m) & (m > 0)]
    if m.size and m.max() < 10 * m.min():
        mid = np.sqrt(m.min() * m.max())
        ax.set_xlim(mid / 4.0, mid * 4.0)


#: the laws of the law-uncertainty study beside its samples -> (label, marker, colour)
LAWS = {"fitted": ("fitted law", "*", "k"), "paper": ("paper's law", "D", "C3")}


def law_uncertainty_study(study: xr.Dataset):
    """The law-uncertainty study (results/studies/law_uncertainty/<case>.nc), one point per
    bootstrap sample of the rebound law, the fitted law and the paper's: (a) the numerical
    PT's fold, Q there against M_max, the samples' 95 % range of M_max shaded; (b) M_max
    against the analytical Sh_c St^2 at the case's St (the same at every St), the samples'
    95 % range of Sh_c St^2 shaded."""
    St = float(study.attrs.get("St", np.nan))
    scale = St ** 2
    with figure_style():
        fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(TEXT_WIDTH, 2.9))
        ok = study["status"].values == 0
        fold = study["fold_hold_up"].values[ok]
        for ax, x, name, factor, what in (
                (ax_a, fold, "fold_hold_up", 1.0, r"$M_{max}$"),
                (ax_b, study["case_critical_shields"].values[ok] * scale, "case_critical_shields",
                 scale, r"$Sh_c\,\mathrm{St}^2$")):
            ax.axvspan(float(study[f"{name}_q025"]) * factor, float(study[f"{name}_q975"]) * factor,
                       color=PT_COLOR, alpha=0.15, lw=0, label=f"95 % of the fits: {what}")
            y = study["fold_flux"].values[ok] if ax is ax_a else fold
            ax.plot(x, y, "o", color=PT_COLOR, ms=3, alpha=0.7, label="bootstrap fits of the law")
        for law, (label, marker, color) in LAWS.items():
            fold_law = float(study[f"{law}_fold_hold_up"])
            ax_a.plot([fold_law], [float(study[f"{law}_fold_flux"])], marker, color=color, ms=6,
                      label=label, zorder=3)
            ax_b.plot([float(study[f"{law}_case_critical_shields"]) * scale], [fold_law], marker,
                      color=color, ms=6, label=label, zorder=3)
        ax_a.set(xlabel=scaled(r"M_{max}", "hold_up"), ylabel=scaled("Q", "flux") + " at the fold")
        ax_b.set(xlabel=rf"analytical $Sh_c\,\mathrm{{St}}^2$ (St = {St:g})",
                 ylabel=scaled(r"M_{max}", "hold_up"))
        for ax in (ax_a, ax_b):
            ax.ticklabel_format(axis="both", style="sci", scilimits=(-2, 4))
            ax.margins(0.12)
        panel_label(ax_a, "a")
        panel_label(ax_b, "b")
        legend_below(fig, ncols=3, fontsize=7)
        fig.suptitle(f"Rebound-law uncertainty: St = {St:g}, Sh = "
                     f"{float(study.attrs.get('Sh', np.nan)):g}, {int(study.sizes['sample'])} "
                     "bootstrap fits", fontsize=9)
    return fig
