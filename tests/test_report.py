"""The report: its numbers come from the datasets and benchmark files it is given (change
a dataset and the report changes), both renderings hold the same content, and the DC
work-precision study separates statistical from discretisation error."""
import base64
import html
import math
import re
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr

from saltpipe import io, report, timing
from saltpipe.dc import convergence


def _study(knob="flight_step", values=(0.5, 0.2, 0.1), flux=(2.30, 2.25, 2.2345)):
    n = len(values)
    study = {"value": np.array(values, float), "wall_time": np.linspace(1.0, 3.0, n),
             "status": np.zeros(n, int), "n_particles": np.full(n, 23.0),
             "contact_steps": np.full(n, 1e5), "flight_steps": np.full(n, 1e4)}
    for q, base in (("flux", flux), ("jump_height", (90.0, 91.0, 92.0, 93.0)),
                    ("jump_length", (5000.0, 5100.0, 5200.0, 5300.0)),
                    ("momentum_balance_residual", (1e-4,) * 4)):
        m = np.array(base[:n], float)
        study[q + "_mean"] = m
        study[q + "_err"] = np.full(n, 0.01 * abs(m[-1]))
        study[q + "_diff"] = m - m[-1]
        study[q + "_diff_err"] = np.hypot(study[q + "_err"], study[q + "_err"][-1])
    return io.dc_convergence_dataset(study, knob, 0.5, 100.0, 0.05, 0.012, {})


def test_dc_study_numbers_come_from_the_dataset():
    ds = _study()
    doc = report.Document("t")
    report.dc_study(doc, [ds])
    text = doc.markdown()
    assert report.pm(2.2345, 0.022345, 4) in text
    # the default (0.5) differs from the reference by (2.30 - 2.2345) / 2.2345 = +2.9 %,
    # with an error of sqrt(2) * 1 % = 1.4 %: 2.07 sigma -> "differs"
    z = (2.30 - 2.2345) / math.hypot(0.022345, 0.022345)
    assert f"differs by {z:.1f} σ" in text
    ds2 = _study(flux=(2.24, 2.25, 2.2345))
    doc2 = report.Document("t")
    report.dc_study(doc2, [ds2])
    assert "within its statistical error" in doc2.markdown()


def test_the_dc_knob_table_holds_the_differences_computed_by_hand():
    """Every cell of the knob table and of the defaults' summary from a study whose numbers
    are chosen here (_study): Q = 2.30, 2.25, 2.2345 at flight steps 0.5 (the default), 0.2
    and 0.1 (the reference), H = 90, 91, 92, L = 5000, 5100, 5200, each mean +- 1 % of the
    reference's, the residual 1e-4 +- 1e-6, 23 particles, wall times 1, 2, 3 s."""
    doc = report.Document("t")
    report.dc_study(doc, [_study()])
    knob, summary = [b[1] for b in doc.blocks if b[0] == "table"]
    # dQ / Q_ref = (2.30 - 2.2345) / 2.2345 = 0.0293 and (2.25 - 2.2345) / 2.2345 = 0.00694,
    # each +- sqrt(2) 0.022345 / 2.2345 = 0.0141; dH = -2, -1 +- sqrt(2) 0.92 = 1.30;
    # dL = -200, -100 +- sqrt(2) 52 = 73.5; Q_ref to 4 figures: 2.2345 is stored as
    # 2.23450000000000015, so 2.235
    assert knob.rows == [
        ["0.5 (default)", "1", "2.3 ± 0.022", "0.029 ± 0.014", "-2 ± 1.3", "-2e+02 ± 74",
         "0.0001 ± 1e-06", "23", "converged"],
        ["0.2", "2", "2.25 ± 0.022", "0.0069 ± 0.014", "-1 ± 1.3", "-1e+02 ± 74",
         "0.0001 ± 1e-06", "23", "converged"],
        ["0.1 (reference)", "3", "2.235 ± 0.022", "0 ± 0.014", "0 ± 1.3", "0 ± 74",
         "0.0001 ± 1e-06", "23", "converged"]]
    # the default's dQ / Q_ref over its error: 0.0293 / 0.0141 = 2.07 sigma
    assert summary.rows == [["flight step", "0.5", "0.1", "0.029 ± 0.014", "differs by 2.1 σ",
                             "1", "3"]]


def test_the_number_formats_by_hand():
    """g: significant figures, 'n/a' for NaN, text as it is; pm: the value to `digits`,
    its error to 2; pct: a signed percentage."""
    assert (report.g(1234.5678), report.g(0.000123456, 2), report.g(float("nan")),
            report.g("abc")) == ("1.23e+03", "0.00012", "n/a", "abc")
    assert report.pm(2.2346, 0.0123, 4) == "2.235 ± 0.012"
    assert (report.pct(0.0123), report.pct(-0.5), report.pct(float("nan"))) == (
        "+1.2 %", "-50 %", "n/a")


def test_the_domain_claim_compares_the_longest_domain_at_least_fourfold_shorter():
    # domains 256, 1024, 2048 against 5120 (the paper: a fourfold longer domain changes
    # nothing): 1024 is the longest at most 5120 / 4; its Q differs by (2.30 - 2.27) / 2.27
    study = _study("domain_length", (256.0, 1024.0, 2048.0, 5120.0), (2.2, 2.30, 2.25, 2.27))
    doc = report.Document("t")
    report.fidelity_section(doc, None, None, {}, {}, None, [study], "none")
    row = doc.blocks[-1][1].rows[0]
    assert "(1024 → 5120 d)" in row[0]
    # (2.30 - 2.27) / 2.27 = 0.0132 +- sqrt(2) 0.0227 / 2.27 = 0.0141
    assert row[2] == "0.013 ± 0.014"


def test_markdown_and_html_hold_the_same_table():
    doc = report.Document("Title <x>")
    doc.heading(1, "A & B")
    doc.table(["a", "b"], [["1 < 2", "x|y"]], "caption")
    md, page = doc.markdown(), doc.html()
    assert "| 1 < 2 | x\\|y |" in md
    assert "<td>1 &lt; 2</td><td>x|y</td>" in page
    assert "<h2>A &amp; B</h2>" in page and "## A & B" in md


def test_cost_table_sums_the_benchmark_files(tmp_path):
    header = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
    files = {"dc_run/St100_Sh0.05/M0.012.tsv": 2.5, "dc_run/St100_Sh0.05/M0.031.tsv": 6.25,
             "impact_shots.tsv": 3.0}
    paths = []
    for rel, s in files.items():
        p = tmp_path / "benchmarks" / "out" / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(header + f"{s}\t0:00:0{int(s)}\t100.5\t1\t1\t1\t0\t0\t50\t{s}\n")
        paths.append(p)
    paths.append(tmp_path / "benchmarks" / "out" / "missing.tsv")   # skipped
    # the compile time of a job comes from its log (the line saltpipe.timing writes at exit)
    logs = {}
    for p, seconds in zip(paths[:2], (1.5, 0.0)):
        log = tmp_path / "logs" / (p.stem + ".log")
        log.parent.mkdir(exist_ok=True)
        log.write_text("2026 INFO saltpipe.dc: step\n2026 INFO saltpipe.timing: "
                       + timing.COMPILE_LINE.format(seconds=seconds, functions=3) + "\n")
        logs[str(p)] = str(log)
    bench = report.read_benchmarks(paths, logs)
    assert sorted(bench) == ["dc_run", "impact_shots"]
    assert [j[0] for j in bench["dc_run"]] == ["St100_Sh0.05/M0.012", "St100_Sh0.05/M0.031"]
    assert [j[3] for j in bench["dc_run"]] == [1.5, 0.0]
    assert math.isnan(bench["impact_shots"][0][3])      # no log given: unknown
    doc = report.Document("t")
    report.cost_section(doc, bench)
    rows = doc.blocks[-1][1].rows
    # 2.5 + 6.25 s; all: 2.5 + 6.25 + 3 = 11.75 s to 3 figures (half to even)
    assert rows[0][:4] == ["dc_run", "2", "8.75", "1.5 (1 of 2 jobs)"]
    assert rows[-1][:4] == ["all", "3", "11.8", "1.5"]


def test_the_study_costs_table_lists_the_studies_that_ran():
    bench = {"pt_convergence": [("", 12.5, 100.0, 0.0)], "dc_run": [("a", 1.0, 1.0, 0.0)],
             "dc_convergence": [("flux", 2.0, 1.0, 0.0), ("seeds", 3.0, 1.0, 0.0)]}
    doc = report.Document("t")
    report.cost_section(doc, bench)
    rows = doc.blocks[-1][1].rows
    assert [r[:3] for r in rows] == [["pt_convergence", "1", "12.5"],
                                     ["dc_convergence", "2", "5"]]


def test_each_study_states_the_size_its_dataset_records():
    """The sizes come from the config section each study's file records, so a reduced
    config's report says its own: config/ci.yaml's sections (256 d, 2 seeds, ...), and the
    full config's (1024 d, 4 seeds). Once typed, the text said 1024 d and 4 seeds under both."""
    import json

    import xarray as xr

    from saltpipe.config import load_config
    from saltpipe.study_sizes import STUDY_SECTIONS, study_sizes

    for path, expect in (("config/ci.yaml", ["256 d domain, 2 seeds", "3 repeats", "n_c from 6 to 100 against 400",
                                             "1 St x (1.001, 10) Sh_c", "2 tolerances x 1 initial meshes",
                                             "2 runs in a 128 d domain"]),
                         ("config/config.yaml", ["1024 d domain, 4 seeds", "6 speeds", "5 stiffnesses",
                                                 "3 St x (1.001, 1.2, 2, 10) Sh_c", "5 runs in a 512 d domain"])):
        config = load_config(Path(__file__).resolve().parents[1] / path)
        datasets = {key: xr.Dataset(attrs={"config": json.dumps({name: config[name]})})
                    for key, name in STUDY_SECTIONS.values()}
        text = " | ".join(study_sizes(datasets).values())
        for phrase in expect:
            assert phrase in text, (path, phrase)
    # a study that records no section keeps its reason, with no number
    assert study_sizes({})["dc_convergence"].startswith("the seed-to-seed scatter")


def test_knob_options_keeps_the_transient_allowance():
    from saltpipe.dc.run import DCOptions

    base = DCOptions(averaging_time=1000.0, max_time=3000.0)
    assert convergence.knob_options(base, "averaging_time", 250).max_time == 2250.0
    assert convergence.knob_options(base, "steps_per_contact", 25.0).steps_per_contact == 25
    with pytest.raises(ValueError, match="knob 'mesh'"):
        convergence.knob_study(100, 0.05, 0.01, base, None, None, "mesh", [1, 2], 2, 0)


def test_a_difference_gets_a_measured_cause_or_is_unexplained():
    """The share of the gap a cause closes is 1 - (new gap) / (old gap): our 1.2 against a
    paper's 1.0 moved to 1.05 closes 75 % and, within 10 %, is a measured cause; a cause
    that moves the other way widens the gap (a negative share); with no cause within the
    tolerance the row says unexplained and still lists what was tried."""
    text = report.causes(1.2, 1.0, [("thing A", "a.nc x", 1.05, None),
                                     ("thing B", "b.nc y", 1.3, None)], 0.1)
    assert text.startswith("Measured cause: thing A.")
    assert "thing A (a.nc x): 1.05, 75 % of the gap closed" in text
    assert "thing B (b.nc y): 1.3, -50 % of the gap closed" in text
    # a cause may move the reference instead (e.g. shots made more like the DC impacts)
    moved = report.causes(1.2, 1.0, [("shots with spin", "s.nc e", None, 1.15)], 0.1)
    assert "1.15, 75 % of the gap closed" in moved and moved.startswith("Measured cause")
    none = report.causes(1.2, 1.0, [("thing B", "b.nc y", 1.3, None),
                                     ("thing C", "c.nc z", float("nan"), None)], 0.1)
    assert none.startswith("Unexplained. Tried: thing B") and "thing C (c.nc z): not available" in none


def _law(e_small=0.89):
    angles = np.array([2.0, 5.0, 10.0, 90.0])
    return io.make_dataset({"e": ("impact_angle", np.array([e_small, e_small, 0.8, 0.6])),
                            "nominal_angle": ("impact_angle", angles)},
                           {"impact_angle": angles}, "law", {})


def _torque_answers(ds, law):
    doc = report.Document("t")
    report.fluid_torque_section(doc, ds, law)
    tables = [b[1] for b in doc.blocks if b[0] == "table"]
    return {row[0].split("?")[0]: row for row in tables[-1].rows}, doc


def test_fluid_torque_answers_are_computed_from_the_study(make_torque_study):
    answers, doc = _torque_answers(make_torque_study(), _law())
    half, e, s0 = (answers[k] for k in answers)
    assert half[1] == "yes" and "H 0.5, L 0.5 with the torque; H 1, L 1 without" in half[2]
    assert e[1] == "yes" and "0.9 ± 0.00058 with the torque" in e[2] and "0.889" not in e[2]
    assert s0[1] == "yes" and "at 3 of 3 hold-ups with the torque, 0 without" in s0[2]
    assert "1.5 times" in doc.markdown()       # cost: 9 s against 6 s
    answers, _ = _torque_answers(make_torque_study(h_ratio_stokes=0.9, e_stokes=0.99,
                                               s0_stokes=1.5), _law())
    assert [row[1] for row in answers.values()] == ["no", "no", "no"]
    # already so without the torque: still a yes or no, saying so
    answers, _ = _torque_answers(make_torque_study(), _law(e_small=1.0))
    assert list(answers.values())[1][1] == "no (so it was without the torque too)"


def test_the_report_has_the_fluid_torque_section_only_when_given_the_study(tmp_path, make_torque_study):
    path = tmp_path / "study.nc"
    io.write_netcdf(make_torque_study(), path, kind="switch_study")   # (as switch_study writes it)
    with_it = report.build({"fluid_torque": str(path)}, "St100_Sh0.05", tmp_path / "a")
    without = report.build({}, "St100_Sh0.05", tmp_path / "b")
    assert "Study: the fluid torque on the spin" in with_it.read_text()
    assert "fluid torque" not in without.read_text()


# --- captions, summary, status names -------------------------------------------------------
CAPTIONS = sorted((Path(__file__).resolve().parents[1] / "workflow" / "report").glob("*.rst"))


def _words(text):
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", text)).split())


@pytest.mark.parametrize("path", CAPTIONS, ids=lambda p: p.stem)
def test_a_caption_is_one_plain_paragraph_that_docutils_leaves_as_it_is(path):
    """Snakemake's report renders a caption with docutils (after Jinja: no braces), the
    accuracy report shows its words as they are: the two agree only for plain text (no
    markup, no |substitution|, no trailing_ reference)."""
    from docutils.core import publish_parts

    text = path.read_text(encoding="utf-8")
    assert "{" not in text and "}" not in text
    body = publish_parts(text, writer="html",
                         settings_overrides={"report_level": 1, "warning_stream": False})["body"]
    assert "system-message" not in body and body.count("<p>") == 1
    assert _words(body) == _words(text) == report.read_captions([path])[path.stem]


def _png(path):
    fig = plt.figure(figsize=(1, 1))
    fig.savefig(path, dpi=20)
    plt.close(fig)
    return str(path)


def test_the_html_holds_each_figure_with_its_caption_and_the_markdown_links_it(tmp_path):
    caption = tmp_path / "fig03.rst"
    caption.write_text("Flux against\nhold-up, made by rule fig_pt_main.\n")
    figure = _png(tmp_path / "fig03.png")
    out = report.build({"paper_figures": [figure], "captions": [str(caption)]}, "x", tmp_path / "r")
    page, md = out.read_text(), (tmp_path / "r" / "index.md").read_text()
    encoded = base64.b64encode(Path(figure).read_bytes()).decode()
    assert f"<img src='data:image/png;base64,{encoded}' alt='fig03'>" in page
    assert "<figcaption>Flux against hold-up, made by rule fig_pt_main.</figcaption>" in page
    assert "![fig03](figures/fig03.png)" in md
    assert "*Flux against hold-up, made by rule fig_pt_main.*" in md
    assert (tmp_path / "r" / "figures" / "fig03.png").read_bytes() == Path(figure).read_bytes()
    # a figure without a caption file says so
    bare = report.build({"paper_figures": [figure]}, "x", tmp_path / "s").read_text()
    assert "fig03 (the report was given no caption for it)" in bare


def test_the_summary_counts_the_verdicts_of_each_section():
    doc = report.Document("t")
    doc.heading(1, "Fidelity to the paper")
    doc.table(["what", "verdict"], [["a", "agrees (within 10 %)"], ["b", "differs (by 47 %)"],
                                    ["c", "agrees (within 2 σ)"], ["d", "n/a"]])
    doc.heading(1, "Error against run time")
    doc.heading(2, "DC simulations")
    doc.table(["knob", "verdict"], [["x", "reference"],
                                    ["y", "within its statistical error (0.2 σ)"],
                                    ["z", "statistical error of Q from 1 seed(s): 7 %"]])
    doc.heading(1, "Stiff and extreme cases")
    doc.table(["case", "outcome"], [["p", "converged"], ["q", "converged with warnings: M < 0"],
                                    ["r", "not_steady"], ["s", "converged"]])
    doc.heading(1, "Study")
    doc.table(["question", "answer"],
              [["?", "yes"], ["?", "no (so it was without the torque too)"]])
    assert report.verdict_counts(doc) == [
        ["Fidelity to the paper", "2 agree, 1 differ, 1 n/a"],
        ["Error against run time: DC simulations", "1 agree"],
        ["Stiff and extreme cases, outcomes",
         "2 converged, 1 converged with warnings, 1 not_steady"],
        ["Study", "1 yes, 1 no"]]


def test_a_status_is_named_by_its_flag_meanings():
    status = xr.DataArray([0, 2], attrs={"flag_values": np.array([0, 1, 2], np.int8),
                                         "flag_meanings": "converged not_steady failed"})
    assert [report.status_name(status, c) for c in status.values] == ["converged", "failed"]
    bare = xr.DataArray([3])
    assert report.status_name(bare, 3, {3: "bed_concentration_above_cap"}) == \
        "bed_concentration_above_cap"
    assert report.status_name(bare, 7) == "status 7"


def test_the_headline_numbers_are_the_main_cases():
    """The fold and Sh_c of the numerical PT, the analytical Sh_c interpolated linearly in St
    between the table's rows (St = 10 and 1000: 0.02 - 0.01 * 90 / 990 at St = 100), and the
    DC flux at the profile hold-up whose run is within a factor 1.5 (1.2e-2; none near 1.9e-4)."""
    nu = xr.Dataset({"fold_hold_up": 0.07, "fold_flux": 0.35, "critical_shields": 0.0125,
                     "hold_up": ("rebound_vy", [1e-3, 2e-2]), "flux": ("rebound_vy", [0.1, 2.0]),
                     "stable": ("rebound_vy", [1, 1])},
                    coords={"rebound_vy": [30.0, 10.0], "profile_hold_up": [1.9e-4, 1.2e-2]},
                    attrs={"St": 100.0, "Sh": 0.05})
    critical = xr.Dataset({"St": ("k", [10.0, 1000.0]), "critical_shields": ("k", [0.02, 0.01]),
                           "status": ("k", [0, 0])})
    dc = xr.Dataset({"hold_up": ("hold_up_target", [1.25e-2]), "flux": ("hold_up_target", [2.26]),
                     "flux_err": ("hold_up_target", [0.014]),
                     "status": ("hold_up_target", [1], {"flag_values": [0, 1],
                                                        "flag_meanings": "converged not_steady"})},
                    coords={"hold_up_target": [1.2e-2]})
    rows = {r[0]: r[1] for r in report.headline_rows(nu, None, critical, dc, "St100_Sh0.05")}
    assert rows["fold of the numerical PT: largest hold-up M_max"] == "0.07"
    assert rows["flux Q at the fold"] == "0.35"
    assert rows["critical Shields number Sh_c (numerical PT)"] == "0.0125; Sh = 4 Sh_c"
    assert rows["critical Shields number Sh_c (analytical PT, St = 100)"] == report.g(
        0.02 - 0.01 * 90 / 990, 4)
    (dc_row,) = [v for k, v in rows.items() if k.startswith("DC flux Q at M = 0.012")]
    assert dc_row.startswith("2.26 ± 0.014 (not_steady); stable numerical PT ")


def test_the_random_bed_section_gives_the_beds_vertical_restitution_as_the_cause():
    """Fake runs whose bounces rebound with e_out = 1 (regular bed) and 1.4 (random): the
    section says e_y on each bed (mirrored bounces: e_y = e_out, exactly) and the change."""
    from fakes import fake_dc_run, fake_pt

    arms = {bed: [fake_dc_run(m, "none", 100 * m * scale, [2, 4], [e_out, e_out], 0.0,
                              attrs={"bed_variant": bed}) for m in (4e-3, 2e-2)]
            for bed, e_out, scale in (("regular", 1.0, 1.0), ("random", 1.4, 1.3))}
    ds = io.switch_study_dataset("random_bed", "bed_variant", arms, fake_pt(), {})
    doc = report.Document("t")
    report.random_bed_section(doc, ds)
    text = doc.markdown()
    assert "M = 0.004: e_y = 1.4 ± 0 on the random bed against 1 ± 0 on the regular (40 %)" in text
    assert "at mean impact angles of 3 and 3 deg" in text
