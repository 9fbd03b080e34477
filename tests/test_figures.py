"""Figures draw from datasets and return Figures with the paper's axes."""
import numpy as np

from saltpipe import io, plotting
from saltpipe.plotting.analytic import fig12, fig13
from saltpipe.pt.analytic import critical_shields_table, trajectory


def test_fig12_and_fig13_render(law, tmp_path):
    traj = io.trajectory_dataset(trajectory(100.0, 100.0, law, 51), 100.0, {})
    table = io.critical_shields_dataset(
        critical_shields_table(np.geomspace(10, 1000, 5), law, [20.0, 100.0],
                               np.geomspace(0.5, 200, 30)), {})
    for fig, name in ((fig12(traj), "fig12"), (fig13(table), "fig13")):
        axes = fig.get_axes()
        assert len(axes) == 2 and all(ax.has_data() for ax in axes)
        plotting.save(fig, [tmp_path / f"{name}.pdf", tmp_path / f"{name}.png"], dpi=50)
        assert (tmp_path / f"{name}.pdf").stat().st_size > 1000
    ax_a, ax_b = fig13(table).get_axes()
    assert ax_b.get_xscale() == "log" and ax_b.get_xlabel() == "St"
