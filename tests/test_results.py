"""saltpipe.open_results: a sweep's per-case files as one object (issue 16 item 2). Every
value of a combination is checked against the file it came from, opened here directly."""
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import saltpipe
from saltpipe import io


def opened(path):
    """The file as plain xarray opens it, its string labels put back as coordinates the way
    docs/outputs.md tells a user to (ds.swap_dims(<name>_index=<name>))."""
    with xr.open_dataset(path) as ds:
        ds.load()
    labels = {dim: dim.removesuffix("_index") for dim in ds.dims
              if dim.endswith("_index") and dim.removesuffix("_index") in ds.variables}
    return ds.swap_dims(labels)


def test_families_whose_rebound_vy_differ_come_as_a_tree_of_their_files(sweep_results):
    tree = saltpipe.open_results("pt_analytic", sweep_results)
    assert isinstance(tree, xr.DataTree)
    assert list(tree.children) == ["St60_Sh0.05", "St100_Sh0.05"]     # trajectory.nc is of no case
    for name in tree.children:
        xr.testing.assert_identical(tree[name].to_dataset(),
                                    opened(sweep_results / "pt_analytic" / f"{name}.nc"))
    assert float(tree["St60_Sh0.05"]["St"]) == 60.0 and float(tree["St60_Sh0.05"]["Sh"]) == 0.05
    assert tree.attrs["combined_from"] == "pt_analytic/St60_Sh0.05.nc pt_analytic/St100_Sh0.05.nc"
    assert "open_results('pt_analytic'" in tree.attrs["history"]
    # what both files say alike stays; what one case says does not
    assert tree.attrs["rebound_source"] == "paper" and "config" not in tree.attrs
    assert "St" not in tree.attrs


def test_files_that_share_their_coordinates_stack_along_case(sweep_results):
    ds = saltpipe.open_results("stability", sweep_results)
    assert isinstance(ds, xr.Dataset)
    assert list(ds["case"].values) == ["St60_Sh0.05", "St100_Sh0.05"]
    assert ds["St"].dims == ds["Sh"].dims == ("case",)
    np.testing.assert_array_equal(ds["St"].values, [60.0, 100.0])
    np.testing.assert_array_equal(ds["Sh"].values, [0.05, 0.05])
    assert ds["analytic_hold_up"].dims == ("case", "analytic_member")
    for name in ds["case"].values:
        xr.testing.assert_equal(ds.sel(case=name), opened(sweep_results / "stability" / f"{name}.nc"))
    assert ds.attrs["combined_from"] == "stability/St60_Sh0.05.nc stability/St100_Sh0.05.nc"
    assert ds.attrs["saltpipe_version"] == saltpipe.__version__ and "config_sha256" not in ds.attrs
    assert ds.chunks == {}       # in memory: no dask


def test_dc_runs_stack_along_case_and_hold_up_target(sweep_results):
    ds = saltpipe.open_results("dc/runs", sweep_results)
    assert dict(ds.sizes) == {"case": 2, "hold_up_target": 2, "jump": 3}
    np.testing.assert_array_equal(ds["hold_up_target"].values, [1e-3, 1.2e-2])
    assert ds["flux"].dims == ("case", "hold_up_target")
    for case in ("St60_Sh0.05", "St100_Sh0.05"):
        for M, value in ((1e-3, "0.001"), (1.2e-2, "0.012")):
            run = opened(sweep_results / "dc" / case / f"M{value}.nc")
            xr.testing.assert_equal(ds.sel(case=case, hold_up_target=M), run)
    # (the tiny runs' flux is St x M)
    assert float(ds["flux"].sel(case="St60_Sh0.05", hold_up_target=1.2e-2)) == pytest.approx(0.72)


def test_dc_case_files_on_one_grid_stack_along_case(sweep_results):
    ds = saltpipe.open_results("dc", sweep_results)
    assert ds["flux"].dims == ("case", "hold_up_target")
    for case in ("St60_Sh0.05", "St100_Sh0.05"):
        xr.testing.assert_equal(ds.sel(case=case), opened(sweep_results / "dc" / f"{case}.nc"))


def test_runs_on_other_grids_or_of_other_lengths_come_as_a_tree(sweep_results, make_run):
    io.write_netcdf(make_run(100.0, 0.05, 5e-2), sweep_results / "dc" / "St100_Sh0.05" / "M0.05.nc")
    tree = saltpipe.open_results("dc/runs", sweep_results)
    assert isinstance(tree, xr.DataTree)
    assert {name: list(node.children) for name, node in tree.children.items()} == {
        "St60_Sh0.05": ["M0.001", "M0.012"], "St100_Sh0.05": ["M0.001", "M0.012", "M0.05"]}
    assert float(tree["St100_Sh0.05"]["St"]) == 100.0     # the case's node says its case
    xr.testing.assert_identical(tree["St100_Sh0.05/M0.05"].to_dataset(),
                                opened(sweep_results / "dc" / "St100_Sh0.05" / "M0.05.nc"))
    # the same grid, but a run with more jumps than the others: no padding, a tree
    (sweep_results / "dc" / "St100_Sh0.05" / "M0.05.nc").unlink()
    io.write_netcdf(make_run(60.0, 0.05, 1e-3, jumps=4), sweep_results / "dc" / "St60_Sh0.05" / "M0.001.nc")
    tree = saltpipe.open_results("dc/runs", sweep_results)
    assert isinstance(tree, xr.DataTree)
    assert tree["St60_Sh0.05/M0.001"].sizes["jump"] == 4 and tree["St60_Sh0.05/M0.012"].sizes["jump"] == 3


def test_a_variable_one_file_lacks_makes_a_tree_not_a_padded_dataset(sweep_results, make_dc_case):
    lacking = make_dc_case(60.0, 0.05, [1e-3, 1.2e-2]).drop_vars("flux_err")
    io.write_netcdf(lacking, sweep_results / "dc" / "St60_Sh0.05.nc")
    tree = saltpipe.open_results("dc", sweep_results)
    assert isinstance(tree, xr.DataTree)
    assert "flux_err" not in tree["St60_Sh0.05"] and "flux_err" in tree["St100_Sh0.05"]


def test_the_studies_and_their_runs(sweep_results):
    study = saltpipe.open_results("studies/fluid_torque", sweep_results)
    assert list(study["case"].values) == ["St100_Sh0.05"] and study["flux"].dims == ("case", "hold_up_target")
    xr.testing.assert_equal(study.isel(case=0),
                            opened(sweep_results / "studies" / "fluid_torque" / "St100_Sh0.05.nc"))
    runs = saltpipe.open_results("studies/fluid_torque/runs", sweep_results)
    assert dict(runs.sizes) == {"case": 1, "hold_up_target": 1, "jump": 3}


def test_files_made_before_the_case_coordinates_combine_too(tmp_path):
    """A run file made before: St and Sh as attributes only, hold_up_target a variable."""
    for St in (100.0, 60.0):
        old = io.make_dataset({"flux": ((), St * 1e-3), "hold_up_target": ((), 1e-3)}, {},
                              "DC simulation: one run", {}, {"St": St, "Sh": 0.05})
        assert "case" not in old.coords
        io.write_netcdf(old, tmp_path / "dc" / f"St{St:g}_Sh0.05" / "M0.001.nc")
    ds = saltpipe.open_results("dc/runs", tmp_path)
    assert list(ds["case"].values) == ["St60_Sh0.05", "St100_Sh0.05"]
    np.testing.assert_array_equal(ds["St"].values, [60.0, 100.0])
    np.testing.assert_allclose(ds["flux"].values, [[0.06], [0.1]])
    assert ds["case"].attrs["long_name"] and ds["St"].attrs["units"] == "1"


@pytest.mark.parametrize("kind, results, message", [
    ("pt_analytic", "nowhere", r"results='.*nowhere' is not a folder"),
    ("pt_fancy", "results", r"kind='pt_fancy' is not a kind of per-case output; allowed: "
                            r"pt_analytic, pt_numeric, stability, dc, dc/runs, "
                            r"studies/fluid_torque, studies/fluid_torque/runs$"),
    ("studies/../dc", "results", r"kind='studies/\.\./dc' is not a kind"),
    ("studies/other", "results", r"kind='studies/other': no files studies/other/<case>\.nc in "),
])
def test_bad_arguments_say_what_is_allowed(sweep_results, kind, results, message):
    with pytest.raises(ValueError, match=message):
        saltpipe.open_results(kind, sweep_results.parent / results)


def test_a_kind_with_no_file_says_so(tmp_path):
    (tmp_path / "dc").mkdir()
    with pytest.raises(ValueError, match=r"kind='dc/runs': no files dc/<case>/M<value>\.nc in "):
        saltpipe.open_results("dc/runs", tmp_path)
    with pytest.raises(ValueError, match=r"allowed: .*studies/<study>, studies/<study>/runs$"):
        saltpipe.open_results("case", tmp_path)


def test_import_saltpipe_stays_cheap():
    """import saltpipe loads no xarray; open_results loads the io, but never numba, nor
    scipy.optimize (0.4-0.6 s of every job's start-up that reads or writes a file)."""
    code = ("import sys, saltpipe; assert 'xarray' not in sys.modules; saltpipe.open_results; "
            "assert 'xarray' in sys.modules and 'numba' not in sys.modules; "
            "assert 'scipy.optimize' not in sys.modules; saltpipe.open_sweep; "
            "assert 'scipy.optimize' not in sys.modules; "
            "from saltpipe import open_results")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    with pytest.raises(AttributeError, match="no attribute 'open_result'"):
        saltpipe.open_result
