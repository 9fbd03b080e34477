"""A sweep section and the forms of a case's DC hold-ups (saltpipe.grids, config.validate)
and their workflow: dry runs of each form, a fold_fractions grid resolved after its
pt_numeric (at CI sizes), a case below the threshold, and name collisions."""
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import saltpipe
from saltpipe.config import ConfigError, case_name, validate
from saltpipe.grids import (check_hold_up, expand_sweep, fold_grid, range_grid, significant)

from test_workflow import CI, scheduled, snakemake

ROOT = Path(__file__).resolve().parents[1]
#: the analytical Sh_c St^2 of the paper's law, the same at every St (tests/test_regression.py)
SH_C_ST2 = 149.1584363205514


def minimal(**extra):
    return {"figures": {"main_case": {"St": 100, "Sh": 0.05}, "fig14_cases": [{"St": 100, "Sh": 0.05}]},
            **extra}


def _validate(config):
    return validate(config, critical_shields=saltpipe.analytic_critical_shields)


def test_a_range_is_log_spaced_and_rounded_to_two_figures():
    grid = range_grid({"from": 2.0e-4, "to": 4.0e-2, "count": 8})
    expected = [float(f"{m:.2g}") for m in 2.0e-4 * (200.0 ** (np.arange(8) / 7))]
    assert grid == expected == [0.0002, 0.00043, 0.00091, 0.0019, 0.0041, 0.0088, 0.019, 0.04]


def test_the_forms_of_hold_ups_in_a_case():
    config = _validate({"cases": [
        {"St": 100, "Sh": 0.05, "dc": {"hold_ups": [1.23456e-3, 0.012]}},       # as written
        {"St": 60, "Sh": 0.05, "dc": {"hold_ups": {"from": 1e-3, "to": 1e-2, "count": 3}}},
        {"St": 200, "Sh": 0.04, "dc": {"hold_ups": {"fold_fractions": [0.1, 0.5]}}}],
        **minimal()})
    grids = [c["dc"]["hold_ups"] for c in config["cases"]]
    assert grids[0] == [1.23456e-3, 0.012]
    assert grids[1] == [0.001, 0.0032, 0.01]
    assert grids[2] == {"fold_fractions": [0.1, 0.5]}     # resolved after its PT


def test_a_fold_grid_is_fractions_of_the_fold_or_its_fallback_range():
    spec = {"fold_fractions": [0.6, 0.01, 0.1], "from": 1e-3, "to": 1e-2, "count": 2}
    assert fold_grid(spec, 0.0743) == [significant(0.01 * 0.0743, 2), significant(0.1 * 0.0743, 2),
                                       significant(0.6 * 0.0743, 2)] == [0.00074, 0.0074, 0.045]
    assert fold_grid(spec, math.nan) == [0.001, 0.01]
    with pytest.raises(ValueError, match="no fold"):
        fold_grid({"fold_fractions": [0.5]}, math.nan)


def test_the_check_is_at_the_hold_up_nearest_the_geometric_mean_the_lower_of_two():
    assert check_hold_up([1e-3, 1e-2, 1e-1]) == 1e-2
    assert check_hold_up([1e-3, 1e-2]) == 1e-3        # equally near: the lower
    grid = [0.0002, 0.00043, 0.00091, 0.0019, 0.0041, 0.0088, 0.019, 0.04]
    centre = math.exp(np.mean(np.log(grid)))                  # 2.80e-3: 0.37 from 0.0041 in
    assert abs(math.log(0.0041 / centre)) < abs(math.log(0.0019 / centre))   # ln M, 0.39 from 0.0019
    assert check_hold_up(grid) == 0.0041


def test_a_sweep_expands_st_major_after_the_explicit_cases():
    config = _validate({**minimal(), "cases": [{"St": 100, "Sh": 0.05, "dc": {"seed": 5}}],
                        "sweep": {"St": [50, 100], "Sh": [0.05, 0.1],
                                  "dc": {"hold_ups": {"from": 1e-3, "to": 1e-2, "count": 2}}}})
    names = [case_name(c["St"], c["Sh"]) for c in config["cases"]]
    assert names == ["St100_Sh0.05", "St50_Sh0.05", "St50_Sh0.1", "St100_Sh0.1"]
    # the explicit entry's settings win: no grid of the sweep's, its own seed
    assert config["cases"][0]["dc"] == {"seed": 5, "hold_ups": []}
    assert config["cases"][1]["dc"] == {"scaling": "auto", "hold_ups": [0.001, 0.01]}
    assert config["dc_check"]["run"] is True
    assert _validate(config)["cases"] == config["cases"]      # expanding twice changes nothing


def test_sh_over_critical_is_resolved_with_the_paper_laws_analytical_threshold():
    config = _validate({"figures": {}, "sweep": {"St": [20, 1000], "Sh_over_critical": [1.5, 100]}})
    got = [(c["St"], c["Sh"], c["sweep_point"]["Sh_over_critical"]) for c in config["cases"]]
    expected = [(St, significant(f * SH_C_ST2 / St**2, 3), f) for St in (20, 1000) for f in (1.5, 100)]
    for (St, Sh, f), (St_e, Sh_e, f_e) in zip(got, expected):
        assert (St, f) == (St_e, f_e) and Sh == pytest.approx(Sh_e, rel=1e-12)
    # main case: the first; figure 14: the main case and the next two of its St
    assert config["figures"]["main_case"] == {"St": 20, "Sh": got[0][1]}
    assert [c["Sh"] for c in config["figures"]["fig14_cases"]] == [got[0][1], got[1][1]]
    with pytest.raises(ConfigError, match="Sh_over_critical: resolving it needs"):
        validate({"sweep": {"St": [20], "Sh_over_critical": [2]}})


def test_two_cases_of_different_numbers_sharing_a_name_are_an_error_naming_both():
    with pytest.raises(ConfigError) as info:
        _validate({**minimal(), "cases": [{"St": 100, "Sh": 0.05}],
                   "sweep": {"St": [100], "Sh": [0.0500000001]}})
    text = str(info.value)
    assert "St100_Sh0.05" in text and "cases[0]" in text and "0.0500000001" in text


def test_every_mistake_of_a_sweep_is_listed_at_once():
    with pytest.raises(ConfigError) as info:
        _validate({**minimal(), "cases": [{"St": 100, "Sh": 0.05}],
                   "sweep": {"St": [], "Sh": [0.05, -1], "Sh_over_critical": [2],
                             "dc": {"hold_ups": {"from": 0.1, "to": 0.01, "count": 0,
                                                 "fold_fractions": [1.5]}}}})
    lines = str(info.value).splitlines()[1:]
    for part in ("sweep.St", "sweep.Sh[1] = -1", "give Sh or Sh_over_critical, not both",
                 "count = 0", "from = 0.1 must be below to = 0.01", "fold_fractions[0] = 1.5"):
        assert any(part in line for line in lines), (part, lines)


def test_an_empty_config_names_what_is_missing():
    with pytest.raises(ConfigError, match="cases: none given"):
        validate({"figures": {}})


def test_expand_sweep_without_a_sweep_keeps_the_cases():
    config = {"cases": [{"St": 1, "Sh": 2}]}
    assert expand_sweep(config) == [] and config["cases"] == [{"St": 1, "Sh": 2}]


# --- the workflow ------------------------------------------------------------------------
def _sweep_config(**sweep):
    config = yaml.safe_load((ROOT / "config" / "ci-sweep.yaml").read_text())
    config["sweep"] = {**config["sweep"], **sweep}
    return config


def test_the_ci_sweep_schedules_its_runs_checks_and_pt(tmp_path):
    config = yaml.safe_load((ROOT / "config" / "ci-sweep.yaml").read_text())
    cases = [case_name(c["St"], c["Sh"]) for c in _validate(config)["cases"]]
    targets = [f"results/dc/{c}.nc" for c in cases]
    jobs = scheduled(tmp_path, *targets, config=config)
    assert jobs == {"dc_run": 2 * 4, "dc_check_run": 3 * 4, "dc_case": 4, "pt_numeric": 4}


def test_a_sweep_builds_its_file_figures_and_report_section_and_a_config_without_none(tmp_path):
    """rule all of the CI sweep schedules the sweep file and its figures (and the report
    reads them); ci.yaml, without a sweep section, schedules neither, and its report not."""
    config = yaml.safe_load((ROOT / "config" / "ci-sweep.yaml").read_text())
    for name in ("sweep", "plain", "report"):
        (tmp_path / name).mkdir()
    jobs = scheduled(tmp_path / "sweep", config=config)
    assert jobs["sweep"] == 1 and jobs["fig_sweep"] == 1 and jobs["report"] == 1
    assert jobs["pt_analytic"] >= 4 and jobs["dc_case"] == 4
    plain = scheduled(tmp_path / "plain", config=CI)
    assert "sweep" not in plain and "fig_sweep" not in plain and plain["report"] == 1
    report_only = scheduled(tmp_path / "report", "results/report/index.html", config=CI)
    assert "sweep" not in report_only


def test_a_fold_fractions_grid_is_resolved_after_pt_numeric(tmp_path):
    """The dry run says the grid waits for pt_numeric; once that has run (CI sizes, the
    paper's law), the checkpoint gives runs at the fractions of its fold M_max."""
    config = _sweep_config(St=[100], Sh_over_critical=[3], dc={"hold_ups": {"fold_fractions": [0.05, 0.5]}})
    case = case_name(*(lambda c: (c["St"], c["Sh"]))(_validate(config)["cases"][0]))
    dry = snakemake(tmp_path, "-n", f"results/dc/{case}.nc", config=config)
    assert dry.returncode == 0, dry.stderr
    assert f"DC grid of {case}: fractions 0.05, 0.5 of M_max, resolved after pt_numeric" in dry.stderr
    made = snakemake(tmp_path, f"results/dc/{case}/grid.json", config=config)
    assert made.returncode == 0, made.stderr
    import json

    from saltpipe import io

    grid = json.loads((tmp_path / f"results/dc/{case}/grid.json").read_text())
    fold = float(io.open_dataset(tmp_path / f"results/pt_numeric/{case}.nc")["fold_hold_up"])
    assert grid["hold_ups"] == [significant(0.05 * fold, 2), significant(0.5 * fold, 2)]
    after = snakemake(tmp_path, "-n", f"results/dc/{case}.nc", config=config)
    assert after.returncode == 0, after.stderr
    for m in grid["hold_ups"]:
        assert f"results/dc/{case}/M{format(m, 'g')}.nc" in after.stdout


def test_a_case_below_the_threshold_is_allowed_and_flagged(tmp_path):
    """St = 20, Sh = 0.1 lies below the numerical PT's Sh_c (0.37): no family, but its DC
    grid runs, and its case file says below_threshold = 1."""
    config = yaml.safe_load((ROOT / "config" / "ci-sweep.yaml").read_text())
    config["sweep"] = {"St": [20], "Sh": [0.1], "dc": {"hold_ups": [1e-3]}}
    config["dc_check"] = {"run": False}
    config["dc"].update(averaging_time=100, max_time=300, transient_min=50, steady_window=50)
    run = snakemake(tmp_path, "results/dc/St20_Sh0.1.nc", config=config)
    assert run.returncode == 0, run.stderr
    from saltpipe import io

    ds = io.open_dataset(tmp_path / "results/dc/St20_Sh0.1.nc")
    assert int(ds["below_threshold"]) == 1 and float(ds["shields_over_critical"]) < 1
    assert "below the numerical PT's transport threshold" in (
        tmp_path / "logs/dc/St20_Sh0.1.log").read_text()


def test_figures_pdf_hold_up_may_name_any_m(tmp_path):
    """The main case's run nearest figures.pdf_hold_up in log M is drawn: 2e-3 -> M0.001
    of the CI main case's grid [1.6e-3, 1.2e-2, ...]."""
    run = snakemake(tmp_path, "-n", "--forceall", "results/figures/fig09.pdf", "--config",
                    "figures={pdf_hold_up: 2.0e-3}", "rebound={source: paper}",
                    "studies={law_uncertainty: {samples: 0}}", config=CI)
    assert run.returncode == 0, run.stderr
    assert "results/dc/St100_Sh0.05/M0.0016.nc" in run.stdout
