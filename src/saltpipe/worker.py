"""Many DC runs in few processes: a job hands its run to a warm worker process.

A DC run simulates for 0.05-1.5 s, but a process that starts for it pays 2-3 s before and
after: the interpreter, importing numpy, xarray and numba (1.2 s), numba's first use and
loading the kernels from its cache (0.9 s). So a dc_run job (and study_run, threshold_run,
dc_check_run, which run the same script) is a thin client: it imports nothing but the
standard library, and sends its task to a worker that has done all that once and runs
tasks one after the other, each exactly as the job would (stages.dc_run, the same bits).

- **Slots.** A worker serves one slot; a job takes the first free slot (an exclusive
  flock on slot<k>.lock, held for the job's length), so at most one job talks to a worker
  at a time and the number of workers is the number of jobs running at once. The slots
  are the cores the job may use (its CPU affinity), or SALTPIPE_WORKERS;
  SALTPIPE_WORKERS=0 runs every task in its own job's process, as before. With no free
  slot the job runs its task itself.
- **Which worker.** The folder of the slots, under the temporary directory and private to
  the user, is named after a fingerprint of the interpreter, saltpipe's source files (their
  size and modification time), the NUMBA_*, SALTPIPE_* and thread-count environment and
  the SLURM job (a group job's workers are its own): a changed checkout or environment
  gets new workers; the old ones leave when idle.
- **A task.** The job sends {"task", "kwargs", "log", "cwd"}; the worker acknowledges,
  runs stages.<task>(**kwargs) in cwd with saltpipe's logging to the job's log (and its
  console lines relayed to the job's stderr), logs the task's numba compile time as a job
  does at exit, and replies with the outcome. A task that raises fails only its job (the
  traceback in that job's log, one line on its stderr); the worker carries on. A job that
  dies or is killed mid-task closes its connection: the worker then exits at once (a
  watchdog thread), leaving the run's checkpoint for the resumed job, never finishing a
  run its job has given up. A worker that dies fails its job only; the next job starts a
  new one.
- **Lifetime.** A worker exits after IDLE_SECONDS without a task, or after MAX_TASKS.

Client side: submit(). Worker side: serve(), run as `python -m saltpipe.worker SOCKET`.
"""
from __future__ import annotations

import errno
import fcntl
import hashlib
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

#: the environment variable that sets the number of slots (0: no worker), and the one that
#: sets where their sockets live (default: the temporary directory)
SLOTS_VARIABLE = "SALTPIPE_WORKERS"
DIR_VARIABLE = "SALTPIPE_WORKER_DIR"
#: a worker leaves after this long without a task, or after this many tasks
IDLE_SECONDS = 30.0
MAX_TASKS = 1000
#: how long a job waits for a worker it started to listen
START_SECONDS = 60.0
#: the environment that changes what a worker computes or how fast
_ENV_PREFIXES = ("NUMBA_", "SALTPIPE_", "OMP_", "MKL_", "OPENBLAS_", "PYTHON")
#: a batch scheduler's allocation: its workers are its own (they run on its cores, and it
#: ends them with it), never shared with another allocation on the same node
_ENV_ALLOCATION = ("SLURM_JOB_ID", "SLURM_STEP_ID")
#: a Unix socket's path is at most 107 bytes on Linux
_MAX_SOCKET_PATH = 100


def slots() -> int:
    """The number of worker slots (SLOTS_VARIABLE, default the cores this process may use;
    0: none)."""
    value = os.environ.get(SLOTS_VARIABLE, "")
    try:
        return max(0, int(value)) if value.strip() else len(os.sched_getaffinity(0))
    except ValueError:
        raise ValueError(f"{SLOTS_VARIABLE}={value!r}: a whole number of worker slots "
                         "(0: every DC run in its own job's process)") from None


def fingerprint() -> str:
    """The interpreter, saltpipe's source files and the relevant environment, hashed."""
    digest = hashlib.sha256(sys.executable.encode())
    root = Path(__file__).resolve().parent
    for path in sorted(root.rglob("*.py")):
        info = path.stat()
        digest.update(f"{path}:{info.st_size}:{info.st_mtime_ns}".encode())
    for key in sorted(os.environ):
        if key.startswith(_ENV_PREFIXES) or key in _ENV_ALLOCATION:
            digest.update(f"{key}={os.environ[key]}".encode())
    return digest.hexdigest()[:16]


def folder() -> Path:
    """The folder of this fingerprint's slots (made private to the user), under
    DIR_VARIABLE if set, else the temporary directory."""
    root = os.environ.get(DIR_VARIABLE) or tempfile.gettempdir()
    if len(root) > _MAX_SOCKET_PATH - 50 and not os.environ.get(DIR_VARIABLE):
        root = "/tmp"        # (a long TMPDIR, as some clusters set: the socket must fit)
    base = Path(root) / f"saltpipe-workers-{os.getuid()}"
    base.mkdir(mode=0o700, parents=True, exist_ok=True)
    path = base / fingerprint()
    path.mkdir(mode=0o700, exist_ok=True)
    return path


# --- the job's side ------------------------------------------------------------------------
#: the process id of the worker that took this process's last task (None: none did)
last_worker = None


class _NoWorker(Exception):
    """The task was not handed over (no slot, no worker): the job runs it itself."""


def _take_slot(where: Path, count: int):
    """The first free slot: (its number, its locked file), or None."""
    for k in range(count):
        handle = open(where / f"slot{k}.lock", "a+")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        return k, handle
    return None


def _start_worker(where: Path, slot: int, path: Path):
    path.unlink(missing_ok=True)
    with open(where / f"slot{slot}.err", "ab") as err:
        subprocess.Popen([sys.executable, "-m", "saltpipe.worker", str(path)],
                         stdin=subprocess.DEVNULL, stdout=err, stderr=err, cwd="/",
                         start_new_session=True, close_fds=True)


def _connect(where: Path, slot: int) -> socket.socket:
    """A connection to the slot's worker, started if none listens."""
    path = where / f"slot{slot}.sock"
    if len(str(path)) > _MAX_SOCKET_PATH:
        raise _NoWorker(f"socket path too long: {path}")
    started = None
    while True:
        conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            conn.connect(str(path))
            return conn
        except OSError as err:
            conn.close()
            if err.errno not in (errno.ENOENT, errno.ECONNREFUSED):
                raise _NoWorker(f"cannot reach the worker: {err}") from None
        if started is None:
            _start_worker(where, slot, path)
            started = time.monotonic()
        elif time.monotonic() - started > START_SECONDS:
            raise _NoWorker(f"the worker of slot {slot} did not start in {START_SECONDS:g} s "
                            f"(its errors: {where / f'slot{slot}.err'})")
        time.sleep(0.02)


def _lines(conn: socket.socket):
    """The JSON messages the worker sends, one per line, until it closes."""
    buffer = b""
    while True:
        chunk = conn.recv(65536)
        if not chunk:
            return
        buffer += chunk
        while b"\n" in buffer:
            line, buffer = buffer.split(b"\n", 1)
            yield json.loads(line)


def _hand_over(conn: socket.socket, request: dict) -> int:
    global last_worker
    accepted = False
    try:
        conn.sendall(json.dumps(request).encode() + b"\n")
        for message in _lines(conn):
            if "accepted" in message:
                accepted = True
                last_worker = message.get("pid")
            elif "console" in message:
                sys.stderr.write(message["console"])
                sys.stderr.flush()
            elif "done" in message:
                if message.get("error"):
                    sys.stderr.write(message["error"].rstrip("\n") + "\n")
                return int(message["done"])
    except OSError as err:
        if not accepted:
            raise _NoWorker(f"the worker went away: {err}") from None
    if not accepted:       # it left (idle) as we came: the task is ours still
        raise _NoWorker("the worker closed before taking the task")
    sys.stderr.write(f"saltpipe: the DC worker died during the task (its log: {request['log']})\n")
    return 1


def submit(task: str, kwargs: dict, log: str, inline) -> int:
    """Run stages.<task>(**kwargs) in a warm worker, its logging to log; inline() runs it
    in this process instead (no slot free, SALTPIPE_WORKERS=0, or no worker to be had).
    Returns the job's exit code (0: done)."""
    count = slots()
    if count == 0:
        return inline()
    request = {"task": task, "kwargs": kwargs, "log": str(Path(log).resolve()),
               "cwd": os.getcwd()}
    json.dumps(request)           # (a task's arguments are plain data: fail here if not)
    where = folder()
    reason = ""
    for _attempt in range(3):
        taken = _take_slot(where, count)
        if taken is None:         # more jobs at once than slots: this one runs its own
            return inline()
        slot, handle = taken
        try:
            with _connect(where, slot) as conn:
                return _hand_over(conn, request)
        except _NoWorker as err:
            reason = str(err)
        finally:
            handle.close()
    sys.stderr.write(f"saltpipe: no DC worker ({reason}): the run goes on in the job's process\n")
    return inline()


# --- the worker's side ---------------------------------------------------------------------
class _Relay:
    """A stream that sends what is written to it to the job, as console messages."""

    def __init__(self, conn: socket.socket, lock: threading.Lock):
        self.conn, self.lock = conn, lock

    def write(self, text: str):
        if text:
            with self.lock:
                self.conn.sendall(json.dumps({"console": text}).encode() + b"\n")

    def flush(self):
        pass


def _watch(conn: socket.socket, done: threading.Event):
    """Exit the worker at once if the job goes away before its task is done."""
    try:
        while not done.is_set():
            if not conn.recv(1):
                break
    except OSError:
        pass
    if not done.is_set():
        os._exit(3)


#: the line a task's log begins with: which worker ran it (tests and .ci/slurm-smoke look
#: for it)
WORKER_LINE = "run by the warm DC worker, pid {pid}, its task {number}"


def _run_task(conn: socket.socket, request: dict, lock: threading.Lock, number: int) -> None:
    import logging

    from . import stages, timing

    done = threading.Event()
    threading.Thread(target=_watch, args=(conn, done), daemon=True).start()
    os.chdir(request["cwd"])
    relay = _Relay(conn, lock)
    stages.configure_logging(request["log"], stream=relay, at_exit=False)
    stages.log.info(WORKER_LINE.format(pid=os.getpid(), number=number))
    compiled0, functions0 = timing.compile_seconds(), timing.compiled_functions()
    code, error = 0, ""
    try:
        getattr(stages, request["task"])(**request["kwargs"])
    except Exception as err:       # the job's failure, not the worker's
        from .io import RunLocked

        code = 1
        if isinstance(err, RunLocked):
            stages.log.error("%s", err)
            error = f"saltpipe: {err}"
        else:
            stages.log.error("the job failed", exc_info=True)
    finally:
        timing.log.info(timing.COMPILE_LINE.format(
            seconds=timing.compile_seconds() - compiled0,
            functions=timing.compiled_functions() - functions0))
        root = logging.getLogger()
        for handler in list(root.handlers):
            handler.flush()
            if isinstance(handler, logging.FileHandler):
                handler.close()
            root.removeHandler(handler)
    done.set()
    with lock:
        conn.sendall(json.dumps({"done": code, "error": error}).encode() + b"\n")


def serve(path) -> None:
    """Listen on the Unix socket `path` and run the tasks sent there, one at a time, until
    IDLE_SECONDS pass without one or MAX_TASKS are done."""
    path = Path(path)
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    path.unlink(missing_ok=True)
    listener.bind(str(path))
    listener.listen(1)
    listener.settimeout(IDLE_SECONDS)
    path.with_suffix(".pid").write_text(f"{os.getpid()}\n")
    from . import stages  # noqa: F401  (the imports and the kernels, once: what a worker is for)
    try:
        for task in range(1, MAX_TASKS + 1):
            try:
                conn, _ = listener.accept()
            except socket.timeout:
                return
            conn.settimeout(None)
            with conn:
                line = b""
                while not line.endswith(b"\n"):
                    chunk = conn.recv(65536)
                    if not chunk:
                        break
                    line += chunk
                if not line.endswith(b"\n"):
                    continue
                lock = threading.Lock()
                with lock:
                    conn.sendall(json.dumps({"accepted": True, "pid": os.getpid()}).encode()
                                 + b"\n")
                _run_task(conn, json.loads(line), lock, task)
    finally:
        listener.close()
        path.unlink(missing_ok=True)
        path.with_suffix(".pid").unlink(missing_ok=True)


if __name__ == "__main__":
    serve(sys.argv[1])
