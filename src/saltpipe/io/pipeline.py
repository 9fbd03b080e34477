"""Reading the files one rule of the workflow leaves for another, checked: every reader of a
pipeline file says which kind of file it expects (KINDS), and a file that is not one — of
another kind, damaged, truncated — fails with PipelineFileError naming the file, what was
expected, what was found and how to make the file again.

A file's kind is its global attribute `saltpipe_kind`, which write_netcdf(ds, path, kind)
sets (docs/outputs.md); a file written before the attribute existed is checked by the
variables its kind needs instead.

Snakemake rebuilds a missing file, not a damaged one it thinks complete: the fix is to
remove the file and run again, or `snakemake --forcerun <rule>` (every job of that rule).
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

#: the global attribute that names a file's kind
KIND_ATTRIBUTE = "saltpipe_kind"


@dataclass(frozen=True)
class Kind:
    """A kind of pipeline file: what it is (in words) and the variables every reader may
    rely on (for a file without KIND_ATTRIBUTE, the test of its kind)."""

    what: str
    needs: tuple[str, ...] = ()


#: kind -> Kind; the kind is the rule that writes the file (for a DC run file, of every
#: rule that writes one: dc_run, dc_check_run, study_run, threshold_run)
KINDS = {
    "impact_shots": Kind("the impact shots (results/rebound/shots.nc)",
                         ("shot_status", "impact_vx", "rebound_vx", "contacts")),
    "rebound_law": Kind("the fitted rebound law (results/rebound/law.nc)",
                        ("a", "b", "a_y", "b_y")),
    "shot_sensitivity": Kind("the impact shots' sensitivity (results/rebound/sensitivity.nc)",
                             ("a_by_speed",)),
    "shot_robustness": Kind("the stiff and extreme impact shots (results/rebound/robustness.nc)",
                            ("e_vec_fine",)),
    "shot_convergence": Kind("the impact shots' work-precision study "
                             "(results/convergence/impact_shots.nc)", ("a_by_steps",)),
    "spin_shots": Kind("the spin shots (results/rebound/spin_shots.nc)", ("a", "b", "dc_e_vec")),
    "pt_analytic": Kind("an analytical PT family (results/pt_analytic/<case>.nc)",
                        ("hold_up", "flux", "stable", "rebound_vy", "critical_shields")),
    "critical_shields": Kind("the analytical Sh_c against St "
                             "(results/pt_analytic/critical_shields.nc)",
                             ("critical_shields", "critical_shields_St2")),
    "pt_trajectory": Kind("the trajectory of figure 12 (results/pt_analytic/trajectory.nc)",
                          ("x", "y")),
    "pt_numeric": Kind("a numerical PT family (results/pt_numeric/<case>.nc)",
                       ("hold_up", "flux", "stable", "rebound_vy", "critical_shields",
                        "profile_flux")),
    "stability": Kind("a case's stability file (results/stability/<case>.nc)",
                      ("analytic_stable", "numeric_stable")),
    "pt_extremes": Kind("the numerical PT in extreme cases "
                        "(results/convergence/pt_numeric_extremes.nc)", ("shields_factor",)),
    "pt_convergence": Kind("the numerical PT's work-precision study "
                           "(results/convergence/pt_numeric.nc)", ("hold_up_error",)),
    "law_uncertainty": Kind("the rebound law's uncertainty study "
                            "(results/studies/law_uncertainty/<case>.nc)", ("fold_hold_up_std",)),
    "dc_run": Kind("one DC run (results/dc/<case>/M<value>.nc, or a study's run)",
                   ("hold_up_target", "flux")),
    "dc_case": Kind("a case's DC runs over M (results/dc/<case>.nc)",
                    ("hold_up_target", "flux")),
    "dc_convergence": Kind("a DC work-precision study (results/convergence/dc/<knob>.nc)",
                           ("flux_mean",)),
    "dc_extremes": Kind("the DC runs in extreme cases (results/convergence/dc_extremes.nc)",
                        ("label",)),
    "switch_study": Kind("a switch study (results/studies/<study>/<case>.nc)",
                         ("flux_change",)),
    "threshold_study": Kind("the threshold study (results/studies/threshold/<case>.nc)",
                            ("critical_hold_up",)),
    "lammps_verification": Kind("the LAMMPS cross-check (results/verification/lammps.nc)"),
    "sweep": Kind("a sweep as one result (results/sweep.nc)", ("critical_shields",)),
}


class PipelineFileError(ValueError):
    """A file of the pipeline that is not what its reader expects (the message names the
    file, what was expected, what was found and how to rebuild it)."""


def writer_rule(path) -> str | None:
    """The rule of the workflow that writes the file at `path` (saltpipe.targets.OUTPUTS,
    matched on the path's end from results/ on; of several, the most specific pattern:
    results/studies/threshold/<case>.nc is threshold_study's, not switch_study's), None
    if no rule does."""
    from ..targets.paths import OUTPUTS

    text = Path(path).as_posix()
    found = []
    for rule, patterns in OUTPUTS.items():
        for pattern in (patterns,) if isinstance(patterns, str) else patterns:
            regex = re.sub(r"\\\{\w+\\\}", "[^/]+", re.escape(pattern))
            if re.search(r"(^|/)" + regex + "$", text):
                found.append((len(re.sub(r"\{\w+\}", "", pattern)), rule))
    return max(found)[1] if found else None


def rebuild_hint(path, present: bool = True) -> str:
    """How to make the file at `path` again, with Snakemake (present: it exists, damaged
    or of another kind, and Snakemake thinks it complete)."""
    rule = writer_rule(path)
    if not present:
        return ("run snakemake, which makes it" + (f" (rule {rule})" if rule else "")
                + ", or give the path of an existing file")
    also = (f", or `snakemake --cores N --forcerun {rule}` (which reruns every {rule} job)"
            if rule else "")
    return (f"rebuild it: remove it (`rm {path}`) and run snakemake again, which remakes a "
            f"missing file{also}; snakemake does not remake a damaged file it thinks complete")


def _fail(path, expected: str, found: str, present: bool = True) -> PipelineFileError:
    return PipelineFileError(f"{path}: expected {expected}; {found}. "
                             + rebuild_hint(path, present))


def check_kind(ds, path, kind: str, needs=()) -> None:
    """PipelineFileError unless the opened Dataset ds (of the file `path`) is of `kind`
    (its KIND_ATTRIBUTE, or for a file without one its kind's variables) and holds the
    variables `needs` too."""
    if kind not in KINDS:
        raise ValueError(f"kind {kind!r}: one of {', '.join(sorted(KINDS))}")
    expected = f"{KINDS[kind].what}, {KIND_ATTRIBUTE} = {kind!r}"
    stored = ds.attrs.get(KIND_ATTRIBUTE)
    if stored is not None and stored != kind:
        what = KINDS[stored].what if stored in KINDS else "no kind of saltpipe's"
        raise _fail(path, expected, f"it is {what} ({KIND_ATTRIBUTE} = {stored!r})")
    wanted = tuple(needs) if stored is not None else KINDS[kind].needs + tuple(needs)
    missing = [name for name in dict.fromkeys(wanted) if name not in ds.variables]
    if missing:
        title = ds.attrs.get("title")
        names = ", ".join(list(ds.variables)[:8]) or "none"
        seen = f"title: {title!r}" if title else f"variables: {names}"
        raise _fail(path, expected, f"it has no {', '.join(missing)} (its {seen})")


def unreadable(path, kind_what: str, err: Exception) -> PipelineFileError:
    """The error of a file that exists and does not open: truncated or not netCDF/JSON."""
    return _fail(path, kind_what, f"it does not read: truncated, damaged or not that format "
                 f"({type(err).__name__}: {err})")


def missing(path, kind_what: str) -> PipelineFileError:
    return _fail(path, kind_what, "there is no such file", present=False)


def read_pipeline_json(path, what: str, needs=()) -> dict:
    """A JSON file of the pipeline (a DC grid.json, a threshold step's state), checked: a
    mapping holding the keys `needs`; PipelineFileError naming the file otherwise."""
    path = Path(path)
    if not path.exists():
        raise missing(path, what)
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError) as err:
        raise unreadable(path, what, err) from None
    absent = [k for k in needs if not isinstance(data, dict) or k not in data]
    if absent:
        raise _fail(path, what, f"it has no {', '.join(absent)}")
    return data
