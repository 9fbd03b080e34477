""".ci/compare-results: two results/ folders agree value for value; with --ignore-provenance
the provenance attributes are not compared and the second folder may add to the first."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / ".ci" / "compare-results"


def write(folder, name="pt/St100_Sh0.05.nc", commit="aaa", **changes):
    """A tiny result file: a flux on two hold-ups, a wall time (units s) and provenance."""
    ds = xr.Dataset({"flux": ("hold_up", np.array([0.1, 0.2]), {"units": "1"}),
                     "wall_time": ((), 1.5, {"units": "s"})},
                    coords={"hold_up": ("hold_up", np.array([1e-3, 4e-3]), {"units": "1"})},
                    attrs={"git_commit": commit, "saltpipe_version": "0.1.0",
                           "config": '{"St": 100}', "config_sha256": commit * 4})
    for key, value in changes.items():
        ds[key] = value
    path = Path(folder) / name
    path.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path)
    return path


def compare(before, after, *flags):
    return subprocess.run([sys.executable, str(SCRIPT), *flags, str(before), str(after)],
                          capture_output=True, text=True, timeout=120)


@pytest.fixture
def before(tmp_path):
    write(tmp_path / "before")
    return tmp_path / "before"


def test_identical_results_pass_both_ways(tmp_path, before):
    write(tmp_path / "after")
    assert compare(before, tmp_path / "after").returncode == 0
    assert compare(before, tmp_path / "after", "--ignore-provenance").returncode == 0


def test_other_provenance_and_timings_pass_only_with_the_flag(tmp_path, before):
    write(tmp_path / "after", commit="bbb", wall_time=((), 9.0, {"units": "s"}))
    strict = compare(before, tmp_path / "after")
    assert strict.returncode == 1 and "attribute git_commit differs" in strict.stdout
    assert compare(before, tmp_path / "after", "--ignore-provenance").returncode == 0


def test_a_later_history_passes_without_the_flag(tmp_path, before):
    """history says when a file was written (a time stamp): two runs never share it."""
    path = write(tmp_path / "after")
    with xr.open_dataset(path) as ds:
        later = ds.load().assign_attrs(history="2030-01-01T00:00:00Z saltpipe 0.1.0: wrote it")
    later.to_netcdf(path)
    run = compare(before, tmp_path / "after")
    assert run.returncode == 0, run.stdout


def test_an_added_variable_and_an_added_file_pass_only_with_the_flag(tmp_path, before):
    write(tmp_path / "after", commit="bbb", frozen_fraction=("hold_up", [0.0, 0.5], {"units": "1"}))
    write(tmp_path / "after", "pt/St60_Sh0.05.nc")
    assert compare(before, tmp_path / "after").returncode == 1
    run = compare(before, tmp_path / "after", "--ignore-provenance")
    assert run.returncode == 0, run.stdout
    assert "adds frozen_fraction" in run.stdout and "pt/St60_Sh0.05.nc" in run.stdout


@pytest.mark.parametrize("after", [
    {"flux": ("hold_up", [0.1, 0.2000001], {"units": "1"})},   # a changed value
    {"flux": ("hold_up", [0.1, np.nan], {"units": "1"})},      # a value lost
])
def test_a_changed_value_fails_even_with_the_flag(tmp_path, before, after):
    write(tmp_path / "after", **after)
    run = compare(before, tmp_path / "after", "--ignore-provenance")
    assert run.returncode == 1 and "flux: values differ" in run.stdout


def test_a_variable_or_a_file_missing_from_the_second_fails_even_with_the_flag(tmp_path, before):
    path = write(tmp_path / "after")
    with xr.open_dataset(path) as ds:
        smaller = ds.drop_vars("wall_time").load()
    smaller.to_netcdf(path)
    run = compare(before, tmp_path / "after", "--ignore-provenance")
    assert run.returncode == 1 and "variables differ: ['wall_time']" in run.stdout
    write(before, "pt/St60_Sh0.05.nc")
    run = compare(before, tmp_path / "after", "--ignore-provenance")
    assert run.returncode == 1 and "different files: ['pt/St60_Sh0.05.nc']" in run.stdout
