"""The Snakemake workflow: config errors stop it before any job, a target schedules only
the rules it needs, and the reduced config runs end to end."""
import copy
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from saltpipe.config import number_name
from saltpipe.dc.threshold import round_midpoint

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))
ANALYTIC_RULES = {"pt_analytic", "critical_shields", "pt_trajectory"}
NUMERIC_RULES = {"pt_numeric", "stability"}
PT_FIGURES = {"fig_pt_main", "fig_pt_profiles", "fig14", "pt_convergence", "fig_pt_convergence", "pt_extremes"}
FITTED_LAW_RULES = {"impact_shots": 1, "rebound_law": 1}
#: the law-uncertainty study off (config/ci.yaml has it on; it needs the fitted law)
LAW_STUDY_OFF = "studies={law_uncertainty: {samples: 0}}"
PAPER_LAW = ("--config", "rebound={source: paper}", LAW_STUDY_OFF)
NO_DC = ("--config", "rebound={source: paper}", "figures={with_dc: false}", LAW_STUDY_OFF)
DC_RULES = {"dc_run", "dc_case", "fig_dc_pdf"}
REPORT_RULES = {"report", "dc_extremes", "dc_convergence", "fig_dc_convergence"}
SHOT_CONVERGENCE_RULES = {"shot_convergence", "fig_shot_convergence"}
#: the jobs of the switch studies (studies.fluid_torque, random_bed, collisions)
SWITCH_RULES = {"study_run", "switch_study", "fig_study_fluid_torque", "fig_study_random_bed",
                "fig_study_collisions"}
THRESHOLD_RULES = {"threshold_run", "threshold_step", "threshold_study", "fig_study_threshold"}
LAW_STUDY_RULES = {"law_uncertainty", "fig_study_law_uncertainty"}
#: the figures that draw the law-uncertainty study's band when it is on (fig_pt_main: 3-6)
LAW_BAND_FIGURES = ("03", "04", "05", "06", "13")


def snakemake(workdir, *args, config=None):
    cmd = [SNAKEMAKE, *args, "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
           "--cores", "1"]
    if config is not None:  # last: --configfile takes every argument after it
        path = Path(workdir) / "config.yaml"
        path.write_text(yaml.safe_dump(config) if isinstance(config, dict) else config)
        cmd += ["--configfile", str(path)]
    env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    return subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)


#: the rules whose jobs load numba kernels that compile_kernels compiles first, by kernel set
KERNEL_RULES = {"dc": {"dc_run", "study_run", "threshold_run", "dc_check_run", "dc_convergence",
                       "dc_extremes"},
                "shots": {"impact_shots", "shot_sensitivity", "shot_robustness",
                          "shot_convergence", "spin_shots", "lammps_verification"}}


def _without_kernels(jobs):
    """jobs without its compile_kernels jobs, after checking that there is one for each
    kernel set the other jobs use, and none else (the other tests count the rest)."""
    needed = sum(1 for rules in KERNEL_RULES.values() if rules & set(jobs))
    # (and the kernel of collisions between particles, for a config whose DC runs collide:
    # the tests of the collisions study count it)
    extra = (0, 1) if KERNEL_RULES["dc"] & set(jobs) else (0,)
    assert jobs.get("compile_kernels", 0) - needed in extra, jobs
    return {rule: n for rule, n in jobs.items() if rule != "compile_kernels"}


def scheduled(workdir, *targets, config=None, kernels=False):
    """Rule -> job count of a forced dry run of targets (independent of existing files),
    the compile_kernels jobs checked and left out (_without_kernels; kept with kernels).

    Planned in this process (saltpipe.workflow.scheduled_jobs: the DAG that `snakemake -n
    --forceall` builds, a tenth of its time without a new interpreter each), or with targets
    that hold command-line options (--config ...) by the command line;
    test_scheduled_jobs_are_the_dry_runs_jobs checks it against the command line's."""
    from contextlib import chdir

    from saltpipe.workflow import DEFAULT_CONFIGFILE, scheduled_jobs

    Path(workdir).mkdir(parents=True, exist_ok=True)
    if any(t.startswith("-") for t in targets):     # command-line options: the command line
        run = snakemake(workdir, "-n", "--forceall", *targets, config=config)
        assert run.returncode == 0, run.stderr + run.stdout
        jobs = job_stats(run.stdout + run.stderr)
        return jobs if kernels else _without_kernels(jobs)
    path = DEFAULT_CONFIGFILE
    if config is not None:
        path = Path(workdir) / "config.yaml"
        path.write_text(yaml.safe_dump(config) if isinstance(config, dict) else config)
    with chdir(workdir):
        found = scheduled_jobs(targets, configfile=path)
    jobs = {}
    for job in found:
        jobs[job.rule] = jobs.get(job.rule, 0) + 1
    return jobs if kernels else _without_kernels(jobs)


def test_scheduled_jobs_are_the_dry_runs_jobs(tmp_path):
    """scheduled() (in this process) against the job table of `snakemake -n --forceall` for
    the default target and for one file, under the CI config."""
    (tmp_path / "cli").mkdir()
    for targets in ((), ("results/figures/fig09.pdf",)):
        run = snakemake(tmp_path / "cli", "-n", "--forceall", *targets, config=CI)
        assert run.returncode == 0, run.stderr + run.stdout
        assert scheduled(tmp_path / "api", *targets, config=CI, kernels=True) == job_stats(
            run.stdout + run.stderr)


def job_stats(text):
    """Rule -> job count of the job stats table in the output of a dry run."""
    table = text[text.index("Job stats:"):].splitlines()
    jobs = {}
    for line in table[3:]:
        parts = line.split()
        if not parts or parts[0] == "total":
            break
        jobs[parts[0]] = int(parts[1])
    return jobs


#: the rules that draw several figures in one job (figures.smk)
GROUPED_FIGURES = {"fig_pt_main": ["03", "04", "05", "06"], "fig_pt_profiles": ["07", "08"],
                   "fig_dc_pdf": ["09", "10", "11"]}


def figure_needs(workdir, *args, config=None):
    """Figure number -> rule -> job count of the jobs each figure target in args needs (itself
    included), from one forced DAG of all of them: a job's inputs do not depend on what else
    is asked for, so one DAG answers for every figure (instead of one dry run each)."""
    run = snakemake(workdir, "--forceall", "--dag", "dot", *args, config=config)
    assert run.returncode == 0, run.stderr + run.stdout
    labels = dict(re.findall(r'^\s*(\d+)\[label = "([^"]*)"', run.stdout, re.M))
    parents = {}
    for parent, child in re.findall(r"^\s*(\d+) -> (\d+)", run.stdout, re.M):
        parents.setdefault(child, set()).add(parent)
    figures = {}
    for node, label in labels.items():
        lines = label.split("\\n")
        number = re.fullmatch(r"fig(\d\d)", lines[0])
        numbers = [number.group(1)] if number else GROUPED_FIGURES.get(lines[0], [])
        if not numbers:
            continue
        needed, todo = set(), [node]
        while todo:
            job = todo.pop()
            if job not in needed:
                needed.add(job)
                todo.extend(parents.get(job, ()))
        jobs = {}
        for job in needed:
            rule = labels[job].split("\\n")[0]
            jobs[rule] = jobs.get(rule, 0) + 1
        for nn in numbers:
            figures[nn] = _without_kernels(jobs)
    return figures


def _dc_grid(ci_config, case=0):
    return len(yaml.safe_load(ci_config)["cases"][case].get("dc", {}).get("hold_ups", []))


CI = (ROOT / "config" / "ci.yaml").read_text()
MAIN_DC = {"dc_run": _dc_grid(CI, 0), "dc_case": 1}   # the main case St100_Sh0.05
FIG14_CASES = len(yaml.safe_load(CI)["figures"]["fig14_cases"])
#: figure -> (the jobs it needs whatever figures.with_dc says, the jobs it adds when
#: with_dc is on), on config/ci.yaml with rebound.source = paper
FIGURE_JOBS = {
    # the law always; with DC, one run's impacts and the shots arriving with its spin
    "02": ({**FITTED_LAW_RULES, "fig02": 1}, {"dc_run": 1, "spin_shots": 1}),
    **{nn: ({"pt_analytic": 1, "pt_numeric": 1, "fig_pt_main": 1}, MAIN_DC)
       for nn in ("03", "04", "05", "06")},
    **{nn: ({"pt_numeric": 1, "fig_pt_profiles": 1}, MAIN_DC) for nn in ("07", "08")},  # profiles
    **{nn: ({"pt_numeric": 1, "dc_run": 1, "fig_dc_pdf": 1}, {}) for nn in ("09", "10", "11")},
    "12": ({"pt_trajectory": 1, "fig12": 1}, {}),
    "13": ({"critical_shields": 1, "fig13": 1}, {}),
    "14": ({"pt_analytic": FIG14_CASES, "pt_numeric": FIG14_CASES, "fig14": 1},
           {"dc_run": _dc_grid(CI, 0) + _dc_grid(CI, 1), "dc_case": 2}),
}
FIGURE_TARGETS = [f"results/figures/fig{nn}.pdf" for nn in FIGURE_JOBS]


@pytest.fixture(scope="module")
def figure_jobs(tmp_path_factory):
    """Way of running -> figure_needs() of every figure on config/ci.yaml."""
    ways = {"paper": PAPER_LAW, "no_dc": NO_DC, "fitted": ()}
    return {way: figure_needs(tmp_path_factory.mktemp(way), *FIGURE_TARGETS, *args, config=CI)
            for way, args in ways.items()}


def test_the_dag_of_all_figures_agrees_with_a_dry_run_of_one(tmp_path, figure_jobs):
    assert set(figure_jobs["paper"]) == set(FIGURE_JOBS)
    for nn in ("07", "14"):
        assert figure_jobs["paper"][nn] == scheduled(
            tmp_path, f"results/figures/fig{nn}.png", *PAPER_LAW, config=CI)


@pytest.mark.parametrize("nn", FIGURE_JOBS)
def test_a_figure_schedules_exactly_the_rules_it_draws_from(figure_jobs, nn):
    always, with_dc = FIGURE_JOBS[nn]
    assert figure_jobs["paper"][nn] == {**always, **with_dc}


@pytest.mark.parametrize("nn", FIGURE_JOBS)
def test_without_dc_a_figure_runs_no_dc_unless_it_is_a_dc_figure(figure_jobs, nn):
    assert figure_jobs["no_dc"][nn] == FIGURE_JOBS[nn][0]


@pytest.mark.parametrize("nn", FIGURE_JOBS)
def test_with_the_fitted_law_a_figure_needs_the_impact_shots_too(figure_jobs, nn):
    """(config/ci.yaml has the law-uncertainty study on: figures 3-6 and 13 need it too)"""
    always, with_dc = FIGURE_JOBS[nn]
    band = {"law_uncertainty": 1} if nn in LAW_BAND_FIGURES else {}
    assert figure_jobs["fitted"][nn] == {**always, **with_dc, **FITTED_LAW_RULES, **band}


def test_shot_convergence_figure_needs_only_its_own_shots(tmp_path):
    """The work-precision study runs its own shots: no campaign, no fit, no PT, no DC."""
    assert scheduled(tmp_path, "results/figures/convergence_impact_shots.pdf",
                     config=CI) == dict.fromkeys(SHOT_CONVERGENCE_RULES, 1)


def test_figures_12_and_13_never_need_the_numerical_pt_or_dc(figure_jobs):
    """(With the law-uncertainty study on, figure 13 needs its job, which solves the main
    case's PT family for each sample itself, but still no pt_numeric job.)"""
    for way in figure_jobs.values():
        for nn in ("12", "13"):
            assert not set(way[nn]) & (NUMERIC_RULES | DC_RULES | {"dc_case"}), way[nn]


def test_one_case_needs_only_its_family(tmp_path):
    assert scheduled(tmp_path, "results/pt_analytic/St60_Sh0.05.nc", *PAPER_LAW,
                     config=CI) == {"pt_analytic": 1}


def test_default_run_uses_config_yaml_and_builds_every_case(tmp_path):
    jobs = scheduled(tmp_path)
    n_cases = len(yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["cases"])
    assert jobs["pt_analytic"] == n_cases and jobs["fig12"] == jobs["fig13"] == 1
    assert jobs["pt_numeric"] == jobs["stability"] == n_cases and jobs["fig_pt_main"] == jobs["fig_pt_profiles"] == 1
    assert set(jobs) == ANALYTIC_RULES | NUMERIC_RULES | PT_FIGURES | set(FITTED_LAW_RULES) | {
        "shot_sensitivity", "shot_robustness", "spin_shots", "fig02", "fig12", "fig13",
        "all"} | DC_RULES | \
        SHOT_CONVERGENCE_RULES | REPORT_RULES | {"study_run", "switch_study", "fig_study_fluid_torque"}
    grids = [len(c["dc"]["hold_ups"]) for c in yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["cases"]]
    assert jobs["dc_run"] == sum(grids) and jobs["dc_case"] == n_cases and jobs["fig_dc_pdf"] == 1
    # the fluid-torque study (the main case's whole grid), not random_bed nor collisions
    assert jobs["study_run"] == grids[0] and jobs["switch_study"] == 1
    knobs = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["dc_convergence"]["knobs"]
    assert jobs["dc_convergence"] == len(knobs) and jobs["report"] == 1


def test_the_studies_config_builds_every_study_beside_the_reproduction(tmp_path):
    """config/studies.yaml: the reproduction's jobs and every study's (issue 17)."""
    text = (ROOT / "config" / "studies.yaml").read_text()
    jobs = scheduled(tmp_path, config=text, kernels=True)
    assert {"study_run", "switch_study", "threshold_run", "threshold_step", "law_uncertainty",
            "fig_study_fluid_torque", "fig_study_random_bed", "fig_study_collisions",
            "fig_study_threshold", "fig_study_law_uncertainty"} <= set(jobs)
    grid = len(yaml.safe_load(text)["cases"][0]["dc"]["hold_ups"])
    assert jobs["study_run"] == 2 * grid + 2      # fluid torque and collisions: the grid; random bed: 2
    assert jobs["switch_study"] == 3 and jobs["compile_kernels"] == 3   # (dc, shots, collisions)


def test_the_report_alone_needs_every_study_but_no_figure_it_does_not_show(tmp_path):
    jobs = scheduled(tmp_path, "results/report/index.html", config=CI)
    assert jobs["report"] == 1 and jobs["dc_extremes"] == 1 and jobs["fig_dc_convergence"] == 1
    assert jobs["dc_convergence"] == len(yaml.safe_load(CI)["dc_convergence"]["knobs"])
    assert "all" not in jobs


def test_configfile_is_not_merged_over_the_default_config(tmp_path):
    config = {"cases": [{"St": 100, "Sh": 0.05}]}
    assert scheduled(tmp_path, config=config)["pt_analytic"] == 1


#: a Snakefile that prints the config saltpipe.workflow.workflow_config makes of a run's
#: --configfile and --config (beside it: the repository's config/config.yaml and its
#: workflow profile, profiles/default, which names config.yaml as the default --configfile)
CONFIG_PROBE = """
import json
from saltpipe.workflow import workflow_config
print("PROBE", json.dumps(workflow_config(config)))
"""


def probe_config(tmp_path, *args, returncode=0):
    for part in ("config/config.yaml", "profiles/default/config.yaml"):
        (tmp_path / part).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / part, tmp_path / part)
    (tmp_path / "Snakefile").write_text(CONFIG_PROBE)
    run = subprocess.run([SNAKEMAKE, "-n", "-s", str(tmp_path / "Snakefile"), "--directory",
                          str(tmp_path), *args], capture_output=True, text=True, timeout=120,
                         cwd=tmp_path.parent)
    assert run.returncode == returncode, run.stderr
    if returncode:
        return run.stdout + run.stderr
    return json.loads(run.stdout.split("PROBE ", 1)[1].splitlines()[0])


def test_a_configfile_replaces_config_yaml_and_config_values_merge_key_by_key(tmp_path):
    """The config of a run, by Snakemake's public rules alone: the workflow profile's
    `configfile` (config/config.yaml) is the default --configfile, which one given on the
    command line replaces; --config values merge over the file in use, key by key."""
    from saltpipe.config import validate

    default = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    assert probe_config(tmp_path) == validate(copy.deepcopy(default))

    # config.yaml's studies.fluid_torque (true, not the default) is kept beside the new key
    merged = probe_config(tmp_path, "--config", "studies={fluid_torque: {hold_ups: [0.0016]}}")
    expected = copy.deepcopy(default)
    expected["studies"]["fluid_torque"]["hold_ups"] = [0.0016]
    assert default["studies"]["fluid_torque"]["run"] is True
    assert merged == validate(expected)

    own = {"cases": [{"St": 100, "Sh": 0.05}]}
    (tmp_path / "own.yaml").write_text(yaml.safe_dump(own))
    replaced = probe_config(tmp_path, "--configfile", str(tmp_path / "own.yaml"))
    assert replaced == validate(copy.deepcopy(own))
    assert replaced["studies"]["fluid_torque"]["run"] is False     # the schema's default

    both = probe_config(tmp_path, "--configfile", str(tmp_path / "own.yaml"),
                        "--config", "figures={dpi: 72}")
    assert both["figures"]["dpi"] == 72 and both["cases"] == replaced["cases"]
    assert both["studies"] == replaced["studies"]


def test_a_run_without_the_workflow_profile_and_no_configfile_is_told_what_to_give(tmp_path):
    message = probe_config(tmp_path, "--workflow-profile", "none", returncode=1)
    assert "no config given" in message and "--configfile" in message


def test_the_workflow_profile_names_the_default_config():
    profile = yaml.safe_load((ROOT / "profiles" / "default" / "config.yaml").read_text())
    assert set(profile) == {"configfile"}
    path = (ROOT / "profiles" / "default" / profile["configfile"]).resolve()
    assert path == (ROOT / "config" / "config.yaml").resolve()


@pytest.mark.parametrize("config, expected", [
    ({"cases": [{"St": -1, "Sh": 0.05}]}, "cases[0].St = -1: must be > 0"),
    ({"cases": [{"St": 100, "Sh": 0.05}], "contact": {"k_n": "stiff"}}, "contact.k_n = 'stiff'"),
    ("cases:\n  - {St: 100, Sh: 0.05, extra: 1}\n", "cases[0].extra: unknown key"),
])
def test_a_bad_config_stops_the_run_with_one_message(tmp_path, config, expected):
    run = snakemake(tmp_path, "-n", config=config)
    assert run.returncode != 0
    assert expected in run.stderr
    assert "Traceback" not in run.stderr + run.stdout
    assert not (tmp_path / "results").exists()


EXAMPLE = ROOT / "config" / "examples" / "new-grid.yaml"


def test_the_new_grid_example_schedules_the_new_case(tmp_path):
    example = yaml.safe_load(EXAMPLE.read_text())
    new_case = example["cases"][0]
    name = f"St{new_case['St']:g}_Sh{new_case['Sh']:g}"
    run = snakemake(tmp_path, "-n", config=EXAMPLE.read_text())
    assert run.returncode == 0, run.stderr + run.stdout
    for path in [f"results/pt_analytic/{name}.nc", f"results/pt_numeric/{name}.nc",
                 f"results/stability/{name}.nc", f"results/dc/{name}.nc",
                 *[f"results/dc/{name}/M{m:g}.nc" for m in new_case["dc"]["hold_ups"]]]:
        assert f"output: {path}" in run.stdout, path
    jobs = job_stats(run.stdout + run.stderr)
    assert jobs["dc_run"] == len(new_case["dc"]["hold_ups"]) and jobs["dc_case"] == 1
    assert jobs["pt_analytic"] == jobs["pt_numeric"] == len(example["cases"])


@pytest.mark.parametrize("mistake, expected", [
    (("St: 200 ", "St: -200 "), "cases[0].St = -200: must be > 0"),
    (("  hold_ups:", "  hold_up:"), "cases[0].dc.hold_up: unknown key"),
    (("hold_ups: [1.0e-3, 4.0e-3, 1.2e-2]", "hold_ups: {from: 1.2e-2, to: 1.0e-3, count: 3}"),
     "cases[0].dc.hold_ups: from = 0.012 must be below to = 0.001"),
])
def test_a_copy_of_the_example_with_a_mistake_stops_naming_the_key(tmp_path, mistake, expected):
    text = EXAMPLE.read_text()
    assert text.count(mistake[0]) == 1
    run = snakemake(tmp_path, "-n", config=text.replace(*mistake))
    assert run.returncode != 0
    assert expected in run.stderr, run.stderr
    assert "Traceback" not in run.stderr + run.stdout


def test_a_config_override_on_the_command_line_is_validated(tmp_path):
    run = snakemake(tmp_path, "-n", "--config", "rebound={source: fit}")
    assert run.returncode != 0 and "rebound.source = 'fit'" in run.stderr


def test_reduced_run_builds_the_target_and_nothing_else(tmp_path):
    config = {"cases": [{"St": 100, "Sh": 0.05}, {"St": 20, "Sh": 0.1}], "rebound": {"source": "paper"},
              "critical_shields": {"count": 4, "curves_St": [20, 100], "curves_samples": 20},
              "figures": {"dpi": 60}}
    run = snakemake(tmp_path, "results/figures/fig13.png", "results/pt_analytic/St20_Sh0.1.nc",
                    config=config)
    assert run.returncode == 0, run.stderr
    made = sorted(str(p.relative_to(tmp_path / "results")) for p in (tmp_path / "results").rglob("*")
                  if p.is_file())
    assert made == ["figures/fig13.pdf", "figures/fig13.png", "pt_analytic/St20_Sh0.1.nc",
                    "pt_analytic/critical_shields.nc"]
    # the case below threshold warns once and records an empty family
    assert len(re.findall(r"not above the transport threshold", run.stderr)) == 1
    from saltpipe import io
    empty = io.open_dataset(tmp_path / "results/pt_analytic/St20_Sh0.1.nc")
    assert empty.attrs["status"] == 1 and empty.sizes["rebound_vy"] == 0


def test_switching_the_rebound_source_leaves_the_fit_and_the_shots_be(tmp_path):
    config = {"cases": [{"St": 100, "Sh": 0.05}], "rebound": {"bootstrap": 2},
              "impact_shots": {"angles": [10, 90], "shots_per_angle": 2},
              "impact_shots_sensitivity": {"speeds": [5, 20], "angles": [10, 90], "shots_per_angle": 2}}
    targets = ("results/rebound/law.nc", "results/rebound/sensitivity.nc")
    run = snakemake(tmp_path, *targets, config=config)
    assert run.returncode == 0, run.stderr
    again = snakemake(tmp_path, "-n", *targets, *PAPER_LAW, config=config)
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr
    changed = snakemake(tmp_path, "-n", *targets, "--config", "rebound={fit_to: e}",
                        config=config)   # a change the fit does see
    assert "rule rebound_law" in changed.stdout and "rule shot_sensitivity" in changed.stdout


RULE_HEADER = re.compile(r"^(?:(?:rule|checkpoint) (\w+)|use rule (\w+) as (\w+) with):\s*$", re.M)


def workflow_rules():
    """Rule -> (the rule it is made from with `use rule ... as`, or None; the text of its
    body), parsed from the Snakefile and workflow/rules/*.smk (no Snakemake run)."""
    rules = {}
    for path in [ROOT / "Snakefile", *sorted((ROOT / "workflow" / "rules").glob("*.smk"))]:
        text = path.read_text()
        headers = list(RULE_HEADER.finditer(text))
        for header, following in zip(headers, headers[1:] + [None]):
            body = text[header.end():following.start() if following else len(text)]
            body = re.split(r"^\S", body, maxsplit=1, flags=re.M)[0]   # up to the next top-level line
            name = header.group(1) or header.group(3)
            rules[name] = (header.group(2), body)
    return rules


def rule_script(body):
    """The script a rule runs: its script directive's, or the script a shell directive runs
    as a program (dc_run: DC_RUN_COMMAND runs DC_RUN_SCRIPT, workflow/scripts/dc_run.py)."""
    found = re.search(r"^\s+script:\s*\n\s+\"([^\"]+)\"", body, re.M)
    if found:
        return found.group(1)
    if re.search(r"^\s+shell:\s*\n\s+DC_RUN_COMMAND\b", body, re.M):
        text = (ROOT / "workflow" / "rules" / "dc.smk").read_text()
        assert re.search(r'^DC_RUN_SCRIPT = .*"scripts" / "dc_run.py"', text, re.M)
        assert "{shlex.quote(DC_RUN_SCRIPT)}" in text
        return "../scripts/dc_run.py"
    return None


def test_every_rule_runs_the_script_and_the_stage_of_its_own_name():
    """rule X runs workflow/scripts/X.py, which calls saltpipe.stages.X (figure scripts call
    plotting functions instead); a rule made with `use rule X as Y` runs X's script."""
    rules = workflow_rules()
    from saltpipe import stages

    for rule, (base, body) in rules.items():
        if rule == "all":
            assert rule_script(body) is None
            continue
        if base is not None:
            assert base in rules and rule_script(body) is None, rule
            continue
        assert rule_script(body) == f"../scripts/{rule}.py", rule
        script = (ROOT / "workflow" / "scripts" / f"{rule}.py").read_text()
        called = set(re.findall(r"\bstages\.(\w+)\(", script)) - {"configure_logging"}
        if rule.startswith("fig"):
            assert not called, rule
        else:
            assert called == {rule} and callable(getattr(stages, rule)), (rule, called)
    scripts = {p.stem for p in (ROOT / "workflow" / "scripts").glob("*.py")}
    assert scripts == {r for r, (base, body) in rules.items() if base is None and r != "all"}


def _localrules():
    """The rules of the Snakefile's localrules directive (run where snakemake runs)."""
    text = (ROOT / "Snakefile").read_text()
    block = re.search(r"^localrules:\n((?:    \w+,?\n)+)", text, re.M)
    return set(re.findall(r"\w+", block.group(1))) if block else set()


def test_the_slurm_profile_sizes_every_rule_and_groups_only_real_rules():
    """Every rule that goes through the scheduler has its resources; the local rules (cheap
    gatherers) have none, and none of them is grouped."""
    rules = set(workflow_rules())
    local = _localrules()
    assert local and local <= rules and "dc_run" not in local and "report" in local
    profile = yaml.safe_load((ROOT / "profiles" / "slurm" / "config.yaml").read_text())
    assert set(profile["set-resources"]) == rules - {"all"} - local   # all runs no job
    for rule, resources in profile["set-resources"].items():
        assert resources["cpus_per_task"] == 1 and resources["mem_mb"] > 0, rule
        assert 0 < resources["runtime"] <= 24 * 60, rule   # minutes
    assert set(profile["groups"]) <= rules - local
    assert set(profile["group-components"]) == set(profile["groups"].values())


LAMMPS_ON = ("--config", "verification={lammps: true}")


def test_the_lammps_cross_check_runs_only_when_switched_on(tmp_path):
    """verification.lammps (off by default): off, nothing schedules the cross-check; on,
    the default target and the report ask for it, and it needs no other job."""
    assert "lammps_verification" not in scheduled(tmp_path, config=CI)
    on = scheduled(tmp_path, *LAMMPS_ON, config=CI)
    assert on["lammps_verification"] == 1
    assert scheduled(tmp_path, "results/report/index.html", *LAMMPS_ON,
                     config=CI)["lammps_verification"] == 1
    assert scheduled(tmp_path, "results/verification/lammps.nc",
                     config=CI) == {"lammps_verification": 1}


#: every study of the schema off, for --config (config/ci.yaml runs each at a tiny size)
ALL_STUDIES_OFF = ("studies={fluid_torque: {run: false}, random_bed: {run: false}, "
                   "collisions: {run: false}, threshold: {run: false}, "
                   "law_uncertainty: {samples: 0}}")


@pytest.mark.parametrize("target", [(), ("results/report/index.html",)])
def test_each_study_is_scheduled_only_when_switched_on(tmp_path, target):
    """Every study off schedules none of the studies' jobs, neither for `all` nor for the
    report; config/ci.yaml's (every study on, at a tiny size) schedules exactly each
    study's own: one run per hold-up of each switch study, its dataset and its figure (the
    collision kernel for the collisions study); the threshold study's first step (a
    checkpoint) with the first midpoint's seeds (the later steps are known once it has run),
    its dataset and figure; the law study's one job (whatever K) and its figure; and no grid
    run or PT job beyond the grid's own."""
    off = scheduled(tmp_path, *target, "--config", ALL_STUDIES_OFF, config=CI, kernels=True)
    on = scheduled(tmp_path, *target, config=CI, kernels=True)
    studies = yaml.safe_load(CI)["studies"]
    assert not set(off) & (SWITCH_RULES | THRESHOLD_RULES | LAW_STUDY_RULES)
    switch = ("fluid_torque", "random_bed", "collisions")
    assert all(studies[name]["run"] for name in switch) and studies["threshold"]["run"]
    assert on["study_run"] == sum(len(studies[name]["hold_ups"]) for name in switch)
    assert on["switch_study"] == len(switch)
    assert all(on[f"fig_study_{name}"] == 1 for name in (*switch, "threshold", "law_uncertainty"))
    assert on["threshold_run"] == studies["threshold"]["seeds"] and on["threshold_step"] == 1
    assert on["threshold_study"] == on["law_uncertainty"] == 1
    assert on["compile_kernels"] - off["compile_kernels"] == 1       # (the collision kernel)
    new = SWITCH_RULES | THRESHOLD_RULES | LAW_STUDY_RULES | {"compile_kernels"}
    assert {k: v for k, v in on.items() if k not in new} == \
        {k: v for k, v in off.items() if k not in new}             # the grid and PT as before


@pytest.mark.parametrize("name", ["fluid_torque", "random_bed", "collisions"])
def test_a_switch_study_alone_needs_its_runs_the_grids_and_the_pt(tmp_path, name):
    jobs = scheduled(tmp_path, f"results/studies/{name}/St100_Sh0.05.nc", *PAPER_LAW, config=CI,
                     kernels=True)
    n = len(yaml.safe_load(CI)["studies"][name]["hold_ups"])
    kernels = 1 + (name == "collisions")
    assert jobs == {"study_run": n, "dc_run": n, "pt_numeric": 1, "switch_study": 1,
                    "compile_kernels": kernels}


def test_a_collision_free_run_with_the_sparse_solve_waits_for_its_own_kernel(tmp_path):
    """dc.fluid_solve = sparse without collisions has a kernel of its own (dc_sparse),
    compiled first only for a config that uses it."""
    target = "results/dc/St100_Sh0.05/M0.012.nc"
    full = scheduled(tmp_path, target, *PAPER_LAW, config=CI, kernels=True)
    assert full == {"dc_run": 1, "compile_kernels": 1}
    run = snakemake(tmp_path, "-n", "--forceall", target, *PAPER_LAW, "dc={fluid_solve: sparse}",
                    config=CI)
    assert run.returncode == 0, run.stderr + run.stdout
    assert job_stats(run.stdout + run.stderr) == {"dc_run": 1, "compile_kernels": 2}
    assert "results/numba/dc_sparse.txt" in run.stdout


THRESHOLD = "results/studies/threshold/St100_Sh0.05.nc"


def test_the_default_config_keeps_the_threshold_study_off_and_its_first_runs_are_named(tmp_path):
    """config.yaml: off. Asked for alone, the study needs the first step's runs at the
    bracket's rounded midpoint (replicates 0 .. seeds-1), the case's grid and its PT."""
    assert yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["studies"]["threshold"]["run"] is False
    run = snakemake(tmp_path, "-n", "--forceall", THRESHOLD, *PAPER_LAW, config=CI)
    assert run.returncode == 0, run.stderr + run.stdout
    study = yaml.safe_load(CI)["studies"]["threshold"]
    first = number_name(round_midpoint(*study["bracket"]))
    names = set(re.findall(r"results/studies/threshold/St100_Sh0\.05/M([0-9.e+-]+)_r(\d+)\.nc",
                           run.stdout))
    assert names == {(first, str(r)) for r in range(study["seeds"])}
    jobs = _without_kernels(job_stats(run.stdout + run.stderr))
    grid = len(yaml.safe_load(CI)["cases"][0]["dc"]["hold_ups"])
    assert jobs == {"threshold_run": study["seeds"], "threshold_step": 1, "threshold_study": 1,
                    "dc_run": grid, "dc_case": 1, "pt_numeric": 1}


def test_figures_3_and_13_ask_for_the_law_uncertainty_study_only_when_it_is_on(tmp_path):
    targets = ("results/figures/fig03.png", "results/figures/fig13.png")
    off = scheduled(tmp_path, *targets, "--config", LAW_STUDY_OFF, config=CI)
    on = scheduled(tmp_path, *targets, config=CI)
    assert "law_uncertainty" not in off and on == {**off, "law_uncertainty": 1}
    # the study alone: the fit it samples, and no PT job (it solves its families itself)
    assert scheduled(tmp_path, "results/studies/law_uncertainty/St100_Sh0.05.nc",
                     config=CI) == {**FITTED_LAW_RULES, "law_uncertainty": 1}


# Scripts run by hand: saltpipe.workflow.mock_snakemake builds the job's `snakemake` object.
ONE_CASE = {"cases": [{"St": 100, "Sh": 0.05}], "rebound": {"source": "paper"}}


def test_a_script_runs_by_hand_and_writes_its_output(tmp_path):
    """python workflow/scripts/pt_analytic.py, in a directory of one's own, builds the job's
    output and log there, with the config given, as the rule would."""
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(ONE_CASE))
    run = subprocess.run([sys.executable, str(ROOT / "workflow" / "scripts" / "pt_analytic.py"),
                          "--configfile", "config.yaml", "case=St100_Sh0.05"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300,
                         env={**os.environ, "NUMBA_NUM_THREADS": "1"})
    assert run.returncode == 0, run.stderr
    from saltpipe import io
    family = io.open_dataset(tmp_path / "results" / "pt_analytic" / "St100_Sh0.05.nc")
    assert family.attrs["status"] == 0 and family.sizes["rebound_vy"] > 0
    assert family.attrs["rebound_source"] == "paper"
    assert (tmp_path / "logs" / "pt_analytic" / "St100_Sh0.05.log").exists()


def test_a_script_takes_snakemakes_object_and_logs_to_its_job_log(tmp_path):
    """snakemake_object: the object Snakemake put in the script's globals, when it is there
    (no workflow read: the rule need not exist), with saltpipe's log going to the job's log
    file (in a process of its own: configure_logging takes over the process's logging)."""
    code = ("import logging\n"
            "from types import SimpleNamespace\n"
            "from saltpipe.workflow import snakemake_object\n"
            "snakemake = SimpleNamespace(log=['job.log'])\n"
            "assert snakemake_object('no_such_rule', globals()) is snakemake\n"
            "logging.getLogger('saltpipe.test').info('to the job log')\n")
    run = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "to the job log" in (tmp_path / "job.log").read_text()


def test_a_figure_rule_saves_each_figure_to_its_own_files(tmp_path):
    """save_figures: the outputs split by figure (figure after figure, each in its formats),
    each figure drawn in turn; a count that does not match the outputs is an error."""
    import matplotlib.pyplot as plt

    from saltpipe.workflow import figure_outputs, save_figures

    outputs = [str(tmp_path / f"{name}.{ext}") for name in ("fig07", "fig08")
               for ext in ("pdf", "png")]
    assert figure_outputs(outputs) == {"fig07": outputs[:2], "fig08": outputs[2:]}
    drawn = []

    def draw(name):
        drawn.append(name)
        fig = plt.figure(figsize=(1, 1))
        fig.suptitle(name)
        return fig

    save_figures((draw(n) for n in ("a", "b")), outputs, 50)
    assert drawn == ["a", "b"] and all(Path(p).stat().st_size > 0 for p in outputs)
    save_figures(draw("one"), outputs[:2], 50)          # one Figure: all the outputs its own
    with pytest.raises(ValueError, match=r"1 figures drawn; the rule writes 2 \(fig07, fig08\)"):
        save_figures([draw("c")], outputs, 50)
    with pytest.raises(ValueError, match=r"more figures drawn than the rule writes \(fig07\)"):
        save_figures([draw("d"), draw("e")], outputs[:2], 50)
    plt.close("all")


def test_inserting_or_adding_a_hold_up_changes_no_other_jobs_params(tmp_path, monkeypatch):
    """Snakemake re-runs a job whose params changed: with a hold-up inserted below the grid
    and another added above it, every existing DC run and the case's PT jobs keep their
    params (a run's seed comes from its own identity, config.run_seed; the PT rules do not
    take the DC grid), so only the new runs and what collects them are scheduled."""
    from saltpipe.workflow import mock_snakemake

    monkeypatch.chdir(tmp_path)
    base = yaml.safe_load(CI)
    grid = [float(m) for m in base["cases"][0]["dc"]["hold_ups"]]   # (YAML reads 1.6e-3 as a string)
    edited = copy.deepcopy(base)
    edited["cases"][0]["dc"]["hold_ups"] = [min(grid) / 2, *grid, max(grid) * 1.5]
    for name, cfg in (("base", base), ("edited", edited)):
        (tmp_path / f"{name}.yaml").write_text(yaml.safe_dump(cfg))
    case = "St100_Sh0.05"
    jobs = [("dc_run", {"case": case, "value": format(float(m), "g")}) for m in grid]
    jobs += [("pt_numeric", {"case": case}), ("pt_analytic", {"case": case})]
    for rule, wildcards in jobs:
        before = mock_snakemake(rule, configfile="base.yaml", **wildcards).params.config
        after = mock_snakemake(rule, configfile="edited.yaml", **wildcards).params.config
        assert before == after, (rule, wildcards)


def test_mock_snakemake_gives_the_job_snakemake_would(tmp_path, monkeypatch):
    from saltpipe.workflow import mock_snakemake

    monkeypatch.chdir(tmp_path)
    ci = ROOT / "config" / "ci.yaml"
    run = mock_snakemake("dc_run", configfile=ci, case="St100_Sh0.05", value="0.012")
    assert run.rule == "dc_run" and run.output == ["results/dc/St100_Sh0.05/M0.012.nc"]
    assert run.log == ["logs/dc/St100_Sh0.05/M0.012.log"] and (tmp_path / "logs" / "dc").is_dir()
    assert run.params.config["hold_up"] == 0.012 and run.params.config["dc"]["fluid_torque"] == "none"
    assert run.config["cases"][0]["St"] == 100 and run.threads == 1
    torque = mock_snakemake("study_run", configfile=ci, study="fluid_torque", case="St100_Sh0.05",
                            value="0.012")
    assert torque.params.config["dc"]["fluid_torque"] == "stokes"
    assert torque.params.config["hold_up"] == run.params.config["hold_up"]   # same seed
    assert torque.params.config["dc"]["seed"] == run.params.config["dc"]["seed"]
    only = mock_snakemake("pt_analytic", configfile=ci, case="St60_Sh0.05")   # the fitted law
    assert only.wildcards.case == "St60_Sh0.05" and "law" in only.input.keys()
    with pytest.raises(ValueError, match="3 jobs .*case=St20_Sh0.1"):
        mock_snakemake("pt_analytic", configfile=ci)     # which case?
    with pytest.raises(ValueError, match="no wildcard knob"):
        mock_snakemake("pt_analytic", configfile=ci, knob="seeds")


@pytest.mark.parametrize("switches", [
    {},
    {"figures": {"with_dc": False}, "studies": {"fluid_torque": {"run": False}},
     "verification": {"lammps": True}},
    {"dc_check": {"run": True}},    # (variants with "_" in their names: steps_per_contact)
])
def test_the_report_reads_the_benchmark_file_of_every_job_of_the_workflow(tmp_path, monkeypatch,
                                                                          switches):
    """The report's benchmark list (bench() in common.smk) is exactly the benchmark files of
    the jobs that `all` schedules, whichever switches are on."""
    from snakemake.utils import update_config

    from saltpipe.workflow import mock_snakemake, scheduled_jobs

    monkeypatch.chdir(tmp_path)
    config = yaml.safe_load(CI)
    update_config(config, switches)
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(config))
    report = mock_snakemake("report", configfile="config.yaml")
    jobs = scheduled_jobs(configfile="config.yaml")
    assert len(report.params.benchmarks) == len(set(report.params.benchmarks))
    assert set(report.params.benchmarks) == {j.benchmark for j in jobs if j.benchmark}
    assert {j.rule for j in jobs if j.benchmark is None} == {"all", "report"}


def test_a_read_only_results_folder_stops_the_workflow_with_a_message(tmp_path):
    """results/ on a read-only mount (a bind mount here: root may write anywhere else): the
    workflow stops before any job and says which folder, instead of an OSError traceback."""
    results = tmp_path / "results"
    results.mkdir()
    mounted = subprocess.run(["mount", "--bind", str(results), str(results)], capture_output=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot bind-mount here: {mounted.stderr.decode().strip()}")
    try:
        subprocess.run(["mount", "-o", "remount,bind,ro", str(results)], check=True)
        run = snakemake(tmp_path, "-n", config=CI)
        assert run.returncode == 1, run.stdout + run.stderr
        assert f"saltpipe: {results} is not writable" in run.stderr, run.stderr
        assert "Traceback" not in run.stderr
    finally:
        subprocess.run(["umount", str(results)], check=False)


def test_a_failing_job_leaves_its_traceback_in_its_log_and_one_line_on_the_console(tmp_path):
    """stages.configure_logging, as every script calls it: an uncaught exception goes to
    the job's log with its traceback, and to stderr as one line naming the log."""
    log = tmp_path / "job.log"
    code = ("from saltpipe import stages\n"
            f"stages.configure_logging({str(log)!r})\n"
            "stages.log.info('started')\n"
            "raise ValueError('the value that broke it')\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert run.returncode == 1
    text = log.read_text()
    assert "started" in text and "Traceback" in text and "ValueError: the value that broke it" in text
    assert "Traceback" not in run.stderr
    assert f"ValueError: the value that broke it (traceback in {log})" in run.stderr


def test_a_rule_that_fails_leaves_its_traceback_in_its_log(tmp_path):
    """A real rule through Snakemake: the trajectory of figure 12 for a w that no
    trajectory has fails, and its log (not only the console) holds the error."""
    config = yaml.safe_load(CI)
    config["rebound"]["source"] = "paper"
    config["studies"]["law_uncertainty"]["samples"] = 0    # (it needs the fitted law)
    config["trajectory"]["rebound_vy"] = 1e-9
    run = snakemake(tmp_path, "results/pt_analytic/trajectory.nc", config=config)
    assert run.returncode != 0
    text = (tmp_path / "logs" / "pt_analytic" / "trajectory.log").read_text()
    assert "Traceback" in text and "Error" in text, text


def test_long_jobs_log_their_progress_with_the_time_left(monkeypatch, caplog):
    """stages.progress_log, which pt_convergence and pt_extremes report through: done of
    total and the time left from the mean time per item so far (a clock of 1 s per item)."""
    from saltpipe.stages import common

    clock = iter([0.0, 1.0, 2.0, 3.0, 4.0])
    monkeypatch.setattr(common.time, "perf_counter", lambda: next(clock))
    progress = common.progress_log("study", every=0.0)
    with caplog.at_level("INFO", logger="saltpipe"):
        for done in (1, 2, 3, 4):
            progress(done, 4)
    assert "study: 2/4 done, 2 s so far, ~2 s left" in caplog.text
    assert "study: 4/4 done, 4 s so far, ~0 s left" in caplog.text


def test_every_figure_and_the_report_are_in_snakemakes_report_with_their_caption():
    """Every PNG a rule writes to results/figures/ and the accuracy report are marked with
    report() (snakemake --report), in a category of the stage that made them, with a caption
    file of workflow/report/ named after them; every caption file is some output's (besides
    workflow.rst, the report's description of the workflow, the Snakefile's `report:`)."""
    from snakemake.io import get_flag_value, is_flagged

    from saltpipe.workflow import _workflow

    stages = {"rebound", "PT", "stability", "DC", "convergence", "studies", "sweep",
              "accuracy report"}
    marked = {}
    with _workflow(ROOT / "config" / "ci.yaml") as workflow_api:
        for rule in workflow_api._workflow.rules:
            for path in rule.output:
                if rule.name == "all" or not (str(path).startswith("results/figures/") and
                                              str(path).endswith(".png")
                                              or str(path) == "results/report/index.html"):
                    assert not is_flagged(path, "report"), (rule.name, path)
                    continue
                assert is_flagged(path, "report"), (rule.name, path)
                flag = get_flag_value(path, "report")
                caption = Path(flag.caption.get_path_or_uri(secret_free=True))
                assert caption.parent == ROOT / "workflow" / "report" and caption.is_file()
                assert flag.category in stages, (rule.name, flag.category)
                marked[Path(str(path)).stem] = caption.stem
    assert marked.pop("index") == "accuracy_report"
    assert all(name == caption for name, caption in marked.items())
    figure_rules = {p.stem for p in (ROOT / "workflow" / "scripts").glob("fig*.py")}
    assert len(marked) >= len(figure_rules)
    captions = {p.stem for p in (ROOT / "workflow" / "report").glob("*.rst")}
    assert set(marked) | {"accuracy_report", "workflow"} == captions
    assert 'report: "workflow/report/workflow.rst"' in (ROOT / "Snakefile").read_text()


def test_dc_bed_variant_changes_the_dc_runs_params_and_not_the_impact_shots(tmp_path, monkeypatch):
    """dc.bed_variant is a DC-only override: a random bed under the DC runs re-runs them
    (their params change) but not the impact shots or the law fitted to them."""
    from saltpipe.workflow import mock_snakemake

    monkeypatch.chdir(tmp_path)
    base = yaml.safe_load(CI)
    random_bed = copy.deepcopy(base)
    random_bed.setdefault("dc", {})["bed_variant"] = "random"
    random_bed["studies"]["random_bed"]["run"] = False     # (it needs the grid on a regular bed)
    for name, cfg in (("base", base), ("random", random_bed)):
        (tmp_path / f"{name}.yaml").write_text(yaml.safe_dump(cfg))
    run = {"case": "St100_Sh0.05", "value": "0.012"}
    study = {**run, "study": "fluid_torque"}
    for rule, wildcards, changes in (("dc_run", run, True), ("study_run", study, True),
                                     ("dc_extremes", {}, True), ("impact_shots", {}, False),
                                     ("rebound_law", {}, False)):
        before = mock_snakemake(rule, configfile="base.yaml", **wildcards).params.config
        after = mock_snakemake(rule, configfile="random.yaml", **wildcards).params.config
        assert (before != after) == changes, rule


def test_a_dc_runs_command_line_carries_its_section_as_snakemake_formats_it():
    """dc_run's shell command: Snakemake formats {params.config:q} with str and shell
    quoting; the job's script reads back the very section, non-finite numbers and quotes
    included, and the params trigger (the repr) sees the plain dict, so nothing reruns."""
    import importlib.util
    import shlex

    from snakemake.utils import QuotedFormatter

    from saltpipe.workflow import CommandLineJSON

    section = {"case": {"St": 100.0, "Sh": 0.05}, "hold_up": 0.012,
               "dc": {"max_time": float("inf"), "note": "it's \"quoted\" $HOME `x`"}}
    wrapped = CommandLineJSON(section)
    assert repr(wrapped) == repr(section) and wrapped == section
    pt = CommandLineJSON({"numeric_path": "results/pt_numeric/a b.nc", "main_numeric_path": None})
    command = QuotedFormatter().format(
        "prog --section {config:q} --pt {pt:q} --output {out:q} --checkpoint {cp:q} --log {log:q}",
        config=wrapped, pt=pt, out="results/dc/x/M0.012.nc", cp="c.npz", log="l.log")
    spec = importlib.util.spec_from_file_location("dc_run_script", ROOT / "workflow" / "scripts" / "dc_run.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    kwargs, log = script.job_arguments(shlex.split(command)[1:])
    assert kwargs == {"section": section, "output": "results/dc/x/M0.012.nc", "checkpoint": "c.npz",
                      "numeric_path": "results/pt_numeric/a b.nc", "main_numeric_path": None}
    assert log == "l.log"


def test_adding_a_hold_up_changes_the_params_of_its_reporting_jobs_only(tmp_path, monkeypatch):
    """Every job of the default build, before and after one hold-up is added to the main
    case: the new run is the one new job, and the only params that change are the report's
    (its list of benchmark files). In particular pt_convergence, which once took the main
    case's whole entry and re-ran, keeps its params (config.pt_case_entry)."""
    from saltpipe.workflow import _jobs, _workflow

    monkeypatch.chdir(tmp_path)
    base = yaml.safe_load(CI)
    grid = [float(m) for m in base["cases"][0]["dc"]["hold_ups"]]
    edited = copy.deepcopy(base)
    edited["cases"][0]["dc"]["hold_ups"] = [*grid, max(grid) * 1.5]
    params = {}
    for name, cfg in (("base", base), ("edited", edited)):
        (tmp_path / f"{name}.yaml").write_text(yaml.safe_dump(cfg))
        with _workflow(f"{name}.yaml") as api:
            params[name] = {(j.rule.name, tuple(sorted(dict(j.wildcards).items()))): repr(j.params)
                            for j in _jobs(api, ())}
    before, after = params["base"], params["edited"]
    new = sorted(set(after) - set(before))
    assert new == [("dc_run", (("case", "St100_Sh0.05"), ("value", format(max(grid) * 1.5, "g"))))]
    assert not set(before) - set(after)
    assert {rule for rule, _ in (k for k in before if before[k] != after[k])} == {"report"}
