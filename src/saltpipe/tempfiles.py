"""The temporary file of an atomic write, and those that killed writers left.

Every file saltpipe writes is written to a temporary file in the same folder, then renamed
over its path (os.replace), so that no reader ever sees half a file. The temporary file of
`path` is `.<name>.tmp<pid>`, or `.<stem>.tmp<pid><suffix>` for a writer that chooses the
format by the suffix (matplotlib). A process that is killed (SIGKILL, a cluster's time limit) leaves
its temporary file behind; the next write of the same path removes it. That is safe under
Snakemake, which gives each output one job at a time (a DC run's writes are under its run
lock as well).
"""
from __future__ import annotations

import logging
import os
import re
from pathlib import Path

log = logging.getLogger("saltpipe")


def temporary_path(path, keep_suffix: bool = False) -> Path:
    """The temporary file for an atomic write of `path` by this process (its suffix last
    with keep_suffix), once the temporary files of `path` that other (stopped) processes
    left are removed."""
    path = Path(path)
    remove_stale(path)
    if keep_suffix:
        return path.with_name(f".{path.stem}.tmp{os.getpid()}{path.suffix}")
    return path.with_name(f".{path.name}.tmp{os.getpid()}")


def remove_stale(path) -> list[Path]:
    """Remove the temporary files of `path` left by processes other than this one; returns
    them (either naming of temporary_path)."""
    path = Path(path)
    if not path.parent.is_dir():
        return []
    mine = str(os.getpid())
    forms = (re.compile(re.escape(f".{path.stem}.tmp") + r"(\d+)" + re.escape(path.suffix)),
             re.compile(re.escape(f".{path.name}.tmp") + r"(\d+)"))
    removed = []
    candidates = {*path.parent.glob(f".{path.stem}.tmp*"), *path.parent.glob(f".{path.name}.tmp*")}
    for candidate in sorted(candidates):
        match = next((m for form in forms if (m := form.fullmatch(candidate.name))), None)
        if match is not None and match[1] != mine:
            candidate.unlink(missing_ok=True)
            log.info("removed %s, left by a stopped process that was writing %s",
                     candidate, path.name)
            removed.append(candidate)
    return removed
