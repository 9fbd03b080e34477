"""Figure 2 of the paper: restitution of impacts on the rigid bumpy bed."""
from __future__ import annotations

import matplotlib.pyplot as plt
from matplotlib.ticker import FuncFormatter
import numpy as np
import xarray as xr

from . import figure_style, panel_label


def fig02(law: xr.Dataset, spin: xr.Dataset | None = None):
    """Figure 2: (a) e and (b) e_y against the impact angle: measured means with standard
    errors, the fitted law (solid) and the paper's (dashed), as law.nc stores their curves.
    With spin (a spin_shots.nc dataset): the bed impacts of its DC run (dc_*: e_vec and e_y
    per impact-angle bin, delta-method standard errors) as squares, and the shots that
    arrive with that run's spin as triangles."""
    fit_to = law.attrs.get("fit_to", "e_vec")
    theta = law["impact_angle"].values
    has_dc = spin is not None and spin.sizes.get("dc_angle_bin", 0) > 0
    with figure_style():
        fig, (ax_a, ax_b) = plt.subplots(1, 2)
        label = {"e_vec": r"$|\langle v_{out}\rangle|/|v_{in}|$",
                 "e": r"$\langle|v_{out}|\rangle/|v_{in}|$"}
        other = "e" if fit_to == "e_vec" else "e_vec"
        ax_a.errorbar(theta, law[fit_to], yerr=law[fit_to + "_err"], fmt="o", ms=3.5,
                      color="C0", label=label[fit_to] + " (DEM)")
        ax_a.errorbar(theta, law[other], yerr=law[other + "_err"], fmt="s", ms=3, mfc="none",
                      color="C1", label=label[other] + " (DEM)")
        dc_label = spin_label = None
        if has_dc:
            dc_label = f"DC, $M = {float(spin.attrs['dc_hold_up']):.2g}$"
            ax_a.errorbar(spin["dc_impact_angle"], spin["dc_e_vec"], yerr=spin["dc_e_vec_err"],
                          fmt="s", ms=3, color="C2", label=label["e_vec"] + f" ({dc_label})")
        if spin is not None:
            spin_label = rf"shots, $\omega r/\xi_x = {float(spin.attrs['incoming_spin']):.2f}$"
            ax_a.errorbar(spin["impact_angle"], spin[fit_to], yerr=spin[fit_to + "_err"], fmt="^",
                          ms=3.5, color="C3", label=label[fit_to] + f" ({spin_label})")
        if "curve_angle" in law:
            curve = law["curve_angle"].values
            ax_a.plot(curve, law["law_e_curve"], "k-", label="fit")
            ax_a.plot(curve, law["paper_e_curve"], "k--", label="paper")
            ax_b.plot(curve, law["law_e_y_curve"], "k-", label="fit")
            ax_b.plot(curve, law["paper_e_y_curve"], "k--", label="paper")
        ax_a.set(xlabel=r"$\theta$ (deg)", ylabel="$e$", xlim=(0, 90))
        # legends below the panels, never over the data
        ax_a.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, fontsize="small")
        ax_b.errorbar(theta, law["e_y"], yerr=law["e_y_err"], fmt="o", ms=3.5, color="C0",
                      label="DEM")
        if dc_label is not None:
            ax_b.errorbar(spin["dc_impact_angle"], spin["dc_e_y"], yerr=spin["dc_e_y_err"],
                          fmt="s", ms=3, color="C2", label=dc_label)
        if spin_label is not None:
            ax_b.errorbar(spin["impact_angle"], spin["e_y"], yerr=spin["e_y_err"], fmt="^",
                          ms=3.5, color="C3", label=spin_label)
        ax_b.set(xlabel=r"$\theta$ (deg)", ylabel="$e_y$", xlim=(0, 90), ylim=(0, None))
        ax_b.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, fontsize="small")
        panel_label(ax_a, "a")
        panel_label(ax_b, "b")
    return fig


#: statistic -> (label, marker) of the work-precision figure; e is the fitted definition
_WORK_PRECISION_SERIES = {
    "e": ("$e$", "o"), "e_y": ("$e_y$", "s"), "a": ("$a$", "^"), "b": ("$b$", "v"),
    "a_y": ("$a_y$", "D"), "b_y": ("$b_y$", "P"),
}


def _decimal_log_ticks(axis):
    """Label a log axis in plain decimals, at 1, 2 and 5 times powers of ten, more of
    them the narrower the axis, so that a range within a decade still has labels."""
    def label(value, _):
        low, high = sorted(axis.get_view_interval())
        digits = range(1, 10) if high / low < 4 else (1, 2, 3, 5) if high / low < 10 else (1, 2, 5)
        mantissa = value / 10 ** np.floor(np.log10(value) + 1e-9)
        return f"{value:g}" if any(abs(mantissa - d) < 1e-6 for d in digits) else ""
    axis.set_major_formatter(FuncFormatter(label))
    axis.set_minor_formatter(FuncFormatter(label))


def _work_precision_panel(ax, wall_time, errors: dict, setting, default, symbol: str,
                          relative_uncertainty: float = 0.0):
    """One panel: error against wall time per statistic in the order of the settings,
    the settings written under the lowest series, the default marked by a dotted line."""
    for k, (name, (label, marker)) in enumerate(_WORK_PRECISION_SERIES.items()):
        yerr = relative_uncertainty * errors[name] if relative_uncertainty else None
        ax.errorbar(wall_time, errors[name], yerr=yerr, marker=marker, color=f"C{k}", ms=3.5,
                    lw=0.9, elinewidth=0.6, capsize=0, label=label)
    lowest = np.nanmin(np.array(list(errors.values())), axis=0)
    for x, y, value in zip(wall_time, lowest, setting):
        ax.annotate(f"{value:g}", (x, y), xytext=(0, -6), textcoords="offset points",
                    ha="center", va="top", fontsize=6.5, color="0.3")
    hit = np.flatnonzero(np.asarray(setting) == default)
    if hit.size:
        ax.axvline(wall_time[hit[0]], color="0.6", ls=":", lw=0.9, zorder=0)
        ax.annotate(f"default {symbol}", (wall_time[hit[0]], 0.98), xycoords=("data", "axes fraction"),
                    ha="center", va="top", fontsize=6.5, color="0.35",
                    bbox={"fc": "white", "ec": "none", "pad": 0.5})
    ax.set(xscale="log", yscale="log", xlabel="solver wall time (s)")
    ax.margins(x=0.1, y=0.2)
    _decimal_log_ticks(ax.xaxis)


def shot_work_precision(study: xr.Dataset):
    """Work-precision of the impact shots: (a) discretisation error |X(n_c) - X(n_ref)| of
    the same shots against the solver's wall time, with n_c beside the points; (b)
    statistical error (standard deviation over independent campaigns, bars: its own
    uncertainty) against the wall time of one campaign of N shots per angle, with N beside
    the points and N^-1/2 for comparison. For e, e_y the error is the largest over the
    angles; e is the definition the law is fitted to (attribute fit_to). The legend gives
    the measured order p (error ~ n_c^-p) and exponent q (error ~ N^q, with its standard
    error); the defaults of impact_shots are marked by dotted lines."""
    fit_to = study.attrs.get("fit_to", "e_vec")
    quantity = [str(q) for q in study["quantity"].values]

    def rows(name):
        """{series: values} of a variable on `quantity`; e is the fitted definition."""
        values = study[name].values
        return {s: values[quantity.index(fit_to if s == "e" else s)] for s in _WORK_PRECISION_SERIES}

    repeats = study.sizes["repeat"]
    with figure_style():
        fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(6.3, 3.0))
        _work_precision_panel(ax_a, study["discretisation_wall_time"].values,
                              rows("discretisation_error"), study["steps_per_contact"].values,
                              study.attrs.get("default_steps_per_contact"), "$n_c$")
        ax_a.set_ylabel(rf"discretisation error, vs $n_c$ = {study.attrs['reference_steps_per_contact']}")
        wall, errors = study["statistical_wall_time"].values, rows("statistical_error")
        _work_precision_panel(ax_b, wall, errors, study["shots_per_angle"].values,
                              study.attrs.get("default_shots_per_angle"), "$N$",
                              float(study.attrs.get("statistical_error_relative_uncertainty", 0.0)))
        counts = study["shots_per_angle"].values.astype(float)
        guide = max(np.nanmax(e) for e in errors.values()) * 2.5 * np.sqrt(counts[0] / counts)
        ax_b.plot(wall, guide, "k--", lw=0.8)
        ax_b.annotate(r"$\propto N^{-1/2}$", (wall[-1], guide[-1]), xytext=(0, 4),
                      textcoords="offset points", ha="right", va="bottom", fontsize=7)
        ax_b.set_ylabel(f"statistical error, std over {repeats} seeds")
        order, exponent = rows("discretisation_order"), rows("statistical_exponent")
        spread = rows("statistical_exponent_err")
        handles, _ = ax_a.get_legend_handles_labels()
        labels = [f"{label}: $p = {order[name]:.2f}$, $q = {exponent[name]:.2f} \\pm {spread[name]:.2f}$"
                  for name, (label, _) in _WORK_PRECISION_SERIES.items()]
        fig.legend(handles, labels, loc="outside upper center", ncols=3, fontsize=7,
                   handlelength=1.8, columnspacing=1.5)
        panel_label(ax_a, "a")
        panel_label(ax_b, "b")
    return fig
