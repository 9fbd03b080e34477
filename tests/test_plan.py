"""`saltpipe plan` (saltpipe.plan): the cost model's arithmetic, the wall time of a DAG on N
cores against schedules worked out by hand, the calibration from benchmark files written
here, the fold grids filled in from the analytical PT, and the command on config/ci.yaml."""
import math
from pathlib import Path

import pytest

from saltpipe import cli, workflow
from saltpipe.plan import estimate as plan_estimate
from saltpipe.plan import model as cost_model
from saltpipe.plan.schedule import critical_path, list_schedule
from saltpipe.plan.sizes import Sizer, group_of

ROOT = Path(__file__).resolve().parents[1]
CI = ROOT / "config" / "ci.yaml"

#: a Snakemake benchmark file's header (the columns it writes)
HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time"


def _model(**groups):
    return cost_model.CostModel(groups, default_start=1.5, no_benchmark={"report": 2.0},
                                run_start=3.0, source="hand-made")


# --- the cost model's arithmetic ---------------------------------------------------------
def test_a_jobs_seconds_are_its_start_plus_its_sizes_times_the_coefficients():
    model = _model(dc=cost_model.Group(0.4, (2.0, 3.0)), fig02=cost_model.Group(2.5))
    jobs = [("dc", (0.5, 1.0)), ("dc", (0.0, 0.0)), ("fig02", ()), ("report", ()),
            ("unknown_rule", ())]
    # 0.4 + 2*0.5 + 3*1 = 4.4; 0.4; 2.5; the report's own 2.0; the fallback 1.5
    assert [model.seconds(g, s) for g, s in jobs] == pytest.approx([4.4, 0.4, 2.5, 2.0, 1.5])
    with pytest.raises(ValueError, match="a size of 1 numbers for a group of 2"):
        model.seconds("dc", (1.0,))


def test_the_yaml_form_reads_back_and_names_a_missing_key():
    model = _model(dc=cost_model.Group(0.4, (2.0, 3.0)), fig02=cost_model.Group(2.5))
    back = cost_model.from_dict(model.to_dict())
    assert back.seconds("dc", (1.0, 1.0)) == pytest.approx(5.4)
    assert back.run_start == 3.0 and back.no_benchmark == {"report": 2.0}
    data = model.to_dict()
    del data["groups"]
    with pytest.raises(KeyError, match="no key 'groups'"):
        cost_model.from_dict(data)


def test_the_stored_model_has_every_group_with_sizes():
    model = cost_model.load()
    for group, width in (("dc", 2), ("dc_study", 2), ("pt_numeric", 1), ("shots", 1)):
        assert len(model.groups[group].per_million) == width
        assert model.groups[group].start > 0


def test_a_dc_runs_size(monkeypatch):
    """N = round(6 M L / pi), T = transient_min + 2 steady_window + averaging_time (at most
    max_time), flight steps N T / min(flight step, fluid interval), contact steps
    n_c N T / t_f."""
    sizer = Sizer({})
    monkeypatch.setattr(sizer, "flight_time", lambda St, Sh, M: 10.0)
    dc = {"domain_length": 1000, "max_time": 900, "transient_min": 100, "steady_window": 100,
          "averaging_time": 300, "flight_step": 0.5, "fluid_interval": 0.25,
          "steps_per_contact": 50}
    # 6 * 0.01 * 1000 / pi = 19.1 -> 19 particles; T = 600
    assert sizer.dc({"St": 100, "Sh": 0.05}, 0.01, dc) == pytest.approx(
        (19 * 600 / 0.25, 50 * 19 * 600 / 10.0))
    # the time limit caps T
    assert sizer.dc({"St": 100, "Sh": 0.05}, 0.01, {**dc, "max_time": 300})[0] == pytest.approx(
        19 * 300 / 0.25)


def test_the_rules_groups():
    assert [group_of(r) for r in ("dc_run", "study_run", "threshold_run", "dc_convergence",
                                  "pt_numeric", "pt_extremes", "spin_shots", "fig02")] == [
        "dc", "dc", "dc", "dc_study", "pt_numeric", "pt_numeric", "shots", "fig02"]


# --- the wall time of a DAG ----------------------------------------------------------------
def test_the_schedule_of_a_hand_made_dag():
    """a (3 s), b (2 s), c (2 s) after b, d (1 s) after a and c. Paths to the end: b 5,
    a 4, c 3, d 1. On 2 cores: b and a at 0, c at 2 (b done), d at 4 (c done): 5 s, the
    critical path b-c-d. On 1 core, one after the other: 8 s."""
    durations = [3.0, 2.0, 2.0, 1.0]
    needs = [(), (), (1,), (0, 2)]
    length, start = list_schedule(durations, needs, 2)
    assert length == pytest.approx(5.0)
    assert start == pytest.approx([0.0, 0.0, 2.0, 4.0])
    assert critical_path(durations, needs) == pytest.approx(5.0)
    assert list_schedule(durations, needs, 1)[0] == pytest.approx(8.0)


def test_the_longest_path_goes_first():
    """x (1 s), y (1 s), z (3 s) independent, w (1 s) after x. On 2 cores z and x start at 0
    (paths 3 and 2; y's is 1), then y and w one after the other on x's core: 3 s. Started
    in list order instead (x, y, then z at 1) it would take 4 s."""
    length, start = list_schedule([1.0, 1.0, 3.0, 1.0], [(), (), (), (0,)], 2)
    assert length == pytest.approx(3.0)
    assert start[2] == 0.0 and start[0] == 0.0 and sorted(start[i] for i in (1, 3)) == [1.0, 2.0]


def test_a_cycle_or_a_foreign_dependency_is_refused():
    with pytest.raises(ValueError, match="cycle"):
        list_schedule([1.0, 1.0], [(1,), (0,)], 2)
    with pytest.raises(ValueError, match="job 0 needs \\[5\\]"):
        list_schedule([1.0], [(5,)], 2)


# --- calibration from benchmark files --------------------------------------------------------
def _bench(root: Path, name: str, seconds: float) -> str:
    path = Path("benchmarks/out") / f"{name}.tsv"
    (root / path).parent.mkdir(parents=True, exist_ok=True)
    (root / path).write_text(f"{HEADER}\n{seconds}\t0:00:0{int(seconds)}\t100\t0\t0\t0\t0\t0\t0\t0\n")
    return str(path)


def test_calibration_from_hand_written_benchmark_files(tmp_path):
    """Four DC runs whose times are exactly 0.3 + 1.5 x (contact steps in millions), and two
    figure jobs of 2.0 and 3.0 s: the fit gives back 0.3 and 1.5, and the figure's mean."""
    contact = [0.2, 1.0, 3.0, 8.0]
    jobs = [plan_estimate.Job("dc_run", {"case": "St100_Sh0.05", "value": str(i)},
                              _bench(tmp_path, f"dc_run/St100_Sh0.05/M{i}", 0.3 + 1.5 * c),
                              (), size=(0.5 * (i + 1), c))
            for i, c in enumerate(contact)]
    jobs += [plan_estimate.Job("fig02", {}, _bench(tmp_path, "fig02", 2.0), (), size=()),
             plan_estimate.Job("fig02", {}, _bench(tmp_path, "fig02b", 3.0), (), size=()),
             plan_estimate.Job("fig13", {}, "benchmarks/out/fig13.tsv", (), size=())]  # no file
    measured = plan_estimate.measured_jobs(jobs, tmp_path)
    assert len(measured) == 6
    fitted = cost_model.calibrate(_model(fig13=cost_model.Group(7.0)), measured, "here")
    assert fitted.groups["dc"].start == pytest.approx(0.3, abs=1e-9)
    assert fitted.groups["dc"].per_million == pytest.approx((0.0, 1.5), abs=1e-9)
    assert fitted.groups["fig02"].start == pytest.approx(2.5)
    assert fitted.groups["fig13"].start == 7.0          # no benchmark file: kept
    assert fitted.default_start == pytest.approx(2.5)   # the median of the fitted constants
    assert fitted.calibrated == {"dc": 4, "fig02": 2}


def test_too_few_jobs_scale_the_stored_coefficients():
    """One job measured at twice what the prior gives: every coefficient doubles."""
    prior = cost_model.Group(1.0, (2.0,))
    fitted = cost_model.fit_group([(1.5,)], [2 * (1.0 + 2.0 * 1.5)], prior)
    assert fitted.start == pytest.approx(2.0) and fitted.per_million == pytest.approx((4.0,))


def test_the_benchmark_folder_is_found_from_the_run_or_below_it(tmp_path, monkeypatch):
    (tmp_path / "benchmarks" / "out").mkdir(parents=True)
    assert plan_estimate.benchmark_dir(tmp_path / "benchmarks" / "out") == tmp_path
    assert plan_estimate.benchmark_dir(tmp_path) == tmp_path
    with pytest.raises(FileNotFoundError, match="no benchmarks/out/"):
        plan_estimate.benchmark_dir(tmp_path / "benchmarks" / "out" / "x" / "y")
    monkeypatch.chdir(tmp_path / "benchmarks")
    assert plan_estimate.benchmark_dir() is None


# --- a grid known only after the PT: the analytical fold ----------------------------------------
def test_a_fold_grid_is_filled_in_from_the_analytical_fold(tmp_path):
    from saltpipe import load_config
    from saltpipe.config import paper_rebound_law
    from saltpipe.params import Flow
    from saltpipe.pt.analytic import analytic_family

    text = CI.read_text().replace("{St: 60, Sh: 0.05, dc: {hold_ups: [1e-3]}}",
                                  "{St: 60, Sh: 0.05, dc: {hold_ups: {fold_fractions: [0.1, 0.5]}}}")
    (tmp_path / "fold.yaml").write_text(text)
    config = load_config(tmp_path / "fold.yaml")
    jobs = [plan_estimate.Job("pt_numeric", {"case": "St60_Sh0.05"}, None, ()),
            plan_estimate.Job("dc_grid", {"case": "St60_Sh0.05"}, None, (0,)),
            plan_estimate.Job("dc_case", {"case": "St60_Sh0.05"}, None, (1,))]
    used = plan_estimate.fold_jobs(jobs, config, Sizer(config))
    fold = analytic_family(Flow(St=60, Sh=0.05), paper_rebound_law(config)).scalars["fold_hold_up"]
    assert used == {"St60_Sh0.05": pytest.approx(fold)}
    added = jobs[3:]
    # each fraction of M_max to 2 significant figures, named as the grid's files are
    expected = [float(f"{f * fold:.2g}") for f in (0.1, 0.5)]
    assert [float(j.wildcards["value"]) for j in added] == pytest.approx(expected)
    assert all(j.rule == "dc_run" and j.needs == (1,) and j.from_fold for j in added)
    assert jobs[2].needs == (1, 3, 4)


# --- the command ----------------------------------------------------------------------------------
def test_the_command_prints_every_rule_scheduled_on_ci(tmp_path, monkeypatch, capsys):
    scheduled = []
    real = workflow.scheduled_jobs

    def recording(*args, **kwargs):
        scheduled.extend(real(*args, **kwargs))
        return scheduled

    monkeypatch.setattr(workflow, "scheduled_jobs", recording)
    monkeypatch.chdir(tmp_path)         # no benchmark files here: the stored defaults
    assert cli.main(["plan", "--configfile", str(CI), "--cores", "2"]) == 0
    out = capsys.readouterr().out
    table = {line.split()[0]: int(line.split()[1]) for line in out.splitlines()
             if len(line.split()) >= 3 and line.split()[1].isdigit()}
    counts = {}
    for job in scheduled:
        counts[job.rule] = counts.get(job.rule, 0) + 1
    assert {r: n for r, n in table.items() if r != "total"} == counts
    assert table["total"] == len(scheduled)
    # the jobs' dependencies (workflow.ScheduledJob.needs): a case's DC dataset needs its runs
    case = next(j for j in scheduled if j.rule == "dc_case"
                and j.wildcards["case"] == "St100_Sh0.05")
    runs = {i for i, j in enumerate(scheduled)
            if j.rule == "dc_run" and j.wildcards["case"] == "St100_Sh0.05"}
    assert len(runs) == 4 and runs <= set(case.needs)
    assert "estimated wall time on 2 cores" in out
    assert "cost model: stored defaults fitted on the full reference run" in out
    wall = float(out.split("estimated wall time on 2 cores: ")[1].split(" s")[0])
    assert math.isfinite(wall) and wall > 0
