"""Checkpoint files of the DC runs (npz): what a resumed dc.run.State needs — everything it
holds, but of the record buffers (jumps, bounces, the collision log) only their rows in use
and their capacity — the key (the SHA-256 of the config section) of the settings it was made
with, and a checksum of the stored arrays. A checkpoint is verified on load; one that does
not verify (truncated, emptied, altered, not a checkpoint) is moved aside to
`<name>.corrupt` with a warning that says why, and the run starts afresh: a broken file
never locks a run in a crash loop.

The file is not compressed: of the full config's run at M = 0.04 (387 particles), cutting
the buffers takes the final checkpoint from 18.3 MB to 6.4 MB; deflate would save another
1.4 MB at 30 times the write time (0.9 s against 0.03 s), every checkpoint_interval.
"""
from __future__ import annotations

import errno
import fcntl
import hashlib
import logging
import os
import zipfile
import zlib
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from ..tempfiles import remove_stale, temporary_path

log = logging.getLogger("saltpipe.dc")

#: the entries every checkpoint has besides the state's arrays
_META = ("key", "checksum")
#: the record buffers a checkpoint stores only in part: buffer -> the count of its rows in
#: use (the kernel writes rows past it before it reads them); `<buffer>_rows` holds the
#: buffer's capacity, to restore it as it was (zeros past the count)
_TRIMMED = {"jumps": "n_jumps", "bounces": "n_bounces", "collision_log": "n_collisions"}


class CorruptCheckpoint(Exception):
    """A checkpoint file that does not verify (the message says why)."""


def _checksum(arrays: dict) -> str:
    """SHA-256 over every entry's name, dtype, shape and bytes, in sorted name order."""
    digest = hashlib.sha256()
    for name in sorted(arrays):
        value = np.ascontiguousarray(arrays[name])
        digest.update(f"{name}|{value.dtype.str}|{value.shape}|".encode())
        digest.update(value.tobytes())
    return digest.hexdigest()


def save_checkpoint(state, path, key: str) -> None:
    """Write the state (a dc.run.State) atomically: a temporary file of this process, then
    a rename (the temporary file is removed if anything fails)."""
    from ..dc.run import state_arrays   # (here: io does not import the kernel)

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_path(path, keep_suffix=True)      # .<stem>.tmp<pid>.npz
    arrays = _stored(state_arrays(state))
    try:
        np.savez(tmp, key=np.array(key), checksum=np.array(_checksum(arrays)), **arrays)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def _stored(values: dict) -> dict:
    """The arrays a checkpoint stores of a state's values (dc.run.state_arrays): the
    record buffers cut to their rows in use, with their capacity beside them."""
    arrays = {name: np.asarray(value) for name, value in values.items()}
    for name, count in _TRIMMED.items():
        buffer = arrays[name]
        arrays[f"{name}_rows"] = np.array(buffer.shape[0])
        arrays[name] = buffer[:int(arrays[count][0])]
    return arrays


def _restored(arrays: dict) -> dict:
    """The state's values of a checkpoint's arrays (the inverse of _stored; a checkpoint
    written before the buffers were cut has no `<buffer>_rows` and is read as it is)."""
    arrays = dict(arrays)
    for name in _TRIMMED:
        rows = arrays.pop(f"{name}_rows", None)
        if rows is None:
            continue
        used = arrays[name]
        if np.ndim(rows) != 0 or used.ndim != 2 or int(rows) < used.shape[0]:
            raise CorruptCheckpoint(f"{name}: {used.shape} rows in use, capacity {rows}")
        full = np.zeros((int(rows), used.shape[1]), dtype=used.dtype)
        full[:used.shape[0]] = used
        arrays[name] = full
    return arrays


def _read_verified(path: Path) -> tuple[str, dict]:
    """(key, arrays) of a checkpoint file, or CorruptCheckpoint saying what is wrong."""
    from ..dc.run import STATE_ARRAYS, STATE_SCALARS

    try:
        with np.load(path, allow_pickle=False) as data:
            names = set(data.files)
            missing = sorted((set(_META) | set(STATE_SCALARS) | set(STATE_ARRAYS)) - names)
            if missing:
                raise CorruptCheckpoint(f"entries missing: {', '.join(missing)}")
            arrays = {name: data[name] for name in names - set(_META)}
            key, checksum = str(data["key"]), str(data["checksum"])
    except (zipfile.BadZipFile, EOFError, OSError, ValueError, KeyError, zlib.error) as err:
        raise CorruptCheckpoint(f"unreadable ({type(err).__name__}: {err})") from err
    if _checksum(arrays) != checksum:
        raise CorruptCheckpoint("its checksum does not match its arrays")
    return key, arrays


def load_checkpoint(path, key: str):
    """The checkpointed dc.run.State if the file exists, verifies and was made with the
    same settings (key); else None (a file that does not verify is moved aside)."""
    from ..dc.run import state_from_arrays

    path = Path(path)
    if not path.exists():
        return None
    try:
        stored_key, arrays = _read_verified(path)
        if stored_key != key:
            log.warning("checkpoint %s was made with other settings: not resumed, starting "
                        "afresh", path)
            return None
        return state_from_arrays(_restored(arrays))
    except (CorruptCheckpoint, ValueError) as err:
        aside = path.with_name(path.name + ".corrupt")
        os.replace(path, aside)
        log.warning("checkpoint %s does not verify (%s): moved to %s, starting afresh",
                    path, err, aside.name)
        return None


class RunLocked(RuntimeError):
    """Another process holds the lock of this DC run."""


_LOCK_WARNED = []


def lock_path(checkpoint) -> Path:
    """The lock file of the run whose checkpoint is `checkpoint` (M<v>.checkpoint.npz ->
    M<v>.lock, beside it)."""
    checkpoint = Path(checkpoint)
    name = checkpoint.name
    stem = name[: -len(".checkpoint.npz")] if name.endswith(".checkpoint.npz") else checkpoint.stem
    return checkpoint.with_name(stem + ".lock")


@contextmanager
def run_lock(checkpoint):
    """Hold an advisory exclusive lock (fcntl) on the run's lock file for the block: a
    second process on the same run stops at once with RunLocked. Where the file system
    does not support locks (some NFS or Lustre mounts), warn once and go on unlocked. The
    (empty) lock file stays: removing it would let a third process lock a new file while
    the second still holds the old one."""
    path = lock_path(checkpoint)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError as err:
            raise RunLocked(f"{path} is locked: another process is running this DC run "
                            "(two snakemake invocations on one results/ folder?); wait for "
                            "it or stop it, then run again") from err
        except OSError as err:
            if err.errno not in (errno.ENOLCK, errno.EOPNOTSUPP, errno.ENOSYS, errno.EINVAL):
                raise
            if not _LOCK_WARNED:
                _LOCK_WARNED.append(True)
                log.warning("the file system of %s does not support locks (%s): DC runs go "
                            "on without one, so do not run two on the same folder", path, err)
        yield path
    finally:
        os.close(fd)     # (releases the lock)


def remove_stale_temporaries(checkpoint, *outputs) -> list[Path]:
    """Remove the temporary files a killed process of this run left (of its checkpoint
    `.M<v>.checkpoint.tmp<pid>.npz`, of each output `.M<v>.nc.tmp<pid>`: tempfiles'
    naming, which save_checkpoint and io.write_netcdf use): call it holding the run's lock
    (run_lock), under which no other process writes them. Returns those removed."""
    return [found for path in (checkpoint, *outputs) for found in remove_stale(path)]
