"""The Snakemake workflow: config errors stop it before any job, a target schedules only
the rules it needs, and the reduced config runs end to end."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))
ANALYTIC_RULES = {"pt_analytic", "critical_shields", "pt_trajectory"}
NUMERIC_RULES = {"pt_numeric", "stability"}
PT_FIGURES = {"fig_pt_main", "fig14", "pt_convergence", "fig_pt_convergence", "pt_extremes"}
FITTED_LAW_RULES = {"impact_shots": 1, "rebound_law": 1}
PAPER_LAW = ("--config", "rebound={source: paper}")
NO_DC = ("--config", "rebound={source: paper}", "figures={with_dc: false}")
DC_RULES = {"dc_run", "dc_case", "fig_dc_pdf"}
REPORT_RULES = {"report", "dc_extremes", "dc_convergence", "fig_dc_convergence"}
SHOT_CONVERGENCE_RULES = {"shot_convergence", "fig_shot_convergence"}


def snakemake(workdir, *args, config=None):
    cmd = [SNAKEMAKE, *args, "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
           "--cores", "1"]
    if config is not None:  # last: --configfile takes every argument after it
        path = Path(workdir) / "config.yaml"
        path.write_text(yaml.safe_dump(config) if isinstance(config, dict) else config)
        cmd += ["--configfile", str(path)]
    env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    return subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)


def scheduled(workdir, *targets, config=None):
    """Rule -> job count of a forced dry run of targets (independent of existing files)."""
    run = snakemake(workdir, "-n", "--forceall", *targets, config=config)
    assert run.returncode == 0, run.stderr + run.stdout
    text = run.stdout + run.stderr
    table = text[text.index("Job stats:"):].splitlines()
    jobs = {}
    for line in table[3:]:
        parts = line.split()
        if not parts or parts[0] == "total":
            break
        jobs[parts[0]] = int(parts[1])
    return jobs


@pytest.fixture(scope="module")
def ci_config():
    return (ROOT / "config" / "ci.yaml").read_text()


def test_figure_13_needs_only_the_critical_shields_table(tmp_path, ci_config):
    assert scheduled(tmp_path, "results/figures/fig13.pdf", *PAPER_LAW, config=ci_config) == {
        "critical_shields": 1, "fig13": 1}


def test_figure_13_with_the_fitted_law_needs_the_impact_shots_too(tmp_path, ci_config):
    assert scheduled(tmp_path, "results/figures/fig13.pdf", config=ci_config) == {
        **FITTED_LAW_RULES, "critical_shields": 1, "fig13": 1}


def test_figure_12_needs_only_its_trajectory(tmp_path, ci_config):
    assert scheduled(tmp_path, "results/figures/fig12.png", *PAPER_LAW, config=ci_config) == {
        "pt_trajectory": 1, "fig12": 1}


def _dc_grid(ci_config, case=0):
    return len(yaml.safe_load(ci_config)["cases"][case].get("dc", {}).get("hold_ups", []))


def test_figure_2_needs_the_shots_the_fit_and_one_dc_run(tmp_path, ci_config):
    assert scheduled(tmp_path, "results/figures/fig02.pdf", config=ci_config) == {
        **FITTED_LAW_RULES, "fig02": 1, "dc_run": 1}


def test_figure_2_without_dc_needs_only_the_shots_and_the_fit(tmp_path, ci_config):
    assert scheduled(tmp_path, "results/figures/fig02.pdf", "--config", "figures={with_dc: false}",
                     config=ci_config) == {**FITTED_LAW_RULES, "fig02": 1}


def test_figure_7_needs_the_main_cases_pt_and_dc(tmp_path, ci_config):
    assert scheduled(tmp_path, "results/figures/fig07.pdf", *PAPER_LAW, config=ci_config) == {
        "pt_analytic": 1, "pt_numeric": 1, "fig_pt_main": 1, "dc_run": _dc_grid(ci_config),
        "dc_case": 1}


def test_figure_7_without_dc_needs_only_the_main_cases_pt(tmp_path, ci_config):
    assert scheduled(tmp_path, "results/figures/fig07.pdf", *NO_DC, config=ci_config) == {
        "pt_analytic": 1, "pt_numeric": 1, "fig_pt_main": 1}


def test_figure_9_needs_one_dc_run_and_the_numerical_pt(tmp_path, ci_config):
    assert scheduled(tmp_path, "results/figures/fig09.pdf", *PAPER_LAW, config=ci_config) == {
        "pt_numeric": 1, "dc_run": 1, "fig_dc_pdf": 1}


def test_figure_14_needs_the_pt_and_dc_of_its_cases(tmp_path, ci_config):
    n = len(yaml.safe_load(ci_config)["figures"]["fig14_cases"])
    runs = _dc_grid(ci_config, 0) + _dc_grid(ci_config, 1)
    assert scheduled(tmp_path, "results/figures/fig14.png", *PAPER_LAW, config=ci_config) == {
        "pt_analytic": n, "pt_numeric": n, "fig14": 1, "dc_run": runs, "dc_case": 2}
    assert scheduled(tmp_path, "results/figures/fig14.png", *NO_DC, config=ci_config) == {
        "pt_analytic": n, "pt_numeric": n, "fig14": 1}


def test_shot_convergence_figure_needs_only_its_own_shots(tmp_path, ci_config):
    """The work-precision study runs its own shots: no campaign, no fit, no PT, no DC."""
    assert scheduled(tmp_path, "results/figures/convergence_impact_shots.pdf",
                     config=ci_config) == dict.fromkeys(SHOT_CONVERGENCE_RULES, 1)


def test_one_case_needs_only_its_family(tmp_path, ci_config):
    assert scheduled(tmp_path, "results/pt_analytic/St60_Sh0.05.nc", *PAPER_LAW,
                     config=ci_config) == {"pt_analytic": 1}


def test_default_run_uses_config_yaml_and_builds_every_case(tmp_path):
    jobs = scheduled(tmp_path)
    n_cases = len(yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["cases"])
    assert jobs["pt_analytic"] == n_cases and jobs["fig12"] == jobs["fig13"] == 1
    assert jobs["pt_numeric"] == jobs["stability"] == n_cases and jobs["fig_pt_main"] == 6
    assert set(jobs) == ANALYTIC_RULES | NUMERIC_RULES | PT_FIGURES | set(FITTED_LAW_RULES) | {
        "shot_sensitivity", "shot_robustness", "fig02", "fig12", "fig13", "all"} | DC_RULES | \
        SHOT_CONVERGENCE_RULES | REPORT_RULES
    grids = [len(c["dc"]["hold_ups"]) for c in yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["cases"]]
    assert jobs["dc_run"] == sum(grids) and jobs["dc_case"] == n_cases and jobs["fig_dc_pdf"] == 3
    knobs = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["dc_convergence"]["knobs"]
    assert jobs["dc_convergence"] == len(knobs) and jobs["report"] == 1


def test_the_report_alone_needs_every_study_but_no_figure_it_does_not_show(tmp_path, ci_config):
    jobs = scheduled(tmp_path, "results/report/index.html", config=ci_config)
    assert jobs["report"] == 1 and jobs["dc_extremes"] == 1 and jobs["fig_dc_convergence"] == 1
    assert jobs["dc_convergence"] == len(yaml.safe_load(ci_config)["dc_convergence"]["knobs"])
    assert "all" not in jobs


def test_configfile_is_not_merged_over_the_default_config(tmp_path):
    config = {"cases": [{"St": 100, "Sh": 0.05}]}
    assert scheduled(tmp_path, config=config)["pt_analytic"] == 1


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
