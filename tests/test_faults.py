"""Faults that must neither lose work nor hide their cause (issue 29, class 3): a full disk
during a write, a process killed between its checkpoint and its output, a pipeline file of
the wrong kind, truncated or missing, and the checkpoint's format (only what a resume
needs)."""
import errno
import json
import shutil
from collections import namedtuple

import numpy as np
import pytest
import xarray as xr

from saltpipe import io, stages
from saltpipe.dc import run
from saltpipe.dem.bed import make_bed
from saltpipe.params import ContactLaw
from saltpipe.targets.paths import OUTPUTS

ST, SH, M = 100.0, 0.05, 1.2e-2
Usage = namedtuple("Usage", "total used free")


def _small_dataset():
    return xr.Dataset({"x": ("n", np.arange(4.0))})


def _temporaries(folder):
    return sorted(p.name for p in folder.rglob("*") if ".tmp" in p.name)


def _full_disk_from_the_write_on(monkeypatch, error):
    """to_netcdf writes part of its file, fills the disk (shutil.disk_usage reports 1000
    bytes free from then on) and raises `error`, as netCDF-C does on a full disk."""
    full = []
    real_usage = shutil.disk_usage

    def usage(path):
        u = real_usage(path)
        return Usage(u.total, u.used, 1000) if full else u

    def write(self, path, *args, **kwargs):
        full.append(True)
        with open(path, "wb") as f:
            f.write(b"\x89HDF\r\n" + bytes(1000))
        raise error

    monkeypatch.setattr(shutil, "disk_usage", usage)
    monkeypatch.setattr(xr.Dataset, "to_netcdf", write)


@pytest.mark.parametrize("error", [RuntimeError("NetCDF: HDF error"),
                                   OSError(errno.ENOSPC, "No space left on device")],
                         ids=["netcdf-hdf-error", "oserror-enospc"])
def test_a_full_disk_during_a_write_names_the_file_and_the_cause(tmp_path, monkeypatch, error):
    _full_disk_from_the_write_on(monkeypatch, error)
    path = tmp_path / "out" / "law.nc"
    with pytest.raises(io.OutputWriteError) as caught:
        io.write_netcdf(_small_dataset(), path)
    message = str(caught.value)
    assert str(path) in message and "no space left on device" in message
    assert caught.value.errno == errno.ENOSPC
    assert not path.exists() and _temporaries(tmp_path) == []


def test_another_failed_write_names_the_file_and_netcdfs_error(tmp_path, monkeypatch):
    """With space left, an HDF error is not blamed on the disk."""
    def write(self, path, *args, **kwargs):
        raise RuntimeError("NetCDF: HDF error")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", write)
    with pytest.raises(io.OutputWriteError, match="NetCDF: HDF error") as caught:
        io.write_netcdf(_small_dataset(), tmp_path / "x.nc")
    assert str(tmp_path / "x.nc") in str(caught.value)
    assert "no space" not in str(caught.value)


def test_the_free_space_is_checked_before_writing(tmp_path, monkeypatch):
    """A dataset of 1 MB against 0.5 MB free: refused before netCDF writes a byte."""
    monkeypatch.setattr(shutil, "disk_usage", lambda path: Usage(10**9, 10**9, 500_000))
    written = []
    monkeypatch.setattr(xr.Dataset, "to_netcdf", lambda *a, **k: written.append(a))
    ds = xr.Dataset({"x": ("n", np.zeros(125_000))})       # 125 000 doubles: 1 MB
    with pytest.raises(io.OutputWriteError, match="no space left on device") as caught:
        io.write_netcdf(ds, tmp_path / "big.nc")
    assert str(tmp_path / "big.nc") in str(caught.value) and "0.5 MB free" in str(caught.value)
    assert written == []


# --- a DC run whose write fails or is killed ----------------------------------------------------
def _options():
    return run.DCOptions(domain_length=64.0, averaging_time=50.0, max_time=100.0,
                         transient_min=25.0, steady_window=25.0, block_time=25.0,
                         checkpoint_interval=50.0, progress_interval=1e9)


@pytest.fixture(scope="module")
def bed():
    return make_bed("regular", 16)


def _simulate(bed, checkpoint, finish=None):
    return stages.simulate_with_checkpoints(ST, SH, M, _options(), bed, ContactLaw(), seed=1,
                                            checkpoint=checkpoint, key="k", finish=finish)


class _Finish:
    """A finish (stages.RunOutput's interface) that keeps the result, then raises."""

    def __init__(self, output, error=None):
        self.output, self.error, self.results = output, error, []

    def __call__(self, result):
        self.results.append(result)
        if self.error is not None:
            raise self.error


@pytest.mark.parametrize("failure", [io.OutputWriteError("cannot write: no space left"),
                                     KeyboardInterrupt()], ids=["failed-write", "killed"])
def test_a_failed_or_killed_write_loses_no_simulation(bed, tmp_path, failure, caplog):
    """The final state is checkpointed before the output is written: after a write that
    fails (a full disk) or a process stopped there, the checkpoint holds the end of the
    run, and the rerun resumes at its end time and gives the same result, bit for bit."""
    ck = tmp_path / "M0.012.checkpoint.npz"
    failed = _Finish(tmp_path / "M0.012.nc", failure)
    with pytest.raises(type(failure)):
        _simulate(bed, ck, failed)
    assert ck.exists()
    end = failed.results[0]["meta"]["end_time"]
    again = _Finish(tmp_path / "M0.012.nc")
    with caplog.at_level("INFO", logger="saltpipe"):
        resumed = _simulate(bed, ck, again)
    assert f"resuming from {ck} at t = {end:g}" in caplog.text
    assert not ck.exists() and again.results == [resumed]
    first = failed.results[0]
    np.testing.assert_array_equal(first["series"], resumed["series"])
    for part in ("scalars", "jumps", "bounces"):
        for name, value in first[part].items():
            np.testing.assert_array_equal(np.asarray(value), np.asarray(resumed[part][name]),
                                          err_msg=f"{part}.{name}")


def test_the_next_run_removes_the_temporaries_a_killed_process_left(bed, tmp_path):
    """A process killed (SIGKILL) while writing leaves `.M<v>.nc.tmp<pid>` and
    `.M<v>.checkpoint.tmp<pid>.npz`; the next run of the same run removes them under its
    lock, and leaves another run's alone."""
    ck = tmp_path / "M0.012.checkpoint.npz"
    stale = [tmp_path / ".M0.012.nc.tmp4242", tmp_path / ".M0.012.checkpoint.tmp4242.npz"]
    other = tmp_path / ".M0.031.nc.tmp4242"
    for path in (*stale, other):
        path.write_bytes(bytes(100))
    _simulate(bed, ck, _Finish(tmp_path / "M0.012.nc"))
    assert not any(p.exists() for p in stale) and other.exists()
    assert (tmp_path / "M0.012.lock").exists()        # (the lock stays, by design)


def test_dc_run_keeps_the_checkpoint_and_says_so_when_its_write_fails(tmp_path, monkeypatch):
    """stages.RunOutput: the run's write error names the checkpoint that keeps the run."""
    def refuse(ds, path, kind=None):
        raise io.OutputWriteError(f"cannot write {path}: no space left on device")

    monkeypatch.setattr(io, "write_netcdf", refuse)
    finish = stages.dc.RunOutput(tmp_path / "M0.012.nc", lambda result: None,
                                 tmp_path / "M0.012.checkpoint.npz")
    with pytest.raises(io.OutputWriteError, match="kept in .*M0.012.checkpoint.npz"):
        finish({})


# --- the checkpoint: what a resume needs ------------------------------------------
def test_a_checkpoint_stores_the_records_in_use_and_restores_their_capacity(bed, tmp_path):
    """A state whose record buffers are mostly empty: the checkpoint holds their rows in
    use only (their capacity beside), and gives back every array as it was, the rows
    past the counts zero."""
    from saltpipe.params import Flow

    state = run.initial_state(M, Flow(ST, SH), _options(), bed, 1)
    state.jumps[:3] = np.arange(3 * state.jumps.shape[1]).reshape(3, -1)
    state.n_jumps[0] = 3
    ck = tmp_path / "M0.012.checkpoint.npz"
    io.save_checkpoint(state, ck, "k")
    with np.load(ck) as data:
        assert data["jumps"].shape == (3, state.jumps.shape[1])
        assert int(data["jumps_rows"]) == state.jumps.shape[0]
        assert data["bounces"].shape[0] == 0
    full = sum(np.asarray(v).nbytes for v in run.state_arrays(state).values())
    unused = ((state.jumps.shape[0] - 3) * state.jumps[0].nbytes + state.bounces.nbytes
              + state.collision_log.nbytes)
    assert unused > full / 4 and ck.stat().st_size < full - unused + 20_000   # (npz headers)
    back = io.load_checkpoint(ck, "k")
    for name, value in run.state_arrays(state).items():
        np.testing.assert_array_equal(np.asarray(value), np.asarray(run.state_arrays(back)[name]),
                                      err_msg=name)


def test_a_checkpoint_of_the_former_format_still_resumes(bed, tmp_path):
    """A checkpoint written before the buffers were cut (np.savez of every array whole)."""
    from saltpipe.io.checkpoint import _checksum
    from saltpipe.params import Flow

    state = run.initial_state(M, Flow(ST, SH), _options(), bed, 1)
    arrays = {k: np.asarray(v) for k, v in run.state_arrays(state).items()}
    ck = tmp_path / "old.checkpoint.npz"
    np.savez(ck, key=np.array("k"), checksum=np.array(_checksum(arrays)), **arrays)
    back = io.load_checkpoint(ck, "k")
    np.testing.assert_array_equal(back.jumps, state.jumps)


# --- pipeline files of the wrong kind ---------------------------------------------------------
def _file(tmp_path, name, kind, **variables):
    data = {k: ("n", np.asarray(v, float)) for k, v in variables.items()} or {"x": ("n", [1.0])}
    return io.write_netcdf(xr.Dataset(data), tmp_path / name, kind=kind)


def _truncated(tmp_path, name):
    whole = _file(tmp_path, "whole.nc", "rebound_law", a=[1.0] * 500)
    path = tmp_path / name
    path.write_bytes(whole.read_bytes()[:2000])
    return path


#: a reader of each family, the kind it expects, and how it is called on a path
READERS = {
    "rebound law (PT stages)": ("rebound_law", lambda p, tmp: stages.common.pt_rebound_law(
        {"rebound": {"source": "fitted"}}, p)),
    "numerical PT (a DC run's settings)": ("pt_numeric", lambda p, tmp: stages.dc.pt_brief(p)),
    "DC runs (a case's dataset)": ("dc_run", lambda p, tmp: stages.dc_case(
        {"case": "St100_Sh0.05"}, [p], tmp / "case.nc")),
    "analytical PT (stability)": ("pt_analytic", lambda p, tmp: stages.stability(
        {}, p, p, tmp / "stability.nc")),
    "impact shots (the law's fit)": ("impact_shots", lambda p, tmp: stages.rebound_law(
        {"rebound": {}}, p, tmp / "law.nc")),
    "a DC case (the report)": ("dc_case", lambda p, tmp: io.read_pipeline_file(p, "dc_case")),
}


@pytest.mark.parametrize("reader", sorted(READERS))
@pytest.mark.parametrize("damage", ["other kind", "foreign netCDF", "truncated", "missing"])
def test_a_wrong_input_names_the_file_what_was_expected_and_how_to_rebuild_it(
        tmp_path, reader, damage):
    kind, call = READERS[reader]
    other = "spin_shots" if kind != "spin_shots" else "rebound_law"
    folder = tmp_path / "results" / "rebound"
    folder.mkdir(parents=True)
    if damage == "other kind":
        path = _file(folder, "law.nc", other, a=[1.0], b=[1.0])
    elif damage == "foreign netCDF":
        path = folder / "law.nc"
        xr.Dataset({"x": ("n", [1.0])}).to_netcdf(path)
    elif damage == "truncated":
        path = _truncated(folder, "law.nc")
    else:
        path = folder / "law.nc"
    with pytest.raises(io.PipelineFileError) as caught:
        call(path, tmp_path)
    message = str(caught.value)
    assert message.startswith(f"{path}: expected ") and io.KINDS[kind].what in message
    expected_cause = {"other kind": f"saltpipe_kind = '{other}'", "foreign netCDF": "it has no",
                      "truncated": "truncated", "missing": "no such file"}[damage]
    assert expected_cause in message
    if damage == "missing":
        assert "run snakemake" in message
    else:   # (a file Snakemake thinks complete: removed, or its rule forced)
        assert f"rm {path}" in message and "--forcerun rebound_law" in message


def test_a_file_of_its_kind_reads_and_one_without_the_attribute_is_checked_by_its_variables(
        tmp_path):
    good = _file(tmp_path, "law.nc", "rebound_law", a=[1.0])
    assert io.read_pipeline_file(good, "rebound_law").attrs["saltpipe_kind"] == "rebound_law"
    old = tmp_path / "old.nc"        # (a file written before saltpipe_kind)
    xr.Dataset({k: ("n", [1.0]) for k in io.KINDS["rebound_law"].needs}).to_netcdf(old)
    assert float(io.read_pipeline_file(old, "rebound_law")["a"][0]) == 1.0
    with pytest.raises(io.PipelineFileError, match="it has no flux"):
        io.read_pipeline_file(good, "rebound_law", needs=("flux",))


@pytest.mark.parametrize("rule", sorted(r for r, p in OUTPUTS.items() if isinstance(p, str)))
def test_the_rebuild_command_names_the_rule_that_writes_the_file(rule):
    """Every file of the path table, its fields filled as a run fills them: its rule."""
    values = {"case": "St100_Sh0.05", "value": "0.012", "variant": "seed", "study": "collisions",
              "replicate": "0", "step": "2", "knob": "seeds", "kernels": "dc"}
    path = "/somewhere/" + OUTPUTS[rule].format(**values)
    assert io.pipeline.writer_rule(path) == rule


def test_a_truncated_threshold_state_names_the_file_and_the_cause(tmp_path):
    state = tmp_path / "step0.json"
    state.write_text(json.dumps({"step": 0, "bracket": [0.01, 0.05]})[:20])
    with pytest.raises(io.PipelineFileError, match="does not read: truncated") as caught:
        stages.threshold_step({}, state, [], tmp_path / "step1.json")
    assert str(state) in str(caught.value) and "threshold_step" in str(caught.value)
