"""The temporary files of atomic writes (saltpipe.tempfiles): what a killed writer left is
removed by the next write of the same file, through every writer (netCDF, text, figures);
nothing else is touched."""
import os

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from saltpipe import io, plotting
from saltpipe.tempfiles import remove_stale, temporary_path

DEAD = 2**22 + 12345          # a pid number (beyond Linux's default pid_max), not this one


def _files(folder):
    return sorted(p.name for p in folder.iterdir())


def test_the_next_write_removes_what_a_killed_writer_left(tmp_path):
    left = [tmp_path / f".run.nc.tmp{DEAD}", tmp_path / f".fig.tmp{DEAD}.png",
            tmp_path / f".notes.txt.tmp{DEAD}"]
    kept = [tmp_path / ".run.nc.tmpx", tmp_path / f".other.nc.tmp{DEAD}"]
    for path in left + kept:
        path.write_text("partial")
    ds = xr.Dataset({"x": ("n", np.arange(3.0), {"units": "1", "long_name": "x"})})
    io.write_netcdf(ds, tmp_path / "run.nc")
    io.write_text_atomic(tmp_path / "notes.txt", "done")
    fig = plt.figure()
    plotting.save(fig, [tmp_path / "fig.png"], dpi=30)
    assert _files(tmp_path) == sorted(["run.nc", "notes.txt", "fig.png",
                                       *(p.name for p in kept)])


def test_the_temporary_path_is_beside_its_file_and_clears_stale_ones(tmp_path):
    stale = tmp_path / f".a.pdf.tmp{DEAD}"
    stale.write_text("")
    assert temporary_path(tmp_path / "a.pdf") == tmp_path / f".a.pdf.tmp{os.getpid()}"
    assert not stale.exists()
    assert temporary_path(tmp_path / "a.pdf", keep_suffix=True).name == f".a.tmp{os.getpid()}.pdf"
    assert remove_stale(tmp_path / "missing" / "b.nc") == []
    own = tmp_path / f".c.nc.tmp{os.getpid()}"      # this process's own write in progress
    own.write_text("")
    assert remove_stale(tmp_path / "c.nc") == [] and own.exists()
