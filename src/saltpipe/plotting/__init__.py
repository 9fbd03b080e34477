"""Figures of the paper: figNN(datasets) -> matplotlib Figure. No paths, no rcParams inline:
the shared style is style.mplstyle, applied by :func:`figure_style`."""
from __future__ import annotations

import logging
from contextlib import contextmanager
from importlib import resources
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402

log = logging.getLogger("saltpipe.plotting")

#: width of the Journal of Fluid Mechanics' text block, in inches: 32 pc (jfm.cls, Cambridge
#: University Press's LaTeX class for the journal: \setlength\textwidth{32pc}; 1 pc = 12 pt,
#: 72.27 pt to the inch). JFM sets one column, so a figure drawn this wide prints 1:1 at the
#: column width; the house style's default figure width (style.mplstyle) is this.
TEXT_WIDTH = 32 * 12 / 72.27

#: the paper's scales (§2: d, rho_p and the reduced gravity g'), as written after the "/" of
#: an axis label: an axis of a scaled quantity says its scale (see :func:`scaled`)
SCALES = {"length": "d", "velocity": r"\sqrt{g'd}", "stress": r"(\rho_p g'd)",
          "hold_up": r"(\rho_p d)", "flux": r"(\rho_p d\sqrt{g'd})"}


def scaled(symbol: str, scale: str) -> str:
    """Axis label of a quantity in the paper's scaling, e.g. scaled("H", "length") is
    "$H/d$" and scaled("Q", "flux") is "$Q/(\\rho_p d\\sqrt{g'd})$" (SCALES)."""
    return f"${symbol}/{SCALES[scale]}$"


#: the axis labels shared by several figures
HOLD_UP_LABEL = scaled("M", "hold_up")
FLUX_LABEL = scaled("Q", "flux")


@contextmanager
def figure_style():
    """Context in which figures are drawn with the house style."""
    with resources.as_file(resources.files(__name__).joinpath("style.mplstyle")) as style:
        with plt.style.context(str(style)):
            yield


def panel_label(ax, letter: str):
    """The paper's panel labels, (a), (b), ... at the top left outside the axes."""
    ax.text(-0.02, 1.02, f"({letter})", transform=ax.transAxes, ha="right", va="bottom")


def decimal_log_ticks(axis):
    """Label a log axis in plain decimals, at powers of ten and, the narrower the axis, at
    more of their multiples (1, 2 and 5 times up to a 20-fold range on an x axis, 100-fold
    on a y axis, whose labels are stacked), so that a range within a decade still has
    labels and a wide one has labels that do not run into each other."""
    widest = 20 if axis.axis_name == "x" else 100

    def label(value, _):
        low, high = sorted(axis.get_view_interval())
        digits = (range(1, 10) if high / low < 4 else (1, 2, 3, 5) if high / low < 10
                  else (1, 2, 5) if high / low < widest else (1,))
        mantissa = value / 10 ** np.floor(np.log10(value) + 1e-9)
        return f"{value:g}" if any(abs(mantissa - d) < 1e-6 for d in digits) else ""
    axis.set_major_formatter(FuncFormatter(label))
    axis.set_minor_formatter(FuncFormatter(label))


def legend_below(fig, axes=None, **options):
    """One legend for the figure below its panels (outside them: never over the data), with
    every label of the axes (default: all) once, in the order they were drawn."""
    handles, labels = [], []
    for ax in fig.axes if axes is None else axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(handle)
                labels.append(label)
    options.setdefault("ncols", min(3, len(labels)) or 1)
    return fig.legend(handles, labels, loc="outside lower center", **options)


def law_band(ax, study, x, name: str, scale=1.0, color: str = "C0"):
    """The rebound law's band of the quantity `name` of the law-uncertainty study (results/
    studies/law_uncertainty/<case>.nc) on ax: shaded between its 2.5 and 97.5 % quantiles
    over the law's bootstrap samples (times scale), at x, where both are known."""
    low, high = (np.asarray(study[f"{name}_{q}"].values, float) * scale for q in ("q025", "q975"))
    x = np.asarray(x, float)
    keep = np.isfinite(x) & np.isfinite(low) & np.isfinite(high)
    if keep.any():
        ax.fill_between(x[keep], low[keep], high[keep], color=color, alpha=0.3, lw=0, zorder=1,
                        label=f"rebound law: 95 % of {int(study.sizes['sample'])} fits")


def save(fig, paths, dpi: int = 300):
    """Save fig to each path (format from the suffix), writing atomically. The canvas is the
    figure (no tight bounding box: a figure keeps the width it was drawn at, TEXT_WIDTH for
    most); the layout (constrained layout, the house style's) keeps everything inside it, is
    computed by the first save and kept for the others: one layout per figure, not one per
    format."""
    import os

    for k, path in enumerate(map(Path, paths)):
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.stem}.tmp{os.getpid()}{path.suffix}")
        try:
            # PNG at zlib level 1: a third faster to write than the default 6, files ~1.3x
            extra = {"pil_kwargs": {"compress_level": 1}} if path.suffix == ".png" else {}
            fig.savefig(tmp, dpi=dpi, **extra)
            os.replace(tmp, path)
        finally:
            tmp.unlink(missing_ok=True)
        if k == 0:
            fig.set_layout_engine("none")     # the positions stay where the layout put them
        log.info("figure written: %s", path)
    plt.close(fig)
