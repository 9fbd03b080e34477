"""Figures of the studies beyond the paper's model (results/studies/): one function per
study, taking its datasets and returning a Figure."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.ticker import NullFormatter

from . import (HOLD_UP_LABEL, FLUX_LABEL, TEXT_WIDTH, decimal_log_ticks, figure_style, legend_below,
               panel_label, scaled)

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


def threshold_study(study: xr.Dataset):
    """The threshold study (results/studies/threshold/<case>.nc) against M: (a) the frozen
    fraction, seed mean +- 2 standard errors, at the bisection's midpoints and the grid's
    hold-ups, with dc.deposition_fraction, the bracket after each step, M_c +- error and the
    PT fold; (b) Q(M) of the same points with the quadratic fit and the M of the largest Q
    +- error."""
    M = study["point_hold_up"].values.astype(float)
    grid = study["point_from_grid"].values.astype(bool)
    used = study["point_in_fit"].values.astype(bool)
    m_c, m_c_err = float(study["critical_hold_up"]), float(study["critical_hold_up_err"])
    fold = float(study["pt_fold_hold_up"])
    with figure_style():
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(TEXT_WIDTH, 5.8))
        phi = study["point_frozen_fraction"].values.astype(float)
        phi_err = 2.0 * np.nan_to_num(study["point_frozen_fraction_err"].values.astype(float))
        for mask, marker, color, label in ((~grid, "o", "C3", "threshold study (seed mean ± 2 SE)"),
                                           (grid, "s", "C1", "fixed DC grid")):
            top.errorbar(M[mask], phi[mask], yerr=phi_err[mask], fmt=marker, color=color, ms=3.5,
                         elinewidth=0.7, capsize=1.5, label=label, zorder=3)
        threshold = float(study.attrs.get("deposition_fraction", np.nan))
        top.axhline(threshold, color="0.3", ls="--", lw=0.8, label="dc.deposition_fraction")
        steps = study["bisection_step"].values
        level = np.linspace(0.95, 0.6, max(len(steps), 1))
        for k, step in enumerate(steps):
            lo, hi = float(study["bracket_lower"].values[k]), float(study["bracket_upper"].values[k])
            top.plot([lo, hi], [level[k]] * 2, "-", color="0.6", lw=2.0,
                     transform=top.get_xaxis_transform(), label="bracket after each step" if k == 0 else None)
            top.annotate(str(int(step)), (hi, level[k]), xytext=(2, 0), textcoords="offset points",
                         xycoords=("data", "axes fraction"), fontsize=6, ha="left", va="center")
        for ax in (top, bottom):
            if np.isfinite(m_c):
                ax.axvspan(m_c - m_c_err, m_c + m_c_err, color="C3", alpha=0.15, lw=0,
                           label=r"onset $M_c$" if ax is top else None)
            if np.isfinite(fold):
                ax.axvline(fold, color=PT_COLOR, ls=":", lw=1.0,
                           label=r"numerical PT fold $M_\mathrm{max}$" if ax is top else None)
        # (a) over the initial bracket, where the bisection works; (b) over every run
        lo = float(study.attrs.get("initial_bracket_lower", np.nanmin(M)))
        hi = float(study.attrs.get("initial_bracket_upper", np.nanmax(M)))
        top.set(xscale="log", xlim=(lo / 1.15, hi * 1.15), xlabel=HOLD_UP_LABEL,
                ylabel="frozen fraction of the hold-up")
        decimal_log_ticks(top.xaxis)
        Q = study["point_flux"].values.astype(float)
        Q_err = np.nan_to_num(study["point_flux_err"].values.astype(float))
        for mask, marker, color in ((~grid, "o", "C3"), (grid, "s", "C1")):
            for fit_mask, face in ((used, color), (~used, "none")):
                pick = mask & fit_mask
                bottom.errorbar(M[pick], Q[pick], yerr=Q_err[pick], fmt=marker, color=color,
                                mfc=face, ms=3.5, elinewidth=0.7, capsize=1.5, zorder=3)
        c = study["flux_fit_coefficient"].values.astype(float)
        if used.sum() >= 3 and np.all(np.isfinite(c)):
            x = np.linspace(np.log(M[used].min()), np.log(M[used].max()), 100)
            bottom.plot(np.exp(x), c[0] + c[1] * x + c[2] * x * x, "-", color="C0", lw=1.0,
                        label="quadratic fit in ln M")
        m_q, m_q_err = float(study["largest_flux_hold_up"]), float(study["largest_flux_hold_up_err"])
        if np.isfinite(m_q):
            bottom.axvspan(max(m_q - m_q_err, M.min() / 2), m_q + m_q_err, color="C0", alpha=0.15,
                           lw=0, label="M of the largest Q")
        bottom.set(xscale="log", xlabel=HOLD_UP_LABEL, ylabel=FLUX_LABEL)
        _decade_at_least(bottom, M)
        bottom.xaxis.set_minor_formatter(NullFormatter())
        panel_label(top, "a")
        panel_label(bottom, "b")
        legend_below(fig, ncols=2, fontsize=7)
        St, Sh = study.attrs.get("St"), study.attrs.get("Sh")
        if St is not None and Sh is not None:
            fig.suptitle(f"Onset of deposition: St = {float(St):g}, Sh = {float(Sh):g}", fontsize=9)
    return fig
