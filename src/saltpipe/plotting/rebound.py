"""Figure 2 of the paper: restitution of impacts on the rigid bumpy bed."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from ..params import ReboundLaw
from ..rebound import restitution, vertical_restitution
from . import figure_style, panel_label


def _law(ds: xr.Dataset, prefix: str) -> ReboundLaw:
    a, b, a_y, b_y = (float(ds[prefix + c]) for c in ("a", "b", "a_y", "b_y"))
    return ReboundLaw(a=a, b=b, a_y=a_y, b_y=a_y - a + b)


def fig02(law: xr.Dataset):
    """Figure 2: (a) e and (b) e_y against the impact angle: measured means with standard
    errors, the fitted laws (solid) and the paper's (dashed)."""
    fit_to = law.attrs.get("fit_to", "e_vec")
    theta = law["impact_angle"].values
    curve = np.linspace(max(0.5, 0.8 * theta.min()), 90.0, 300)
    s = np.sin(np.radians(curve))
    fitted, paper = _law(law, ""), _law(law, "paper_")
    with figure_style():
        fig, (ax_a, ax_b) = plt.subplots(1, 2)
        label = {"e_vec": r"$|\langle v_{out}\rangle|/|v_{in}|$",
                 "e": r"$\langle|v_{out}|\rangle/|v_{in}|$"}
        other = "e" if fit_to == "e_vec" else "e_vec"
        ax_a.errorbar(theta, law[fit_to], yerr=law[fit_to + "_err"], fmt="o", ms=3.5,
                      color="C0", label=label[fit_to] + " (DEM)")
        ax_a.errorbar(theta, law[other], yerr=law[other + "_err"], fmt="s", ms=3, mfc="none",
                      color="C1", label=label[other] + " (DEM)")
        ax_a.plot(curve, restitution(fitted, s), "k-", label="fit")
        ax_a.plot(curve, restitution(paper, s), "k--", label="paper")
        ax_a.set(xlabel=r"$\theta$ (deg)", ylabel="$e$", xlim=(0, 90))
        ax_a.legend(loc="lower left")
        ax_b.errorbar(theta, law["e_y"], yerr=law["e_y_err"], fmt="o", ms=3.5, color="C0",
                      label="DEM")
        ax_b.plot(curve, vertical_restitution(fitted, s), "k-", label="fit")
        ax_b.plot(curve, vertical_restitution(paper, s), "k--", label="paper")
        ax_b.set(xlabel=r"$\theta$ (deg)", ylabel="$e_y$", xlim=(0, 90), ylim=(0, None))
        ax_b.legend(loc="upper right")
        panel_label(ax_a, "a")
        panel_label(ax_b, "b")
    return fig
