"""A sweep read back as one object: :func:`open_results` combines one kind of per-case
output over every case of a results folder.

A kind is the folder under results/ that holds one file per case, <folder>/<case>.nc, or,
with "/runs", the DC runs of each case under it, <folder>/<case>/M<value>.nc:

=============================  =============================================
kind                           files
=============================  =============================================
pt_analytic                    results/pt_analytic/<case>.nc
pt_numeric                     results/pt_numeric/<case>.nc
stability                      results/stability/<case>.nc
dc                             results/dc/<case>.nc
dc/runs                        results/dc/<case>/M<value>.nc
studies/<study>                results/studies/<study>/<case>.nc
studies/<study>/runs           results/studies/<study>/<case>/M<value>.nc
=============================  =============================================

Files that share every coordinate but their case's (and a run's hold_up_target) stack
into one Dataset; others, such as PT families, whose rebound_vy differ, cannot without
padding, and come as a DataTree with one node per case.
"""
from __future__ import annotations

from pathlib import Path

import xarray as xr

from .._version import __version__
from ..config import run_name
from .netcdf import case_coords, open_dataset
from .variables import annotate

#: kinds with a fixed folder; studies/<study> and studies/<study>/runs besides
KINDS = ("pt_analytic", "pt_numeric", "stability", "dc", "dc/runs")
RUNS = "/runs"
#: the coordinates that say which case (and run) a file is of: the keys of the combination
CASE_KEYS = ("case", "St", "Sh")
RUN_KEY = "hold_up_target"
#: stack exactly: every variable along the new dimension, nothing aligned or filled
_STACK = dict(data_vars="all", compat="equals", join="exact", combine_attrs="drop_conflicts")


def open_results(kind: str, results="results") -> xr.Dataset | xr.DataTree:
    """One kind of per-case output of the results folder `results`, over every case, in
    memory (the files are closed on return).

    kind: "pt_analytic", "pt_numeric", "stability", "dc" (results/dc/<case>.nc),
    "dc/runs" (results/dc/<case>/M<value>.nc), "studies/<study>" or "studies/<study>/runs".

    Returns a Dataset along a dimension `case` (the case names, with St and Sh as
    coordinates on it; runs along `hold_up_target` too) when the files share every other
    coordinate, each variable's dimensions and, for runs, the hold-up grid; else a
    DataTree with one node per case (named as the case; runs one node each under it,
    named M<value>), each node the file's Dataset. Cases come in order of St, then Sh;
    runs in order of hold_up_target. The attributes are those every file has alike, with
    `combined_from` (the files, relative to results) and `history`.
    """
    root = Path(results)
    if not root.is_dir():
        raise ValueError(f"open_results: results={str(results)!r} is not a folder (the "
                         "pipeline's results folder, where snakemake writes results/...)")
    folder, runs = _kind_folder(kind, root)
    found = _runs(root / folder) if runs else _cases(root / folder)
    if not found:
        pattern = f"{folder}/<case>/M<value>.nc" if runs else f"{folder}/<case>.nc"
        raise ValueError(f"open_results: kind={kind!r}: no files {pattern} in {root} (a file "
                         "counts when it is named after the case and run its coordinates say)")
    found.sort(key=lambda item: _order(item[1]))
    datasets = [ds for _, ds in found]
    attrs = _attrs(datasets, f"saltpipe.open_results({kind!r}, results={str(results)!r})",
                   [path.relative_to(root).as_posix() for path, _ in found])
    combined = _stack_runs(datasets) if runs else _stack_cases(datasets)
    if combined is None:
        tree = {"/": xr.Dataset(attrs=attrs)}
        for ds in datasets:
            if runs:
                tree[_case(ds)] = xr.Dataset(coords={k: ds.coords[k] for k in CASE_KEYS})
                tree[f"{_case(ds)}/{_run(ds)}"] = ds
            else:
                tree[_case(ds)] = ds
        return xr.DataTree.from_dict(tree)
    combined.attrs = attrs
    return combined


def _kind_folder(kind, root: Path) -> tuple[str, bool]:
    """The folder under root of a kind, and whether its files are runs."""
    if isinstance(kind, str) and kind.startswith("studies/"):
        study = kind.removeprefix("studies/").removesuffix(RUNS)
        if study and "/" not in study and study not in (".", ".."):
            return f"studies/{study}", kind.endswith(RUNS)
    elif kind in KINDS:
        return kind.removesuffix(RUNS), kind.endswith(RUNS)
    studies = sorted(p.name for p in (root / "studies").glob("*") if p.is_dir())
    allowed = [*KINDS, *(f"studies/{s}{r}" for s in studies or ["<study>"] for r in ("", RUNS))]
    raise ValueError(f"open_results: kind={kind!r} is not a kind of per-case output; "
                     f"allowed: {', '.join(allowed)}")


def _attrs(datasets, call: str, paths) -> dict:
    """The attributes of the combination: those every file has alike, but a file's title
    and its case's St and Sh (coordinates here); its own title; where it came from."""
    common = xr.merge([xr.Dataset(attrs=ds.attrs) for ds in datasets],
                      combine_attrs="drop_conflicts").attrs
    cases = len({_case(ds) for ds in datasets})
    return {"title": f"{call}: {len(paths)} files of {cases} cases",
            **{k: v for k, v in common.items() if k not in ("title", "St", "Sh")},
            "combined_from": " ".join(paths),
            "history": f"{call}, saltpipe {__version__}"}


def _with_case_coords(ds: xr.Dataset) -> xr.Dataset:
    """ds with its case (and run) as coordinates: a file made before saltpipe wrote them
    has St and Sh only as attributes, and a DC run its hold_up_target as a variable."""
    if "case" not in ds.coords and {"St", "Sh"} <= ds.attrs.keys():
        coords = annotate(xr.Dataset(coords=case_coords(ds.attrs["St"], ds.attrs["Sh"])))
        ds = ds.assign_coords(coords.coords)
    if RUN_KEY in ds.data_vars and ds[RUN_KEY].ndim == 0:
        ds = ds.set_coords(RUN_KEY)
    return ds


def _case(ds: xr.Dataset):
    """The case a file says it is of, None if none."""
    return ds["case"].item() if "case" in ds.coords else None


def _run(ds: xr.Dataset):
    """The run (M<value>) a file says it is, None if none."""
    is_run = RUN_KEY in ds.coords and ds[RUN_KEY].ndim == 0
    return run_name(ds[RUN_KEY].item()) if is_run else None


def _cases(folder: Path) -> list:
    """(path, Dataset) of each file <case>.nc of folder whose coordinates say that case
    (critical_shields.nc, beside the families, is of no case)."""
    opened = [(path, _with_case_coords(open_dataset(path))) for path in sorted(folder.glob("*.nc"))]
    return [(path, ds) for path, ds in opened if path.stem == _case(ds)]


def _runs(folder: Path) -> list:
    """(path, Dataset) of each run <case>/M<value>.nc under folder whose coordinates say
    that case and hold-up."""
    opened = [(path, _with_case_coords(open_dataset(path)))
              for path in sorted(folder.glob("*/M*.nc"))]
    return [(path, ds) for path, ds in opened
            if path.parent.name == _case(ds) and path.stem == _run(ds)]


def _order(ds: xr.Dataset) -> tuple:
    """St, Sh and a run's hold-up: the order of the cases and runs."""
    return tuple(ds[key].item() for key in (*CASE_KEYS[1:], RUN_KEY)
                 if key in ds.coords and ds[key].ndim == 0)


def _share_layout(datasets, keys) -> bool:
    """Whether the datasets stack without padding: the same dimensions and sizes, the same
    coordinates (values too) but the keys, and each variable on the same dimensions."""
    def layout(ds):
        return (dict(ds.sizes), {name: var.dims for name, var in ds.data_vars.items()},
                sorted(set(ds.coords) - set(keys)))

    first = datasets[0]
    others = sorted(set(first.coords) - set(keys))
    return all(layout(ds) == layout(first)
               and all(ds.coords[name].variable.equals(first.coords[name].variable)
                       for name in others) for ds in datasets[1:])


def _along_case(datasets) -> xr.Dataset:
    return xr.concat(datasets, dim="case", coords=list(CASE_KEYS), **_STACK)


def _stack_cases(datasets) -> xr.Dataset | None:
    """One Dataset along case, or None if the files do not share their layout."""
    return _along_case(datasets) if _share_layout(datasets, CASE_KEYS) else None


def _stack_runs(datasets) -> xr.Dataset | None:
    """One Dataset along (case, hold_up_target), or None if the runs do not share their
    layout or the cases their hold-up grid (datasets in order of case, then hold-up)."""
    by_case = {}
    for ds in datasets:
        by_case.setdefault(_case(ds), []).append(ds)
    grids = {tuple(ds[RUN_KEY].item() for ds in runs) for runs in by_case.values()}
    if len(grids) > 1 or not _share_layout(datasets, (*CASE_KEYS, RUN_KEY)):
        return None
    return _along_case([xr.concat(runs, dim=RUN_KEY, coords=[RUN_KEY], **_STACK)
                        for runs in by_case.values()])
