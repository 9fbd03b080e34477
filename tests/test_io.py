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
