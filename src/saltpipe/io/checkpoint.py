"""Checkpoint files of the DC runs (npz): everything a dc.run.State holds, and the key
(the SHA-256 of the config section) of the settings it was made with.
"""
from __future__ import annotations

import logging
import os
from pathlib import Path

import numpy as np


log = logging.getLogger("saltpipe.dc")


def save_checkpoint(state, path, key: str) -> None:
    """Write the state (a dc.run.State) atomically: a temporary file of this process, then
    a rename (the temporary file is removed if anything fails)."""
    from ..dc.run import state_arrays   # (here: io does not import the kernel)

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.tmp{os.getpid()}.npz")
    try:
        np.savez(tmp, key=np.array(key), **state_arrays(state))
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def load_checkpoint(path, key: str):
    """The checkpointed dc.run.State if the file exists and was made with the same
    settings, else None."""
    from ..dc.run import state_from_arrays

    path = Path(path)
    if not path.exists():
        return None
    with np.load(path) as data:
        if str(data["key"]) != key:
            log.warning("checkpoint %s was made with other settings: starting afresh", path)
            return None
        return state_from_arrays(data)
