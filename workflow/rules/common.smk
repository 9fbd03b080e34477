# Configuration, naming and the functions of every rules file, collected here as snakemake
# --lint asks (it flags a file with both a `def` and the word "rule" before a colon on one
# line, a comment's too: hence no rules here, and the wording of some docstrings).
#
# What the rules ask for is worked out by saltpipe.targets, plain functions of the config
# (tested in tests/test_targets.py), with the path table: which rule writes which file
# (targets.OUTPUTS, read by the rules' output directives). The functions here are their
# thin Snakemake side: they take a job's `wildcards`, read a checkpoint's file, mark a
# figure for Snakemake's report.
#
# No `configfile:` directive: Snakemake would merge a --configfile over it, and every
# config under config/ is complete on its own. The workflow profile (profiles/default) names
# config/config.yaml, the paper's reproduction, as the default --configfile, which one given
# on the command line replaces; --config values are merged over either (Snakemake's own
# rules, no internals: saltpipe.workflow.workflow_config validates the result).

import json
import os
import re
import shlex
import sys
from pathlib import Path

from snakemake.io import strip_wildcard_constraints

from saltpipe import targets
from saltpipe.config import (
    SWITCH_STUDIES,
    ConfigError,
    case_name,
    cases,
    dc_settings,
    number_name,
    pt_case_entry,
    switch_study,
)
from saltpipe.grids import DC_CHECK_VARIANTS
from saltpipe.targets import FIGURE_RULES, OUTPUTS
from saltpipe.workflow import CommandLineJSON, workflow_config

#: the repository's folder (this file is workflow/rules/common.smk in it): the captions and
#: the scripts are found from it, also when saltpipe is a module of another workflow, whose
#: workflow.basedir is that workflow's folder
WORKFLOW_ROOT = Path(str(workflow.current_basedir)).parents[1]

#: the interpreter Snakemake runs on, for the jobs that run a script as a program (dc_run)
PYTHON = sys.executable

try:
    _validated = workflow_config(config)
except ConfigError as _err:
    sys.stderr.write(f"saltpipe: {_err}\n")
    sys.exit(1)
config.clear()
config.update(_validated)

# the jobs record the commit of this workflow's tree in their outputs (io.netcdf.git_commit),
# wherever saltpipe is installed: its site-packages copy is in no git tree. Set, not read,
# hence no envvars: directive; a job, here or on a cluster node, inherits it.
os.environ.update(SALTPIPE_WORKFLOW_DIR=str(WORKFLOW_ROOT))  # io.netcdf.WORKFLOW_DIR_VARIABLE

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
MAIN_CASE = targets.main_case(config)
FIGURE_FORMATS = list(targets.FIGURE_FORMATS)

# the switch studies (studies.fluid_torque, random_bed, collisions; dc.smk): name -> its runs
SWITCH = {name: switch_study(config, name) for name in SWITCH_STUDIES}
SWITCH_ON = [name for name, runs in SWITCH.items() if runs.on]
#: whether some DC job of this config searches for collisions between particles
#: (dc.collisions = binary or count in the dc section, a case's or the collisions study):
#: only then is that kernel compiled; and whether one is collision-free with the sparse
#: fluid solve (dc.fluid_solve = sparse), which has a kernel of its own too
COLLISIONS_USED = (
    SWITCH["collisions"].on
    or config["dc"]["collisions"] != "none"
    or any(dc_settings(config, e)["collisions"] != "none" for e in config["cases"])
)


def _sparse_free(dc):
    """A collision-free DC loop with the sparse fluid solve (a kernel of its own)."""
    return dc["collisions"] == "none" and dc.get("fluid_solve", "full") == "sparse"


SPARSE_USED = _sparse_free(config["dc"]) or any(
    _sparse_free(dc_settings(config, e)) for e in config["cases"]
)


wildcard_constraints:
    case="|".join(map(re.escape, CASES)),


#: rule -> (its benchmark file's pattern, the wildcards of the jobs this config runs, whether
#: it runs the rule): filled by bench() in the rules' benchmark directives, read back by
#: benchmark_files() for the report's cost table
BENCHMARK_JOBS = {}


def bench(rule, job=None, jobs=None, when=True):
    """Benchmark file of a rule's jobs (targets.benchmark_entry: its pattern, the jobs this
    config runs and whether it runs the rule), recorded for the report."""
    BENCHMARK_JOBS[rule] = targets.benchmark_entry(rule, job, jobs, when)
    return BENCHMARK_JOBS[rule][0]


def benchmark_files():
    """The benchmark file of every job this config runs, in the order of the rules, from
    bench(); every rule of the workflow with a benchmark must have named it with bench()."""
    return list(benchmark_logs())


def benchmark_logs():
    """{benchmark file: the job's log file (None if the rule has none)} of every job this
    config runs, in the order of the rules (targets.benchmark_logs)."""
    rules = [
        (
            each.name,  # (`rule` is a keyword in a Snakefile)
            None if each.benchmark is None else strip_wildcard_constraints(str(each.benchmark)),
            strip_wildcard_constraints(str(each.log[0])) if each.log else None,
        )
        for each in workflow.rules
    ]
    return targets.benchmark_logs(rules, BENCHMARK_JOBS)


def section(*keys):
    """The config sections that a rule's jobs depend on, passed as params (a change re-runs
    them)."""
    return targets.section(config, *keys)


def dc_kernels(dc):
    """The kernels a DC job with the resolved dc settings `dc` waits for (kernels.smk): the
    DC loop's; with collisions between particles (dc.collisions = binary or count) that
    loop's too; collision-free with dc.fluid_solve = sparse, that loop's."""
    if dc["collisions"] != "none":
        return [DC_KERNELS, COLLISION_KERNELS]
    return [DC_KERNELS, SPARSE_KERNELS] if _sparse_free(dc) else [DC_KERNELS]


def _dc_run_inputs(wc):
    return _run_inputs(_dc_run_config(wc))


def _study_run_inputs(wc):
    return _run_inputs(_switch_run_config(wc))


def _threshold_run_inputs(wc):
    return _run_inputs(_threshold_run_config(wc))


def _run_inputs(run_config):
    """A DC run's inputs: the kernels it waits for, and the PT files it reads."""
    return {"kernels": dc_kernels(run_config["dc"]), **targets.pt_inputs(config, run_config)}


def rebound_law_input(wildcards=None):
    """The fitted law when the PT stages take it from the impact shots, else nothing."""
    return targets.rebound_law_input(config)


def rebound_fit_section():
    """The rebound section without `source`, for the rules that fit the law."""
    return targets.rebound_fit_section(config)


# the functions of dc.smk
def case_entry(case):
    """The cases entry of a case name."""
    return targets.case_entry(config, case)


def _fold_hold_ups(case):
    """The hold-ups of a fold_fractions grid that checkpoint dc_grid resolved (made first
    if it is not yet: Snakemake re-evaluates the DAG once it is)."""
    made = checkpoints.dc_grid.get(case=case).output[0]
    return json.loads(Path(made).read_text())["hold_ups"]


def case_grid(case):
    """{name: M} of a case's DC grid: the config's, or the one checkpoint dc_grid resolved."""
    return targets.case_grid(config, case, resolved=_fold_hold_ups)


def _dc_run_config(wc):
    return CommandLineJSON(targets.dc_run_config(config, wc.case, wc.value))


def dc_pt_paths(wildcards, input):
    """A DC run's PT files (pt_inputs), as its job's command line gets them."""
    return CommandLineJSON(
        {"numeric_path": input.get("numeric"), "main_numeric_path": input.get("main_numeric")}
    )


def _dc_check_config(wc):
    return CommandLineJSON(targets.dc_check_config(config, wc.case, wc.value, wc.variant))


def check_runs(case):
    """{variant: run file} of a case's convergence check (dc_check.run)."""
    return targets.check_runs(config, case, case_grid(case))


def _dc_case_inputs(wc):
    return targets.dc_case_inputs(config, wc.case, case_grid(wc.case))


def _switch_study_inputs(wc):
    return targets.switch_study_inputs(config, wc.study, wc.case)


def _switch_run_config(wc):
    return CommandLineJSON(targets.switch_run_config(config, wc.study, wc.case, wc.value))


def switch_study_outputs(study):
    """The study's dataset and figure, which `all` and the report ask for when it is on."""
    return targets.switch_study_outputs(config, study)


def _threshold_state(step):
    """The bisection's state after step k >= 1: the file of checkpoint threshold_step
    (made first if it is not yet: Snakemake re-evaluates the DAG once it is)."""
    made = checkpoints.threshold_step.get(case=THRESHOLD.case, step=str(step)).output[0]
    return json.loads(Path(made).read_text())


def _threshold_state_made(step):
    """The state after step k if its file is there now, else None."""
    made = Path(targets.threshold_step_file(config, step))
    return json.loads(made.read_text()) if made.exists() else None


def _threshold_step_inputs(wc):
    return targets.threshold_step_inputs(config, int(wc.step), _threshold_state)


def _threshold_study_inputs(wc):
    return targets.threshold_study_inputs(config, _threshold_state)


def _threshold_grid(wc):
    return targets.threshold_grid_input(config)


def _threshold_made():
    return targets.threshold_made(config, _threshold_state_made)


def _threshold_run_config(wc):
    return CommandLineJSON(targets.threshold_run_config(config, wc.value, wc.replicate))


def _known_grid(case):
    """A case's grid if it is known now (from the config, or its fold_fractions checkpoint
    has run), else None: the report's benchmark files."""
    if case in FOLD_GRIDS and not Path(targets.output("dc_grid", case=case)).exists():
        return None
    return case_grid(case)


def _dc_run_jobs():
    return targets.dc_run_jobs(config, _known_grid)


def _dc_check_jobs():
    return targets.dc_check_jobs(config, _known_grid)


# the functions of sweep.smk
def sweep_inputs(wildcards=None):
    """Every case's PT files and, with a DC grid, its DC dataset, by kind and case."""
    return targets.sweep_inputs(config)


# the functions of pt.smk
def _stability_dc(wc):
    return targets.stability_dc(config, wc.case)


# the functions of figures.smk
def caption(name):
    """The caption file of a figure (or of the accuracy report, name accuracy_report)."""
    return targets.caption(WORKFLOW_ROOT, name)


def figure_files(*names):
    """The outputs of the figures `names`, each in every FIGURE_FORMATS, the PNG marked for
    Snakemake's report with its caption and its stage (targets.FIGURE_GROUPS)."""
    return [marked_png(f) if f.endswith(".png") else f for f in targets.figure_paths(*names)]


def marked_png(path):
    """A figure's PNG, marked for Snakemake's report (figure_files)."""
    name = Path(path).stem
    category, subcategory = targets.FIGURE_GROUPS[name]
    # (a line must not start with report(: Snakemake's parser takes it for `report:`)
    return report(
        path,
        caption=caption(name),
        category=category,
        subcategory=subcategory,
    )


def pdf_run(wildcards=None):
    """The main case's DC run drawn by figures 9-11 (and figure 2's spin shots): the run of
    its grid nearest figures.pdf_hold_up in log M (a fold_fractions grid once resolved)."""
    return targets.pdf_run(config, case_grid(MAIN_CASE))


def _with_law_uncertainty(wildcards):
    """Input function: the law-uncertainty study of a figure that draws its band (figures 3
    and 13), only when the study is on; off, the figure is drawn as without it."""
    return targets.law_uncertainty_input(config)


def _with_dc(**inputs):
    """Input function: the DC inputs of a figure, only when figures.with_dc is on."""

    def chosen(wildcards):
        return inputs if WITH_DC else {}

    return chosen


# the functions of report.smk
def _report_inputs(wildcards):
    return targets.report_inputs(config, WORKFLOW_ROOT, pdf_run)
