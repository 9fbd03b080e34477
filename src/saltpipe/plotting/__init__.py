"""Figures of the paper: figNN(datasets) -> matplotlib Figure. No paths, no rcParams inline:
the shared style is style.mplstyle, applied by :func:`figure_style`."""
from __future__ import annotations

import logging
import os
from contextlib import contextmanager
from importlib import resources
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402

from ..tempfiles import temporary_path  # noqa: E402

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


#: a number is written in plain decimals within [PLAIN_LOW, PLAIN_HIGH), as a power of ten
#: outside (0.00019 and 1e-05 do not read at a glance; 1.9 x 10^-4 does)
PLAIN_LOW, PLAIN_HIGH = 1e-3, 1e5


def number(value: float, digits: int = 2) -> str:
    """A number for a math text ($...$) of a figure, to `digits` significant figures: plain
    within [PLAIN_LOW, PLAIN_HIGH) (0.012), else a power of ten (1.9\\times10^{-4}, 10^{-5})."""
    value = float(value)
    if not np.isfinite(value) or value == 0 or PLAIN_LOW <= abs(value) < PLAIN_HIGH:
        return f"{value:.{digits}g}"
    return power_of_ten(value, digits)


def power_of_ten(value: float, digits: int = 2) -> str:
    """value (finite, not 0) as a power of ten for a math text: 10^{-5}, 1.9\\times10^{-4}."""
    value = float(value)
    exponent = int(np.floor(np.log10(abs(value))))
    mantissa = float(f"{value / 10 ** exponent:.{digits}g}")
    if abs(mantissa) >= 10:                 # (9.96 rounds to 10)
        mantissa, exponent = mantissa / 10, exponent + 1
    power = f"10^{{{exponent}}}"
    return power if mantissa == 1 else f"{mantissa:g}\\times{power}"


def decimal_log_ticks(axis):
    """Label a log axis in plain decimals, at powers of ten and, the narrower the axis, at
    more of their multiples (1, 2 and 5 times up to a 20-fold range on an x axis, 100-fold
    on a y axis, whose labels are stacked), so that a range within a decade still has
    labels and a wide one has labels that do not run into each other. An axis reaching
    outside [PLAIN_LOW, PLAIN_HIGH) is labelled in powers of ten throughout (:func:`number`)."""
    widest = 20 if axis.axis_name == "x" else 100

    def label(value, _):
        low, high = sorted(axis.get_view_interval())
        digits = (range(1, 10) if high / low < 4 else (1, 2, 3, 5) if high / low < 10
                  else (1, 2, 5) if high / low < widest else (1,))
        mantissa = value / 10 ** np.floor(np.log10(value) + 1e-9)
        plain = PLAIN_LOW <= low and high < PLAIN_HIGH
        if not plain:       # (a power of ten is wider: 1, 2 and 5 times at most)
            digits = [d for d in digits if d in (1, 2, 5)]
        if not any(abs(mantissa - d) < 1e-6 for d in digits):
            return ""
        return f"{value:g}" if plain else f"${power_of_ten(value, 1)}$"
    axis.set_major_formatter(FuncFormatter(label))
    axis.set_minor_formatter(FuncFormatter(label))


def below_log_axis(ax, x, color: str, label: str | None = None, key_color: str | None = None):
    """Values a log y axis cannot place (a mean <= 0) at the abscissae x (data): an arrow in
    the series' colour down to the axes' bottom edge at each x (a mark deliberately at the
    edge, not a marker lost below it), and with label a legend entry, a downward arrow (in
    key_color, default the series')."""
    x = np.asarray(x, float)
    for at in x[np.isfinite(x)]:
        ax.annotate("", xy=(at, 0.0), xycoords=("data", "axes fraction"), xytext=(at, 0.11),
                    textcoords=("data", "axes fraction"), annotation_clip=False,
                    arrowprops={"arrowstyle": "-|>", "color": color, "lw": 0.8,
                                "shrinkA": 0, "shrinkB": 0, "mutation_scale": 6})
    if label and np.isfinite(x).any():
        ax.plot([], [], ls="none", marker=r"$\downarrow$", color=key_color or color, ms=6,
                label=label)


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
    over the law's bootstrap samples (times scale), at x, where both are known. Returns the
    band (None if nothing is known), for :func:`law_band_or_note`."""
    low, high = (np.asarray(study[f"{name}_{q}"].values, float) * scale for q in ("q025", "q975"))
    x = np.asarray(x, float)
    keep = np.isfinite(x) & np.isfinite(low) & np.isfinite(high)
    if keep.any():
        return ax.fill_between(x[keep], low[keep], high[keep], color=color, alpha=0.3, lw=0,
                               zorder=1,
                               label=f"rebound law: 95 % of {int(study.sizes['sample'])} fits")
    return None


#: the least mean thickness, in points, of a band kept as a band (a thinner one hides under
#: the lines drawn over it, about 1 pt wide: its width is written instead)
MIN_BAND_PT = 2.0
_CORNERS = {"upper left": (0.04, 0.96, "left"), "upper right": (0.96, 0.95, "right")}


def band_thickness_pt(ax, band) -> float:
    """The mean thickness of band (a fill_between of ax) in points, at the axes' current
    limits and size (its area over its width)."""
    ax.autoscale_view()
    area = width = 0.0
    for path in band.get_paths():
        with np.errstate(all="ignore"):
            xy = ax.transData.transform(path.vertices)
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        if len(xy) >= 3:
            x, y = xy[:, 0], xy[:, 1]
            area += 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1)))
            width += x.max() - x.min()
    return area / width * 72.0 / ax.figure.dpi if width > 0 else 0.0


def law_band_or_note(ax, band, study, name: str, symbol: str, corner: str = "upper left"):
    """Once ax has its data and scales: keep the rebound law's band (law_band) if it is at
    least MIN_BAND_PT thick, else remove it (and so its legend entry) and write its width in
    the corner of ax ("<symbol> within +-x %", x the largest half-width over the band).
    Returns whether the band is kept."""
    if band is None:
        return False
    if band_thickness_pt(ax, band) >= MIN_BAND_PT:
        return True
    band.remove()
    low, high = (np.asarray(study[f"{name}_{q}"].values, float) for q in ("q025", "q975"))
    with np.errstate(all="ignore"):
        half = np.nanmax(np.abs(high - low) / (2.0 * np.sqrt(np.abs(high * low))))
    x, y, ha = _CORNERS[corner]
    ax.text(x, y, f"rebound law, 95 % of {int(study.sizes['sample'])} fits:\n"
            f"{symbol} within $\\pm{100 * half:.1f}$ %", transform=ax.transAxes, ha=ha,
            va="top", fontsize=7)
    return False


def save(fig, paths, dpi: int = 300):
    """Save fig to each path (format from the suffix), writing atomically. The canvas is the
    figure (no tight bounding box: a figure keeps the width it was drawn at, TEXT_WIDTH for
    most); the layout (constrained layout, the house style's) keeps everything inside it, is
    computed by the first save and kept for the others: one layout per figure, not one per
    format. The figure is drawn in the house style too: a colour given as "C1" is resolved
    when drawn (the style's colour-blind palette, not matplotlib's default one)."""
    with figure_style():
        _save(fig, paths, dpi)
    plt.close(fig)


def _save(fig, paths, dpi: int):
    """plotting.save's writing, in the style's context."""
    for k, path in enumerate(map(Path, paths)):
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = temporary_path(path, keep_suffix=True)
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
