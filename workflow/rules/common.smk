# Configuration, naming and the functions of every rules file, collected here as snakemake
# --lint asks (it flags a file with both a `def` and the word "rule" before a colon on one
# line, a comment's too: hence no rules here, and the wording of some docstrings).
#
# No `configfile:` directive: Snakemake would merge a --configfile over it, and every
# config under config/ is complete on its own. Without --configfile the paper's
# reproduction, config/config.yaml, is used, with any --config values merged over it
# (saltpipe.workflow.workflow_config).

import os
import re
import sys
from pathlib import Path

from snakemake.io import strip_wildcard_constraints

from saltpipe.config import ConfigError, case_name, cases, dc_settings, number_name, pt_case_entry
from saltpipe.workflow import workflow_config

try:
    _validated = workflow_config(workflow, config)
except ConfigError as _err:
    sys.stderr.write(f"saltpipe: {_err}\n")
    sys.exit(1)
config.clear()
config.update(_validated)

# the jobs record the commit of this workflow's tree in their outputs (io.netcdf.git_commit),
# wherever saltpipe is installed: its site-packages copy is in no git tree. Set, not read,
# hence no envvars: directive; a job, here or on a cluster node, inherits it.
os.environ.update(SALTPIPE_WORKFLOW_DIR=str(workflow.basedir))  # io.netcdf.WORKFLOW_DIR_VARIABLE

# every job writes under the working directory: say so at once if it cannot (a read-only
# results/ otherwise ends in an OSError traceback from Snakemake or a job)
for _folder in (Path.cwd(), Path.cwd() / "results"):
    if _folder.exists() and not os.access(_folder, os.W_OK | os.X_OK):
        sys.stderr.write(
            f"saltpipe: {_folder} is not writable: the outputs go there; make it "
            "writable or run from another directory (snakemake --directory)\n"
        )
        sys.exit(1)

CASES = [c.name for c in cases(config)]
MAIN_CASE = case_name(config["figures"]["main_case"]["St"], config["figures"]["main_case"]["Sh"])
FIGURE_FORMATS = ["pdf", "png"]


wildcard_constraints:
    case="|".join(map(re.escape, CASES)),


#: rule -> (its benchmark file's pattern, the wildcards of the jobs this config runs, whether
#: it runs the rule): filled by bench() in the rules' benchmark directives, read back by
#: benchmark_files() for the report's cost table
BENCHMARK_JOBS = {}


def bench(rule, job=None, jobs=None, when=True):
    """Benchmark file of a rule's jobs: benchmarks/out/<rule>.tsv, or benchmarks/out/<rule>/<job>.tsv
    for one with wildcards (job: its pattern, e.g. "{case}/M{value}"; the report groups the
    files by rule from this layout).

    It also records which jobs this config runs, for the report: `jobs`, the wildcards of each
    (required with `job`), and `when`, whether the config runs it at all (a bool, or a
    function of no argument for a switch set in a later file, called at DAG time).
    """
    if (job is None) != (jobs is None):
        raise ValueError(f"bench({rule!r}): give both the job pattern and the jobs, or neither")
    pattern = f"benchmarks/out/{rule}.tsv" if job is None else f"benchmarks/out/{rule}/{job}.tsv"
    BENCHMARK_JOBS[rule] = (pattern, [{}] if jobs is None else list(jobs), when)
    return pattern


def benchmark_files():
    """The benchmark file of every job this config runs, in the order of the rules, from
    bench(); every rule of the workflow with a benchmark must have named it with bench()."""
    return list(benchmark_logs())


def benchmark_logs():
    """{benchmark file: the job's log file (None if the rule has none)} of every job this
    config runs, in the order of the rules (the report reads each job's compile time from
    its log)."""
    files = {}
    for each in workflow.rules:  # (`rule` is a keyword in a Snakefile)
        if each.benchmark is None:
            continue
        named = strip_wildcard_constraints(str(each.benchmark))
        if each.name not in BENCHMARK_JOBS or named != BENCHMARK_JOBS[each.name][0]:
            raise ValueError(
                f"the benchmark file of {each.name}: name it with "
                f"bench({each.name!r}, ...) (common.smk), for the report"
            )
        pattern, jobs, when = BENCHMARK_JOBS[each.name]
        log_pattern = strip_wildcard_constraints(str(each.log[0])) if each.log else None
        if when() if callable(when) else when:
            for wildcards in jobs:
                files[pattern.format(**wildcards)] = (
                    None if log_pattern is None else log_pattern.format(**wildcards)
                )
    return files


def section(*keys):
    """The config sections that a rule's jobs depend on, passed as params (a change re-runs
    them)."""
    return {k: config[k] for k in keys}


def rebound_law_input(wildcards=None):
    """The fitted law when the PT stages take it from the impact shots, else nothing:
    with rebound.source = paper, no DEM runs for them."""
    return {"law": "results/rebound/law.nc"} if config["rebound"]["source"] == "fitted" else {}


def rebound_fit_section():
    """The rebound section without `source`, for the rules that fit the law: the fit does
    not depend on which law the PT stages take, so switching rebound.source leaves it be."""
    return {"rebound": {k: v for k, v in config["rebound"].items() if k != "source"}}


# the functions of dc.smk
def _dc_grid():
    grid = {}
    for entry in config["cases"]:
        name = case_name(entry["St"], entry["Sh"])
        hold_ups = entry.get("dc", {}).get("hold_ups", [])
        grid[name] = {number_name(m): float(m) for m in sorted(map(float, hold_ups))}
    return grid


def dc_runs(case):
    return [f"results/dc/{case}/M{value}.nc" for value in DC_GRID.get(case, {})]


def _dc_run_config(wc):
    entry = next(e for e in config["cases"] if case_name(e["St"], e["Sh"]) == wc.case)
    # (the run's own identity only: its seed derives from the case and M, config.run_seed,
    # so inserting a hold-up changes no other run's params)
    return {
        "case": {k: entry[k] for k in ("St", "Sh")},
        "hold_up": DC_GRID[wc.case][wc.value],
        "dc": dc_settings(config, entry),
        **section("contact", "bed"),
    }


def fluid_torque_runs(arm):
    """The study's run files of one arm: none (the grid's own runs) or stokes."""
    folder = "results/dc" if arm == "none" else "results/studies/fluid_torque"
    return [f"{folder}/{FLUID_TORQUE_CASE}/M{v}.nc" for v in FLUID_TORQUE_VALUES]


def _fluid_torque_run_config(wc):
    if wc.value not in FLUID_TORQUE_VALUES:
        raise ValueError(
            f"M = {wc.value} is not a hold-up of the fluid-torque study "
            f"({', '.join(FLUID_TORQUE_VALUES)})"
        )
    grid = _dc_run_config(wc)  # the grid run's section (seed, settings), torque on
    return {**grid, "dc": {**grid["dc"], "fluid_torque": "stokes"}}


# the functions of pt.smk
def _stability_dc(wc):
    """The case's DC dataset, when the case has DC runs: the file then says where each
    run sits relative to the PT branches."""
    return {"dc": f"results/dc/{wc.case}.nc"} if wc.case in DC_CASES else {}


# the functions of figures.smk
#: the captions, one .rst per figure and one of the accuracy report: the same text in
#: Snakemake's report (snakemake --report) and in results/report/index.html (rule report)
CAPTIONS = Path(workflow.basedir) / "workflow" / "report"
#: figure -> (category, subcategory) of Snakemake's report: the stage that made it
FIGURE_GROUPS = {
    "fig02": ("rebound", "restitution on the bed"),
    "fig03": ("stability", "flux against hold-up"),
    "fig14": ("stability", "flux against hold-up"),
    **{f"fig{nn}": ("PT", "against the hold-up") for nn in ("04", "05", "06")},
    **{f"fig{nn}": ("PT", "profiles") for nn in ("07", "08")},
    **{f"fig{nn}": ("PT", "analytical model") for nn in ("12", "13")},
    **{f"fig{nn}": ("DC", "jump statistics of one run") for nn in ("09", "10", "11")},
    **{
        f"convergence_{name}": ("convergence", "work-precision")
        for name in ("impact_shots", "pt_numeric", "dc")
    },
    "study_fluid_torque": ("studies", "fluid torque"),
    "study_law_uncertainty": ("studies", "rebound-law uncertainty"),
}


def caption(name):
    """The caption file of a figure (or of the accuracy report, name accuracy_report)."""
    return str(CAPTIONS / f"{name}.rst")


def figure_files(*names):
    """The outputs of the figures `names`, each in every FIGURE_FORMATS, the PNG marked for
    Snakemake's report with its caption and its stage (FIGURE_GROUPS)."""
    return [
        marked_png(name) if ext == "png" else f"results/figures/{name}.{ext}"
        for name in names
        for ext in FIGURE_FORMATS
    ]


def marked_png(name):
    """The PNG of figure `name`, marked for Snakemake's report (figure_files)."""
    category, subcategory = FIGURE_GROUPS[name]
    # (a line must not start with report(: Snakemake's parser takes it for `report:`)
    return report(
        f"results/figures/{name}.png",
        caption=caption(name),
        category=category,
        subcategory=subcategory,
    )


def _with_law_uncertainty(wildcards):
    """Input function: the law-uncertainty study of a figure that draws its band (figures 3
    and 13), only when the study is on; off, the figure is drawn as without it."""
    return {"law_uncertainty": LAW_UNCERTAINTY_STUDY} if LAW_UNCERTAINTY_ON else {}


def _with_dc(**inputs):
    """Input function: the DC inputs of a figure, only when figures.with_dc is on."""

    def chosen(wildcards):
        return inputs if WITH_DC else {}

    return chosen


# the functions of report.smk
def _report_inputs(wildcards):
    inputs = {
        "law": "results/rebound/law.nc",
        "sensitivity": "results/rebound/sensitivity.nc",
        "robustness": "results/rebound/robustness.nc",
        "pt_convergence": "results/convergence/pt_numeric.nc",
        "pt_extremes": "results/convergence/pt_numeric_extremes.nc",
        "dc_extremes": "results/convergence/dc_extremes.nc",
        "critical_shields": "results/pt_analytic/critical_shields.nc",
        "numeric": expand("results/pt_numeric/{case}.nc", case=CASES),
        "analytic": f"results/pt_analytic/{MAIN_CASE}.nc",
        "dc": expand("results/dc/{case}.nc", case=DC_CASES),
        "dc_convergence": expand("results/convergence/dc/{knob}.nc", knob=DC_KNOBS),
        "shot_convergence": "results/convergence/impact_shots.nc",
        "figures": expand(
            "results/figures/convergence_{name}.png", name=["impact_shots", "pt_numeric", "dc"]
        ),
        "paper_figures": expand("results/figures/fig{nn}.png", nn=PAPER_FIGURES),
    }
    if WITH_DC:
        inputs["pdf_run"] = PDF_RUN
        inputs["spin_shots"] = "results/rebound/spin_shots.nc"
    if config["verification"]["lammps"]:
        inputs["lammps"] = "results/verification/lammps.nc"
    if FLUID_TORQUE_ON:  # the study and its figure, only when switched on
        inputs["fluid_torque"] = FLUID_TORQUE_STUDY
        inputs["figures"] = inputs["figures"] + ["results/figures/study_fluid_torque.png"]
    if LAW_UNCERTAINTY_ON:
        inputs["law_uncertainty"] = LAW_UNCERTAINTY_STUDY
        inputs["figures"] = inputs["figures"] + ["results/figures/study_law_uncertainty.png"]
    # the captions of the figures it shows (figures.smk): a caption's change rebuilds it
    inputs["captions"] = [
        caption(Path(f).stem) for f in inputs["figures"] + inputs["paper_figures"]
    ]
    return inputs
