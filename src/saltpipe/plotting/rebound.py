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


def dc_restitution(run: xr.Dataset, edges=None, bins: int = 12, min_count: int = 10) -> dict:
    """Restitution of the bed impacts of a DC run, binned by the impact angle
    theta = atan(-v_y,in/v_x,in) (degrees).

    Per bin: e_vec = |<v_out>|/<|v_in|> and e_y = -<v_y,out>/<v_y,in>, with standard errors
    by the delta method (first-order propagation of the sample covariance of the per-bounce
    velocities, divided by n, through the ratio of means). The default edges are `bins`
    log-spaced edges between the smallest theta and 90 degrees. Only bins with at least
    min_count bounces are returned. Returns arrays impact_angle (the bin's mean theta),
    e_vec, e_vec_err, e_y, e_y_err and count.
    """
    ivx, ivy, ovx, ovy = (np.asarray(run[f"per_bounce_{k}"].values, float)
                          for k in ("impact_vx", "impact_vy", "rebound_vx", "rebound_vy"))
    ok = np.isfinite(ivx) & np.isfinite(ivy) & np.isfinite(ovx) & np.isfinite(ovy) & (ivy < 0)
    ivx, ivy, ovx, ovy = ivx[ok], ivy[ok], ovx[ok], ovy[ok]
    theta = np.degrees(np.arctan2(-ivy, ivx))
    names = ("impact_angle", "e_vec", "e_vec_err", "e_y", "e_y_err", "count")
    out = {k: [] for k in names}
    if theta.size == 0:
        return {k: np.array(v, float) for k, v in out.items()}
    if edges is None:
        low = max(float(theta.min()), 0.1)
        edges = np.geomspace(low, 90.0, bins + 1) if low < 90.0 else np.array([low, 90.0])
        edges[0], edges[-1] = theta.min(), max(90.0, theta.max())
    which = np.digitize(theta, edges[1:-1])
    for k in range(len(edges) - 1):
        pick = which == k
        n = int(pick.sum())
        if n < min_count:
            continue
        speed_in = np.hypot(ivx[pick], ivy[pick])
        sample = np.stack([ovx[pick], ovy[pick], speed_in, ivy[pick]])
        mean, cov = sample.mean(axis=1), np.cov(sample) / n
        mx, my, ms, miy = mean
        norm = np.hypot(mx, my)
        e_vec = norm / ms
        grad_vec = np.array([mx / (norm * ms), my / (norm * ms), -norm / ms ** 2, 0.0])
        e_y = -my / miy
        grad_y = np.array([0.0, -1.0 / miy, 0.0, my / miy ** 2])
        for key, value in (("impact_angle", theta[pick].mean()), ("e_vec", e_vec),
                           ("e_vec_err", np.sqrt(grad_vec @ cov @ grad_vec)), ("e_y", e_y),
                           ("e_y_err", np.sqrt(grad_y @ cov @ grad_y)), ("count", n)):
            out[key].append(value)
    return {k: np.array(v, float) for k, v in out.items()}


def fig02(law: xr.Dataset, dc_run: xr.Dataset | None = None):
    """Figure 2: (a) e and (b) e_y against the impact angle: measured means with standard
    errors, the fitted laws (solid) and the paper's (dashed). With a DC run dataset dc_run,
    the restitution of its bed impacts (:func:`dc_restitution`: e_vec and e_y per impact-angle
    bin of at least 10 bounces, delta-method standard errors) as squares."""
    fit_to = law.attrs.get("fit_to", "e_vec")
    theta = law["impact_angle"].values
    dc = dc_restitution(dc_run) if dc_run is not None else None
    low = theta.min() if dc is None or dc["impact_angle"].size == 0 else \
        min(theta.min(), dc["impact_angle"].min())
    curve = np.linspace(max(0.5, 0.8 * low), 90.0, 300)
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
        dc_label = None
        if dc is not None and dc["count"].size:
            dc_label = f"DC, $M = {float(dc_run['hold_up']):.2g}$"
            ax_a.errorbar(dc["impact_angle"], dc["e_vec"], yerr=dc["e_vec_err"], fmt="s", ms=3,
                          color="C2", label=label["e_vec"] + f" ({dc_label})")
        ax_a.plot(curve, restitution(fitted, s), "k-", label="fit")
        ax_a.plot(curve, restitution(paper, s), "k--", label="paper")
        ax_a.set(xlabel=r"$\theta$ (deg)", ylabel="$e$", xlim=(0, 90))
        ax_a.legend(loc="lower left")
        ax_b.errorbar(theta, law["e_y"], yerr=law["e_y_err"], fmt="o", ms=3.5, color="C0",
                      label="DEM")
        ax_b.plot(curve, vertical_restitution(fitted, s), "k-", label="fit")
        ax_b.plot(curve, vertical_restitution(paper, s), "k--", label="paper")
        if dc_label is not None:
            ax_b.errorbar(dc["impact_angle"], dc["e_y"], yerr=dc["e_y_err"], fmt="s", ms=3,
                          color="C2", label=dc_label)
        ax_b.set(xlabel=r"$\theta$ (deg)", ylabel="$e_y$", xlim=(0, 90), ylim=(0, None))
        ax_b.legend(loc="upper right")
        panel_label(ax_a, "a")
        panel_label(ax_b, "b")
    return fig
