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

log = logging.getLogger("saltpipe.plotting")


@contextmanager
def figure_style():
    """Context in which figures are drawn with the house style."""
    with resources.as_file(resources.files(__name__).joinpath("style.mplstyle")) as style:
        with plt.style.context(str(style)):
            yield


def panel_label(ax, letter: str):
    """The paper's panel labels, (a), (b), ... at the top left outside the axes."""
    ax.text(-0.02, 1.02, f"({letter})", transform=ax.transAxes, ha="right", va="bottom")


def save(fig, paths, dpi: int = 300):
    """Save fig to each path (format from the suffix), writing atomically. The layout
    (constrained layout, the house style's) is computed by the first save and kept for
    the others: one layout per figure, not one per format."""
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
