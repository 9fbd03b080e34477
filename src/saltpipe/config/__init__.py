"""Configuration: YAML -> validated dict -> parameter dataclasses.

The schema (config/schema.yaml, shipped in the package as saltpipe/schema.yaml) gives
every key its type, range, default and units. :func:`validate` is used by the Snakefile
and by anyone calling saltpipe outside Snakemake, so both see the same rules and the same
messages: a bad config raises :class:`ConfigError` whose text names each offending key,
its value and what is allowed.

By job, all re-exported here: reading (a file read as Snakemake reads it, each of its
problems named with its line), sources (files and --config values merged as Snakemake
merges them), validation (the schema's checks and those across sections), settings (the
cases and each stage's parameter objects), studies (the study sections' settings and
checks) and runs (every DC run a config gives a hold-up for: its particles fit, at least
half of one, its memory under resources.max_memory_gb). It imports no solver and no io.
"""
from ..grids import case_name, number_name, run_name
from .settings import (Case, ConfigError, bed_options, case, cases, contact_law, dc_options,
                       dc_settings, main_case_entry, make_case, numeric_options,
                       options, paper_rebound_law, pt_case_entry, run_seed, shot_options)
from .runs import dc_run_groups, fit_problems, run_problems
from .studies import (SWITCH_STUDIES, SwitchRuns, SwitchStudy, dc_study_settings,
                      law_uncertainty_samples, switch_run_settings, switch_study,
                      threshold_study)
from .reading import read_config_file, read_yaml
from .validation import load_config, load_schema, section_defaults, validate

__all__ = ["ConfigError", "validate", "load_config", "section_defaults", "load_schema",
           "read_yaml", "read_config_file", "cases", "case", "Case", "case_name", "number_name",
           "run_name",
           "make_case", "paper_rebound_law", "contact_law", "options", "shot_options",
           "bed_options", "numeric_options", "dc_settings", "dc_options", "fit_problems",
           "pt_case_entry", "run_seed", "dc_study_settings", "main_case_entry",
           "SWITCH_STUDIES", "SwitchStudy", "SwitchRuns", "switch_study", "switch_run_settings",
           "threshold_study", "law_uncertainty_samples", "dc_run_groups", "run_problems"]
