"""Writing and opening the netCDF files: provenance (saltpipe version, git commit, the
config section that made a file and its SHA-256), atomic writes.
"""
from __future__ import annotations

import hashlib
import json
import os
import subprocess
from pathlib import Path

import xarray as xr

from .. import __version__
from .variables import annotate


def section_hash(section) -> str:
    """SHA-256 of a config section in canonical JSON: identifies what made an output."""
    text = json.dumps(section, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def git_commit() -> str:
    """The commit of the saltpipe source tree, '+dirty' if it has uncommitted changes."""
    here = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True,
                                text=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=here, capture_output=True, text=True, timeout=10).stdout
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return commit + ("+dirty" if dirty.strip() else "")


def provenance(config_section) -> dict:
    """Global attributes that say what made a file."""
    return {
        "Conventions": "CF-1.10",
        "source": "saltpipe",
        "references": "Valance & Berzi, J. Fluid Mech. (2022), saltation over rigid bumpy beds",
        "saltpipe_version": __version__,
        "git_commit": git_commit(),
        "config": json.dumps(config_section, sort_keys=True),
        "config_sha256": section_hash(config_section),
    }


def make_dataset(data: dict, coords: dict, title: str, config_section, attrs=None) -> xr.Dataset:
    """A Dataset from {name: (dims, values)} with units, long names and provenance (a
    comment in attrs is kept: annotate adds to it)."""
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(title=title, **(attrs or {}), **provenance(config_section))
    return annotate(ds)


def write_netcdf(ds: xr.Dataset, path) -> Path:
    """Write ds to path atomically: a temporary file in the same folder, then a rename,
    so that a failed write never leaves a half-written file behind."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def write_text_atomic(path, text: str) -> Path:
    """Write a small text file atomically (a temporary file, then a rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def open_dataset(path) -> xr.Dataset:
    """Open a saltpipe netCDF file fully into memory (the file is closed on return)."""
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()
