"""saltpipe.worker: a DC run handed to a warm worker gives the file the job would have
written itself, bit for bit; a failing task fails only its job (its traceback in its own
log) and the worker runs the next; a job killed mid-run takes its worker with it, leaving
the run to be redone by the next job, again bit for bit; no free slot or SALTPIPE_WORKERS=0
runs the task in the job's own process."""
import fcntl
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from saltpipe import io, stages, worker

ROOT = Path(__file__).resolve().parents[1]
CLIENT = """
import json, sys
from saltpipe import worker
kwargs = json.loads(open(sys.argv[1]).read())
sys.exit(worker.submit("dc_run", kwargs, sys.argv[2], inline=lambda: 99))
"""


@pytest.fixture(scope="module")
def run_section(tmp_path_factory):
    """A DC run's section as its job gets it (mock_snakemake, config/ci.yaml at M = 1.2e-2
    of the main case), on a domain of 128 d with short windows: a fraction of a second (the
    grids without ci.yaml's M of 1e-3 and 1.6e-3, which hold less than half a particle in
    128 d: the validation refuses them)."""
    from saltpipe.workflow import mock_snakemake

    folder = tmp_path_factory.mktemp("config")
    config = yaml.safe_load((ROOT / "config" / "ci.yaml").read_text())
    config["dc"].update(domain_length=128, averaging_time=100, max_time=300, transient_min=50,
                        steady_window=50, block_time=25, checkpoint_interval=25)
    config["cases"][0]["dc"]["hold_ups"] = [1.2e-2, 3.1e-2, 5e-2]
    config["cases"][1]["dc"]["hold_ups"] = [1.2e-2]
    for study in ("fluid_torque", "collisions"):
        config["studies"][study]["hold_ups"] = [1.2e-2]
    path = folder / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    job = mock_snakemake("dc_run", configfile=str(path), case="St100_Sh0.05", value="0.012")
    return dict(job.params.config)


@pytest.fixture
def workers(tmp_path, monkeypatch):
    """Workers of this test alone (their sockets in a short folder of its own: a socket's
    path has at most 107 bytes), stopped after it."""
    import shutil
    import tempfile

    where = tempfile.mkdtemp(prefix="spw", dir="/tmp")
    monkeypatch.setenv(worker.DIR_VARIABLE, where)
    monkeypatch.setenv(worker.SLOTS_VARIABLE, "1")
    monkeypatch.setenv("NUMBA_NUM_THREADS", "1")
    yield Path(where)
    if worker.last_worker is not None:
        try:
            os.kill(worker.last_worker, signal.SIGTERM)
        except ProcessLookupError:
            pass
        worker.last_worker = None
    shutil.rmtree(where, ignore_errors=True)


def _kwargs(section, folder: Path, name: str):
    return {"section": section, "output": str(folder / f"{name}.nc"),
            "checkpoint": str(folder / f"{name}.checkpoint.npz")}


def _alive(pid) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def _same(a: Path, b: Path):
    """The two run files hold the same values (the run's wall-clock time apart)."""
    import numpy as np

    x, y = io.open_dataset(a), io.open_dataset(b)
    assert set(x.variables) == set(y.variables)
    for name in x.variables:
        if x[name].attrs.get("units") == "s":
            continue
        assert np.array_equal(x[name].values, y[name].values, equal_nan=x[name].dtype.kind == "f"), name


def test_a_run_in_the_worker_is_the_run_in_the_job_bit_for_bit(run_section, workers, tmp_path):
    inline = _kwargs(run_section, tmp_path, "inline")
    stages.dc_run(**inline)
    handed = _kwargs(run_section, tmp_path, "worker")
    log = tmp_path / "worker.log"
    assert worker.submit("dc_run", handed, str(log), inline=lambda: pytest.fail("ran inline")) == 0
    first = worker.last_worker
    assert first is not None and first != os.getpid()
    _same(tmp_path / "inline.nc", tmp_path / "worker.nc")
    text = log.read_text()
    assert "Q = " in text and "numba compilation: " in text      # the job's own log
    assert worker.WORKER_LINE.format(pid=first, number=1) in text.splitlines()[0]
    # a second task in the same worker: the same file again
    again = _kwargs(run_section, tmp_path, "again")
    assert worker.submit("dc_run", again, str(tmp_path / "again.log"), inline=lambda: 99) == 0
    assert worker.last_worker == first
    _same(tmp_path / "inline.nc", tmp_path / "again.nc")
    assert "Q = " not in log.read_text().split("numba compilation")[-1]   # logs stay apart


def test_a_failing_task_fails_its_job_alone(run_section, workers, tmp_path, capfd):
    bad = _kwargs({**run_section, "case": {"St": "not a number", "Sh": 0.05}}, tmp_path, "bad")
    log = tmp_path / "bad.log"
    assert worker.submit("dc_run", bad, str(log), inline=lambda: 99) == 1
    assert "Traceback" in log.read_text()
    err = capfd.readouterr().err
    assert "the job failed" in err and "Traceback" not in err      # one line on the console
    pid = worker.last_worker
    good = _kwargs(run_section, tmp_path, "good")
    assert worker.submit("dc_run", good, str(tmp_path / "good.log"), inline=lambda: 99) == 0
    assert worker.last_worker == pid and (tmp_path / "good.nc").exists()
    assert worker.WORKER_LINE.format(pid=pid, number=2) in (tmp_path / "good.log").read_text()


def _locked(path: Path) -> bool:
    """Whether another process holds the run's lock file (io.run_lock)."""
    if not path.exists():
        return False
    with open(path, "a+") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return True
        fcntl.flock(handle, fcntl.LOCK_UN)
    return False


def test_a_job_killed_mid_run_takes_its_worker_with_it(run_section, workers, tmp_path):
    """The job (a client process) is killed while its worker runs a longer run: the worker
    exits at once, releasing the run's lock, the run's file is not written, and the next
    job's run is the uninterrupted one, bit for bit."""
    import json

    from saltpipe.io.checkpoint import lock_path

    section = {**run_section, "dc": {**run_section["dc"], "averaging_time": 3000,
                                     "max_time": 6000}}
    kwargs = _kwargs(section, tmp_path, "killed")
    (tmp_path / "kwargs.json").write_text(json.dumps(kwargs))
    client = subprocess.Popen([sys.executable, "-c", CLIENT, str(tmp_path / "kwargs.json"),
                               str(tmp_path / "killed.log")], env=os.environ.copy())
    lock = lock_path(kwargs["checkpoint"])
    deadline = time.monotonic() + 60
    while not _locked(lock):                    # the worker is inside the run
        assert time.monotonic() < deadline and client.poll() is None, "the run did not start"
        time.sleep(0.02)
    pid = int((worker.folder() / "slot0.pid").read_text())
    client.kill()
    client.wait()
    deadline = time.monotonic() + 10
    while _alive(pid):
        assert time.monotonic() < deadline, "the worker outlived its job"
        time.sleep(0.02)
    assert not _locked(lock) and not Path(kwargs["output"]).exists()
    # the next job redoes it (from its checkpoint if one was written): the uninterrupted run
    assert worker.submit("dc_run", kwargs, str(tmp_path / "redone.log"), inline=lambda: 99) == 0
    assert worker.last_worker != pid
    reference = _kwargs(section, tmp_path, "reference")
    stages.dc_run(**{**reference, "checkpoint": None})
    _same(Path(kwargs["output"]), Path(reference["output"]))


def test_no_free_slot_or_no_workers_runs_the_task_in_the_job(workers, tmp_path, monkeypatch):
    where = worker.folder()
    with open(where / "slot0.lock", "a+") as held:
        fcntl.flock(held, fcntl.LOCK_EX)                  # the one slot is taken
        assert worker.submit("dc_run", {}, str(tmp_path / "a.log"), inline=lambda: 7) == 7
    monkeypatch.setenv(worker.SLOTS_VARIABLE, "0")
    assert worker.submit("dc_run", {}, str(tmp_path / "b.log"), inline=lambda: 8) == 8
    monkeypatch.setenv(worker.SLOTS_VARIABLE, "two")
    with pytest.raises(ValueError, match="SALTPIPE_WORKERS='two'"):
        worker.submit("dc_run", {}, str(tmp_path / "c.log"), inline=lambda: 9)


def test_a_changed_source_file_or_environment_gets_other_workers(monkeypatch, tmp_path):
    before = worker.fingerprint()
    monkeypatch.setenv("NUMBA_BOUNDSCHECK", "1")
    assert worker.fingerprint() != before
    monkeypatch.delenv("NUMBA_BOUNDSCHECK")
    assert worker.fingerprint() == before
    # a SLURM job's workers are its own: another job (or step) on the node gets others
    monkeypatch.setenv("SLURM_JOB_ID", "101")
    job = worker.fingerprint()
    monkeypatch.setenv("SLURM_JOB_ID", "102")
    assert len({before, job, worker.fingerprint()}) == 3
    monkeypatch.setenv("SLURM_STEP_ID", "1")
    assert worker.fingerprint() not in {before, job}
    monkeypatch.delenv("SLURM_JOB_ID")
    monkeypatch.delenv("SLURM_STEP_ID")
    # a copy of the package, one of its files then edited (touched)
    import shutil

    copy = tmp_path / "saltpipe"
    shutil.copytree(Path(worker.__file__).parent, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(worker, "__file__", str(copy / "worker.py"))
    first = worker.fingerprint()
    stat = (copy / "dc" / "kernel.py").stat()
    os.utime(copy / "dc" / "kernel.py", ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))
    assert worker.fingerprint() != first


def test_a_dc_jobs_own_process_stays_thin():
    """The job's process (workflow/scripts/dc_run.py before it hands its run over) imports
    the standard library's few modules and saltpipe.worker alone: no numpy, numba, xarray,
    Snakemake, nor importlib.metadata (65 ms a job)."""
    code = ("import importlib.util, sys; "
            f"spec = importlib.util.spec_from_file_location('job', {str(ROOT / 'workflow' / 'scripts' / 'dc_run.py')!r}); "
            "module = importlib.util.module_from_spec(spec); spec.loader.exec_module(module); "
            "heavy = [m for m in ('numpy', 'numba', 'xarray', 'snakemake', 'importlib.metadata') "
            "if m in sys.modules]; "
            "assert not heavy, heavy; assert 'saltpipe.worker' in sys.modules")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
