# Configuration and naming shared by every rule file.
#
# No `configfile:` directive: Snakemake would merge a --configfile over it, and every
# config under config/ is complete on its own. Without --configfile the paper's
# reproduction, config/config.yaml, is used, with any --config values merged over it.

import os
import re
import sys
from pathlib import Path

from snakemake.io import strip_wildcard_constraints
from snakemake.utils import update_config

from saltpipe.config import ConfigError, case_name, cases, pt_case_entry, read_yaml, validate

try:
    if not workflow.overwrite_configfiles:
        _given = dict(config)
        _default = read_yaml(Path(workflow.basedir) / "config" / "config.yaml")
        config.clear()
        config.update(_default)
        update_config(config, _given)
    _validated = validate(config)
except ConfigError as _err:
    sys.stderr.write(f"saltpipe: {_err}\n")
    sys.exit(1)
config.clear()
config.update(_validated)

# the jobs record the commit of this workflow's tree in their outputs (io.netcdf.git_commit),
# wherever saltpipe is installed: its site-packages copy is in no git tree. Set, not read,
# hence no envvars: directive; a job, here or on a cluster node, inherits it.
os.environ.update(SALTPIPE_WORKFLOW_DIR=str(workflow.basedir))   # io.netcdf.WORKFLOW_DIR_VARIABLE

# every job writes under the working directory: say so at once if it cannot (a read-only
# results/ otherwise ends in an OSError traceback from Snakemake or a job)
for _folder in (Path.cwd(), Path.cwd() / "results"):
    if _folder.exists() and not os.access(_folder, os.W_OK | os.X_OK):
        sys.stderr.write(f"saltpipe: {_folder} is not writable: the outputs go there; make it "
                         "writable or run from another directory (snakemake --directory)\n")
        sys.exit(1)

CASES = [c.name for c in cases(config)]
FIGURE_FORMATS = ["pdf", "png"]

wildcard_constraints:
    case="|".join(map(re.escape, CASES)),


#: rule -> (its benchmark file's pattern, the wildcards of the jobs this config runs, whether
#: it runs the rule): filled by bench() in the rules' benchmark directives, read back by
#: benchmark_files() for the report's cost table
BENCHMARK_JOBS = {}


def bench(rule, job=None, jobs=None, when=True):
    """Benchmark file of a rule's jobs: benchmarks/out/<rule>.tsv, or benchmarks/out/<rule>/<job>.tsv
    for a rule with wildcards (job: its pattern, e.g. "{case}/M{value}"; the report groups the
    files by rule from this layout).

    It also records which jobs this config runs, for the report: `jobs`, the wildcards of each
    (required with `job`), and `when`, whether the config runs the rule at all: a bool, or a
    function of no argument (for a switch set in a later rule file), called at DAG time.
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
    for each in workflow.rules:     # (`rule` is a keyword in a Snakefile)
        if each.benchmark is None:
            continue
        named = strip_wildcard_constraints(str(each.benchmark))
        if each.name not in BENCHMARK_JOBS or named != BENCHMARK_JOBS[each.name][0]:
            raise ValueError(f"rule {each.name}: name its benchmark file with "
                             f"bench({each.name!r}, ...) (common.smk), for the report")
        pattern, jobs, when = BENCHMARK_JOBS[each.name]
        log_pattern = strip_wildcard_constraints(str(each.log[0])) if each.log else None
        if when() if callable(when) else when:
            for wildcards in jobs:
                files[pattern.format(**wildcards)] = (
                    None if log_pattern is None else log_pattern.format(**wildcards))
    return files


def section(*keys):
    """The config sections a rule depends on, passed as params: a change re-runs the rule."""
    return {k: config[k] for k in keys}


def rebound_law_input(wildcards=None):
    """The fitted law when the PT stages take it from the impact shots, else nothing:
    with rebound.source = paper, no DEM runs for them."""
    return {"law": "results/rebound/law.nc"} if config["rebound"]["source"] == "fitted" else {}


def rebound_fit_section():
    """The rebound section without `source`, for the rules that fit the law: the fit does
    not depend on which law the PT stages take, so switching rebound.source leaves it be."""
    return {"rebound": {k: v for k, v in config["rebound"].items() if k != "source"}}


# numba's kernels compiled once into its cache before the jobs that use them (which would
# otherwise each compile them side by side: 20 s for the DC kernel, 12 s for the shots')
rule compile_kernels:
    output:
        "results/numba/{kernels}.txt",
    wildcard_constraints:
        kernels="dc|shots",
    log:
        "logs/numba/{kernels}.log",
    benchmark:
        bench("compile_kernels", "{kernels}", jobs=[{"kernels": k} for k in ("dc", "shots")])
    script:
        "../scripts/compile_kernels.py"


#: the input that makes a job wait for its kernels (compile_kernels); ancient: its date
#: never makes the job out of date (rebuilding the record does not re-run the DC grid)
DC_KERNELS = ancient("results/numba/dc.txt")
SHOT_KERNELS = ancient("results/numba/shots.txt")
