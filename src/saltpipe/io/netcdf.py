"""Writing and opening the netCDF files: provenance (saltpipe version, git commit, the
config section that made a file and its SHA-256), atomic writes, and what CF 1.10 asks of
the file itself (a history line, no _FillValue on coordinates, string labels).
"""
from __future__ import annotations

import errno
import hashlib
import json
import os
import shutil
import subprocess
from datetime import datetime, timezone
from pathlib import Path

import xarray as xr

from .._version import __version__
from ..tempfiles import temporary_path
from ..config import case_name
from .pipeline import KIND_ATTRIBUTE, KINDS, PipelineFileError, check_kind, missing, unreadable
from .variables import annotate, register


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
    the build backend recorded it in saltpipe/_build.py (build-backend/saltpipe_build.py);
    None if it recorded none (built outside git and a git archive) or saltpipe was never
    built (a source tree on sys.path)."""
    try:
        from .. import _build
    except ImportError:
        return None
    if not _build.commit:
        return None
    return _build.commit + ("+dirty" if _build.dirty else "")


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


register({"case": ("1", "name of the case, St<St>_Sh<Sh> as in the paths of its files")})


def case_coords(St, Sh) -> dict:
    """The scalar coordinates of a per-case file: the case's name (as in its path), St and
    Sh. Coordinates, not only attributes, so that the files of a sweep combine along a
    `case` dimension with St and Sh on it (saltpipe.open_results)."""
    return {"case": case_name(St, Sh), "St": float(St), "Sh": float(Sh)}


def make_dataset(data: dict, coords: dict, title: str, config_section, attrs=None,
                 case=None) -> xr.Dataset:
    """A Dataset from {name: (dims, values)} with units, long names and provenance (a
    comment in attrs is kept: annotate adds to it).

    case: (St, Sh) of a per-case file: its case_coords, and St and Sh also as global
    attributes (as files had them before the coordinates)."""
    if case is not None:
        coords = {**coords, **case_coords(*case)}
        attrs = {"St": float(case[0]), "Sh": float(case[1]), **(attrs or {})}
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(title=title, **(attrs or {}), **provenance(config_section))
    return annotate(ds)


#: the dimension a string-valued coordinate lies on in a file: CF coordinate variables are
#: numeric (§1.3), so a string one is stored as a label (§6.1) on a dimension of its own
LABEL_DIM = "{}_index"


def _cf_file_form(ds: xr.Dataset, path: Path) -> tuple[xr.Dataset, dict]:
    """ds as its file holds it, and the encoding: a line appended to history (CF §2.6.2),
    string coordinates as labels on LABEL_DIM, and no _FillValue on coordinates (CF §2.5.1:
    they may not have one; xarray gives float variables a NaN one by default, which data
    variables keep, so that NaN reads back as missing)."""
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    line = f"{stamp} saltpipe {__version__}: wrote {path}"
    history = ds.attrs.get("history")
    out = ds.assign_attrs(history=f"{history}\n{line}" if history else line)
    labels = {name: LABEL_DIM.format(name) for name in ds.dims
              if name in ds.coords and ds[name].dtype.kind in "OUS"}
    out = out.rename_dims(labels)
    return out, {name: {"_FillValue": None} for name in out.coords}


class OutputWriteError(OSError):
    """A result file that could not be written (the message names the file, the cause
    and what to do)."""


#: what a netCDF-4 file holds besides its variables' bytes (HDF5's headers and B-trees, a
#: few kB for saltpipe's files), allowed for by the free-space check before a write
FILE_OVERHEAD = 1 << 20


def _free_bytes(folder: Path) -> int:
    return shutil.disk_usage(folder).free


def _megabytes(n: int) -> str:
    return f"{n / 1e6:.3g} MB"


def _no_space(path: Path, need: int, free: int) -> OutputWriteError:
    err = OutputWriteError(
        f"cannot write {path}: no space left on device ({_megabytes(free)} free on the file "
        f"system of {path.parent}; the file needs about {_megabytes(need)}): free some "
        "space there, or run in a results folder on another disk, then run again")
    err.errno = errno.ENOSPC
    return err


def _write_error(path: Path, err: Exception, need: int) -> OutputWriteError:
    """The error of a failed write, naming the file and the cause: netCDF-C reports a full
    disk as 'NetCDF: HDF error' (RuntimeError) and names no file; the free space says."""
    if getattr(err, "errno", None) in (errno.ENOSPC, errno.EDQUOT):
        return _no_space(path, need, _free_bytes(path.parent))
    try:
        free = _free_bytes(path.parent)
    except OSError:
        free = None
    if free is not None and free < need:
        return _no_space(path, need, free)
    return OutputWriteError(f"cannot write {path}: {type(err).__name__}: {err}")


def write_netcdf(ds: xr.Dataset, path, kind: str | None = None) -> Path:
    """Write ds to path atomically: a temporary file in the same folder, then a rename,
    so that a failed write never leaves a half-written file behind. The file is CF 1.10
    (_cf_file_form); open_dataset gives ds back, its history line added. kind (KINDS):
    the file's global attribute saltpipe_kind, which the checked readers test.

    Before writing, the free space of the folder is checked against the file's size (its
    variables' bytes and FILE_OVERHEAD); a failed write raises OutputWriteError naming the
    file and the cause (no space left on device, or netCDF's error)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if kind is not None:
        if kind not in KINDS:
            raise ValueError(f"write_netcdf: kind {kind!r}: one of {', '.join(sorted(KINDS))}")
        ds = ds.assign_attrs({KIND_ATTRIBUTE: kind})
    tmp = temporary_path(path)
    cf, encoding = _cf_file_form(ds, path)
    need = int(cf.nbytes) + FILE_OVERHEAD
    free = _free_bytes(path.parent)
    if free < need:
        raise _no_space(path, need, free)
    try:
        cf.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
        os.replace(tmp, path)
    except (OSError, RuntimeError) as err:
        raise _write_error(path, err, need) from err
    finally:
        tmp.unlink(missing_ok=True)
    return path


def write_text_atomic(path, text: str) -> Path:
    """Write a text file atomically, as UTF-8 (a temporary file, then a rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_path(path)
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def open_dataset(path, variables=None, kind: str | None = None, needs=()) -> xr.Dataset:
    """Open a saltpipe netCDF file fully into memory (the file is closed on return), its
    string labels back as the coordinates of their dimensions (the inverse of
    write_netcdf's LABEL_DIM); with variables (names), only those of them the file has,
    with their coordinates (a PT family's few scalars without its profiles: a tenth of the
    time).

    kind (a pipeline file's kind, KINDS) checks the file: one that is missing, does not
    read (truncated, damaged), is of another kind or lacks the variables `needs` raises
    io.PipelineFileError naming the file, what was expected and how to rebuild it
    (read_pipeline_file)."""
    if kind is not None and kind not in KINDS:
        raise ValueError(f"open_dataset: kind {kind!r}: one of {', '.join(sorted(KINDS))}")
    what = KINDS[kind].what if kind is not None else ""
    if kind is not None and not Path(path).exists():
        raise missing(path, what)
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            if kind is not None:
                check_kind(ds, path, kind, needs)
            if variables is not None:
                ds = ds[[name for name in variables if name in ds.data_vars]]
            ds = ds.load()
    except PipelineFileError:
        raise
    except (OSError, RuntimeError, ValueError) as err:
        if kind is None:
            raise
        raise unreadable(path, what, err) from None
    labels = {LABEL_DIM.format(name): name for name in ds.coords
              if ds[name].dims == (LABEL_DIM.format(name),)}
    return ds.swap_dims(labels)


def read_pipeline_file(path, kind: str, needs=(), variables=None) -> xr.Dataset:
    """A file one rule of the workflow wrote for another, checked to be of `kind` and to
    hold `needs` (open_dataset with kind)."""
    return open_dataset(path, variables=variables, kind=kind, needs=needs)
