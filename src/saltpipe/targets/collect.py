"""The inputs of the rules that collect others' outputs: the figures' optional inputs, the
sweep, the accuracy report and its benchmark files.

Functions of the validated config and, where a file is known only once a checkpoint has
run (the main case's DC run that figures 2 and 9-11 draw, when its grid is fold_fractions),
that file passed in; they return plain dicts, lists and paths.
"""
from __future__ import annotations

import math

from ..config import SWITCH_STUDIES, case_name, cases, law_uncertainty_samples
from .paths import FIGURE_FORMATS, FIGURE_RULES, OUTPUTS, caption, output
from .runs import dc_cases, main_case, switch_studies_on, switch_study_outputs
from .threshold import threshold_setup


def case_names(config: dict) -> list[str]:
    """The names of the config's cases, in its order."""
    return [c.name for c in cases(config)]


def with_dc(config: dict) -> bool:
    """Whether the figures draw the DC runs: figures.with_dc, and the main case has a grid."""
    return bool(config["figures"]["with_dc"]) and main_case(config) in dc_cases(config)


def dc_scene(config: dict) -> bool:
    """Whether the config's scene has DC runs: a case with a DC grid, a switch study or the
    threshold study on. Without, the DC work-precision study, the DC extremes and their
    figure are left out of `all` and the report (a PT-only config runs no DC)."""
    return (bool(dc_cases(config)) or bool(switch_studies_on(config, SWITCH_STUDIES))
            or threshold_setup(config).on)


def figure_numbers(rule: str) -> list[str]:
    """The paper's figure numbers ("03", ...) that a figure rule draws (FIGURE_RULES)."""
    return [name.removeprefix("fig") for name in FIGURE_RULES[rule]]


def paper_figures(config: dict) -> list[str]:
    """The numbers of the paper's figures this config draws (`all` and the report): 9-11
    only with DC (with_dc)."""
    return [*figure_numbers("fig02"), *figure_numbers("fig_pt_main"),
            *figure_numbers("fig_pt_profiles"),
            *(figure_numbers("fig_dc_pdf") if with_dc(config) else []),
            *figure_numbers("fig12"), *figure_numbers("fig13"), *figure_numbers("fig14")]


def fig14_cases(config: dict) -> list[str]:
    """The cases figure 14 draws (figures.fig14_cases)."""
    return [case_name(c["St"], c["Sh"]) for c in config["figures"]["fig14_cases"]]


def pdf_run(config: dict, grid: dict) -> str:
    """The main case's DC run drawn by figures 9-11 (and figure 2's spin shots): the run of
    its grid ({name: M}, runs.case_grid) nearest figures.pdf_hold_up in log M, the lower of
    two equally near."""
    target = math.log(float(config["figures"]["pdf_hold_up"]))
    name = min(grid, key=lambda v: (abs(math.log(grid[v]) - target), grid[v]))
    return output("dc_run", case=main_case(config), value=name)


def law_uncertainty_on(config: dict) -> bool:
    """Whether the law-uncertainty study is made (studies.law_uncertainty.samples > 0)."""
    return law_uncertainty_samples(config) > 0


def law_uncertainty_file(config: dict) -> str:
    """The law-uncertainty study's file (of the main case)."""
    return output("law_uncertainty", case=main_case(config))


def law_uncertainty_input(config: dict) -> dict:
    """The law-uncertainty study of a figure that draws its band (figures 3 and 13), only
    when the study is on; off, the figure is drawn as without it."""
    return {"law_uncertainty": law_uncertainty_file(config)} if law_uncertainty_on(config) else {}


def stability_dc(config: dict, case: str) -> dict:
    """A stability job's DC dataset, when the case has DC runs: the file then says where
    each run sits relative to the PT branches."""
    return {"dc": output("dc_case", case=case)} if case in dc_cases(config) else {}


# --- the sweep ---------------------------------------------------------------------------
def sweep_cases(config: dict) -> list[dict]:
    """The cases of the sweep file, in the config's order: St, Sh and the Sh_over_critical
    a case was generated from (None: given by its Sh, or an explicit case)."""
    return [
        {
            "St": e["St"],
            "Sh": e["Sh"],
            "Sh_over_critical": e.get("sweep_point", {}).get("Sh_over_critical"),
        }
        for e in config["cases"]
    ]


def sweep_inputs(config: dict) -> dict:
    """Every case's PT files and, with a DC grid, its DC dataset, by kind and case."""
    return {
        "analytic": [output("pt_analytic", case=c) for c in case_names(config)],
        "numeric": [output("pt_numeric", case=c) for c in case_names(config)],
        "dc": [output("dc_case", case=c) for c in dc_cases(config)],
    }


# --- the accuracy report -----------------------------------------------------------------
def _png(rule: str) -> list[str]:
    return [f for f in OUTPUTS[rule] if f.endswith(".png")]


def report_inputs(config: dict, basedir, pdf_run_file) -> dict:
    """The report's inputs: the datasets and figures it shows, each study's only when it is
    on, and the captions of its figures under the workflow's folder `basedir` (a caption's
    change rebuilds it). pdf_run_file(): the main case's run that figures 9-11 draw,
    asked for only with DC (with_dc)."""
    main = main_case(config)
    inputs = {
        "law": output("rebound_law"),
        "sensitivity": output("shot_sensitivity"),
        "robustness": output("shot_robustness"),
        "pt_convergence": output("pt_convergence"),
        "pt_extremes": output("pt_extremes"),
        "critical_shields": output("critical_shields"),
        "numeric": [output("pt_numeric", case=c) for c in case_names(config)],
        "analytic": output("pt_analytic", case=main),
        "dc": [output("dc_case", case=c) for c in dc_cases(config)],
        "shot_convergence": output("shot_convergence"),
        "figures": [*_png("fig_shot_convergence"), *_png("fig_pt_convergence")],
        "paper_figures": [f"results/figures/fig{nn}.png" for nn in paper_figures(config)],
    }
    if dc_scene(config):
        inputs["dc_extremes"] = output("dc_extremes")
        inputs["dc_convergence"] = [output("dc_convergence", knob=k)
                                    for k in config["dc_convergence"]["knobs"]]
        inputs["figures"] = inputs["figures"] + _png("fig_dc_convergence")
    if with_dc(config):
        inputs["pdf_run"] = pdf_run_file()
        inputs["spin_shots"] = output("spin_shots")
    if config["verification"]["lammps"]:
        inputs["lammps"] = output("lammps_verification")
    for study in switch_studies_on(config, SWITCH_STUDIES):   # each with its figure, when on
        dataset, *_ = switch_study_outputs(config, study)
        inputs[study] = dataset
        inputs["figures"] = inputs["figures"] + _png(f"fig_study_{study}")
    if threshold_setup(config).on:
        inputs["threshold"] = threshold_setup(config).study_file
        inputs["figures"] = inputs["figures"] + _png("fig_study_threshold")
    if law_uncertainty_on(config):
        inputs["law_uncertainty"] = law_uncertainty_file(config)
        inputs["figures"] = inputs["figures"] + _png("fig_study_law_uncertainty")
    if "sweep" in config:
        inputs["sweep"] = output("sweep")
        inputs["figures"] = inputs["figures"] + _png("fig_sweep")
    inputs["captions"] = [caption(basedir, f.removeprefix("results/figures/").removesuffix(".png"))
                          for f in inputs["figures"] + inputs["paper_figures"]]
    return inputs


# --- the benchmark files (the report's cost table) ---------------------------------------
def benchmark_entry(rule: str, job=None, jobs=None, when=True) -> tuple:
    """(the benchmark file's pattern, the jobs, when) of a rule, as bench() records it
    (workflow/rules/common.smk): benchmarks/out/<rule>.tsv, or benchmarks/out/<rule>/<job>.tsv
    for one with wildcards (job: its pattern, e.g. "{case}/M{value}"; the report groups the
    files by rule from this layout).

    jobs: the wildcards of each job this config runs (required with `job`), or a function
    of no argument giving them, for jobs known only once a checkpoint has run; when:
    whether the config runs the rule at all, a bool or a function of no argument."""
    if (job is None) != (jobs is None):
        raise ValueError(f"bench({rule!r}): give both the job pattern and the jobs, or neither")
    pattern = f"benchmarks/out/{rule}.tsv" if job is None else f"benchmarks/out/{rule}/{job}.tsv"
    if jobs is not None and not callable(jobs):
        jobs = list(jobs)
    return pattern, [{}] if jobs is None else jobs, when


def benchmark_logs(rules, recorded: dict) -> dict:
    """{benchmark file: the job's log file (None if the rule has none)} of every job this
    config runs, in the order of `rules`: (name, benchmark pattern or None, log pattern or
    None) of each rule of the workflow, wildcard constraints stripped; recorded: rule ->
    benchmark_entry(). Every rule with a benchmark must have been recorded, with that
    pattern (the report reads each job's compile time from its log). A rule of saltpipe used
    as a module of another workflow (`use rule * from saltpipe as saltpipe_*`) keeps its
    benchmark pattern under its new name, and is found by it.

    Raises ValueError naming a rule with a benchmark that bench() did not record."""
    files = {}
    for name, benchmark, log in rules:
        if benchmark is None:
            continue
        if name not in recorded:      # renamed as a module's rule: its own name by its pattern
            name = next((r for r, entry in recorded.items()
                         if entry[0] == benchmark and name.endswith(r)), name)
        if name not in recorded or benchmark != recorded[name][0]:
            raise ValueError(
                f"the benchmark file of {name}: name it with "
                f"bench({name!r}, ...) (common.smk), for the report"
            )
        pattern, jobs, when = recorded[name]
        if when() if callable(when) else when:
            for wildcards in jobs() if callable(jobs) else jobs:
                files[pattern.format(**wildcards)] = (
                    None if log is None else log.format(**wildcards)
                )
    return files



# --- the default target ------------------------------------------------------------------
def _formats_outer(names) -> list[str]:
    """results/figures/<name>.<format>, every figure's PDF first, then every PNG."""
    return [f"results/figures/{n}.{ext}" for ext in FIGURE_FORMATS for n in names]


def all_targets(config: dict) -> list[str]:
    """What the default build makes (rule all): every case's PT families and stability,
    each DC grid's dataset, the paper's figures, the rebound law and its checks, the
    convergence studies (the DC's and the DC extremes only in a DC scene: dc_scene), the
    report, and each study beyond the paper only when it is on."""
    names = case_names(config)
    threshold = threshold_setup(config)
    dc = dc_scene(config)
    return [
        *[output("pt_analytic", case=c) for c in names],
        *[output("pt_numeric", case=c) for c in names],
        *[output("stability", case=c) for c in names],
        output("pt_extremes"),
        *_formats_outer([*FIGURE_RULES["fig_pt_convergence"],
                         *(FIGURE_RULES["fig_dc_convergence"] if dc else [])]),
        *([output("dc_extremes")] if dc else []),
        OUTPUTS["report"][0],
        output("shot_convergence"),
        *OUTPUTS["fig_shot_convergence"],
        output("critical_shields"),
        output("rebound_law"),
        output("shot_sensitivity"),
        output("shot_robustness"),
        *([output("spin_shots")] if with_dc(config) else []),
        *[output("dc_case", case=c) for c in dc_cases(config)],
        *_formats_outer([f"fig{nn}" for nn in paper_figures(config)]),
        *([output("lammps_verification")] if config["verification"]["lammps"] else []),
        *[f for study in switch_studies_on(config, SWITCH_STUDIES)
          for f in switch_study_outputs(config, study)],
        *([threshold.study_file, *OUTPUTS["fig_study_threshold"]] if threshold.on else []),
        *([law_uncertainty_file(config), *OUTPUTS["fig_study_law_uncertainty"]]
          if law_uncertainty_on(config) else []),
        *([output("sweep"), *OUTPUTS["fig_sweep"]] if "sweep" in config else []),
    ]
