"""netCDF outputs: round trip, metadata contract, provenance, atomic writes."""
import json

import numpy as np
import pytest
import xarray as xr

from saltpipe import io
from saltpipe.params import AnalyticFamilyOptions, Flow
from saltpipe.pt.analytic import analytic_family, critical_shields_table, trajectory


@pytest.fixture
def datasets(law):
    section = {"case": {"St": 100, "Sh": 0.05}, "rebound": {"source": "paper"}}
    family = analytic_family(Flow(100.0, 0.05), law, AnalyticFamilyOptions(members=21))
    empty = analytic_family(Flow(20.0, 0.1), law)
    table = critical_shields_table([10.0, 100.0], law, [20.0], np.geomspace(1, 100, 5))
    return [io.analytic_family_dataset(family, section),
            io.analytic_family_dataset(empty, section),
            io.critical_shields_dataset(table, section),
            io.trajectory_dataset(trajectory(100.0, 100.0, law, 11), 100.0, section)]


def test_every_variable_has_units_and_long_name(datasets):
    for ds in datasets:
        for name, var in ds.variables.items():
            assert var.attrs.get("units"), name
            assert var.attrs.get("long_name"), name


def test_provenance_is_recorded(datasets):
    for ds in datasets:
        assert ds.attrs["saltpipe_version"]
        assert ds.attrs["git_commit"]
        config = json.loads(ds.attrs["config"])
        assert config["case"]["St"] == 100
        assert len(ds.attrs["config_sha256"]) == 64


def test_netcdf_round_trip_keeps_every_value_and_attribute(datasets, tmp_path):
    for k, ds in enumerate(datasets):
        path = io.write_netcdf(ds, tmp_path / f"out{k}.nc")
        back = io.open_dataset(path)
        xr.testing.assert_identical(back, ds)
        for name in ds.variables:
            assert back[name].attrs.keys() == ds[name].attrs.keys()


def test_empty_family_records_why(datasets):
    empty = datasets[1]
    assert empty.sizes["rebound_vy"] == 0
    assert empty.attrs["status"] == 1
    assert "threshold" in empty.attrs["status_message"]


def test_a_failed_write_leaves_nothing_behind(datasets, tmp_path, monkeypatch):
    def broken(self, path, *args, **kwargs):
        open(path, "w").write("partial")
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    with pytest.raises(OSError):
        io.write_netcdf(datasets[0], tmp_path / "out.nc")
    assert list(tmp_path.iterdir()) == []


def test_unknown_variables_are_refused():
    with pytest.raises(KeyError, match="no entry"):
        io.annotate(xr.Dataset({"mystery": ((), 1.0)}))


@pytest.fixture(scope="module")
def dem_files(tmp_path_factory):
    """The DEM stages on a tiny config, written to disk."""
    from saltpipe import stages
    from saltpipe.config import validate

    out = tmp_path_factory.mktemp("rebound")
    config = validate({
        "cases": [{"St": 100, "Sh": 0.05}], "bed": {"count": 16},
        "figures": {"main_case": {"St": 100, "Sh": 0.05}, "fig14_cases": [{"St": 100, "Sh": 0.05}]},
        "impact_shots": {"angles": [5, 30, 90], "shots_per_angle": 30},
        "impact_shots_sensitivity": {"speeds": [10, 50], "angles": [5, 90], "shots_per_angle": 10},
        "impact_shots_robustness": {"stiffness": [1e6], "angles": [0.5], "speeds": [1],
                                    "speed_angles": [90], "shots": 5},
        "rebound": {"bootstrap": 5}})
    pick = lambda *keys: {k: config[k] for k in keys}  # noqa: E731
    stages.impact_shots(pick("contact", "bed", "impact_shots"), out / "shots.nc")
    stages.rebound_law_fit(pick("rebound"), out / "shots.nc", out / "law.nc")
    stages.shot_sensitivity(pick("contact", "bed", "impact_shots", "impact_shots_sensitivity",
                                 "rebound"), out / "sensitivity.nc")
    stages.shot_robustness(pick("contact", "bed", "impact_shots", "impact_shots_robustness"),
                           out / "robustness.nc")
    return out


@pytest.mark.parametrize("name", ["shots", "law", "sensitivity", "robustness"])
def test_dem_outputs_carry_units_and_survive_a_round_trip(dem_files, tmp_path, name):
    ds = io.open_dataset(dem_files / f"{name}.nc")
    for var, value in ds.variables.items():
        assert value.attrs.get("units") and value.attrs.get("long_name"), var
    again = io.write_netcdf(ds, tmp_path / "again.nc")
    xr.testing.assert_identical(io.open_dataset(again), ds)


def test_law_file_holds_both_fits_the_paper_and_a_consistent_law(dem_files):
    law_ds = io.open_dataset(dem_files / "law.nc")
    assert law_ds.attrs["fit_to"] == "e_vec" and law_ds.attrs["alt_fit_to"] == "e"
    assert float(law_ds["paper_a"]) == 0.86 and float(law_ds["paper_b_y"]) == 0.68
    law = io.rebound_law_from_dataset(law_ds)
    assert law.source == "fitted" and law.b_y == pytest.approx(float(law_ds["b_y"]), abs=1e-12)
    shots = io.shot_sets_from_dataset(io.open_dataset(dem_files / "shots.nc"))
    assert [s.angle for s in shots] == [5.0, 30.0, 90.0] and shots[0].status.size == 30


def test_robustness_rows_say_what_happened(dem_files):
    rob = io.open_dataset(dem_files / "robustness.nc")
    assert rob.sizes["case"] == 3
    assert all(str(o).startswith(("converged", "failed")) for o in rob["outcome"].values)
