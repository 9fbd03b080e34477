# Configuration and naming shared by every rule file.
#
# No `configfile:` directive: Snakemake would merge a --configfile over it, and every
# config under config/ is complete on its own. Without --configfile the paper's
# reproduction, config/config.yaml, is used, with any --config values merged over it.

import re
import sys
from pathlib import Path

import yaml
from snakemake.utils import update_config

from saltpipe.config import ConfigError, case_name, cases, validate

if not workflow.overwrite_configfiles:
    _given = dict(config)
    with open(Path(workflow.basedir) / "config" / "config.yaml") as _fh:
        config.clear()
        config.update(yaml.safe_load(_fh))
    update_config(config, _given)

try:
    _validated = validate(config)
except ConfigError as _err:
    sys.stderr.write(f"saltpipe: {_err}\n")
    sys.exit(1)
config.clear()
config.update(_validated)

CASES = [c.name for c in cases(config)]
FIGURE_FORMATS = ["pdf", "png"]

wildcard_constraints:
    case="|".join(map(re.escape, CASES)),


def bench(rule, job=None):
    """Benchmark file of a job: benchmarks/out/<rule>.tsv, or benchmarks/out/<rule>/<job>.tsv
    for a rule with wildcards (the report groups the files by rule from this layout)."""
    return f"benchmarks/out/{rule}.tsv" if job is None else f"benchmarks/out/{rule}/{job}.tsv"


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
