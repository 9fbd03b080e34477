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


#: set by the workflow (workflow/rules/common.smk) to the folder of its Snakefile, for its jobs
WORKFLOW_DIR_VARIABLE = "SALTPIPE_WORKFLOW_DIR"


def _git(folder, *args) -> str | None:
    """The output of git in folder; None if git fails there (no work tree, no git)."""
    try:
        return subprocess.run(["git", *args], cwd=folder, capture_output=True, text=True,
                              timeout=10, check=True).stdout
    except (OSError, subprocess.SubprocessError):
        return None


def _tree_commit(folder) -> str | None:
    """HEAD of the git work tree holding folder, '+dirty' if a tracked file has uncommitted
    changes; None outside a work tree."""
    commit = _git(folder, "rev-parse", "HEAD")
    changes = _git(folder, "status", "--porcelain", "--untracked-files=no")
    if commit is None or changes is None:
        return None
    return commit.strip() + ("+dirty" if changes.strip() else "")


def _built_commit() -> str | None:
    """The commit saltpipe was built from, '+dirty' if its tree had uncommitted changes, as
    setuptools-scm recorded it in saltpipe/_build.py; None if it recorded none (built outside
    git) or saltpipe was never built (a source tree on sys.path)."""
    try:
        from .. import _build
    except ImportError:
        return None
    if not _build.commit:
        return None
    # from git, setuptools-scm writes 'g' and the hash (git describe's form)
    commit = _build.commit.removeprefix("g")
    return commit + ("+dirty" if _build.dirty else "")


def git_commit() -> str:
    """The commit of the code that makes an output, '+dirty' if it had uncommitted changes:

    - in a workflow job, that of the workflow's git tree (WORKFLOW_DIR_VARIABLE): the rules and
      scripts that ran are there (and the package too, installed with pip install -e);
    - else that of the package's own tree, if saltpipe is imported from a git checkout;
    - else the commit saltpipe was built from (pip install . puts it where no git tree is);
    - else 'unknown'.

    saltpipe_version says which package ran, also when it is not the workflow's commit.
    """
    workflow = os.environ.get(WORKFLOW_DIR_VARIABLE)
    if workflow and (commit := _tree_commit(workflow)):
        return commit
    package = Path(__file__).resolve().parents[1]
    # a package in site-packages may still lie inside some git tree (a venv in a repository):
    # only a tree that tracks the package's files is its source
    if (_git(package, "ls-files", "--error-unmatch", "__init__.py") is not None
            and (commit := _tree_commit(package))):
        return commit
    return _built_commit() or "unknown"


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
    """A Dataset from {name: (dims, values)} with units, long names and provenance."""
    ds = xr.Dataset(data, coords=coords)
    annotate(ds)
    ds.attrs.update(title=title, **(attrs or {}), **provenance(config_section))
    return ds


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
