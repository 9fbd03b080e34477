"""Config validation: the schema's rules, its messages, defaults and canonical names."""
import copy
from pathlib import Path

import pytest
import yaml

from saltpipe.config import (
    ConfigError, case_name, cases, load_config, load_schema, number_name, validate)
from saltpipe.stages import pt_rebound_law as rebound_law

ROOT = Path(__file__).resolve().parents[1]


def minimal():
    return {"cases": [{"St": 100, "Sh": 0.05}],
            "figures": {"main_case": {"St": 100, "Sh": 0.05}, "fig14_cases": [{"St": 100, "Sh": 0.05}]}}


@pytest.mark.parametrize("name", ["config.yaml", "ci.yaml", "studies.yaml"])
def test_shipped_configs_are_valid(name):
    config = load_config(ROOT / "config" / name)
    assert cases(config)


def test_the_studies_config_is_the_reproduction_with_every_study_on():
    """config/studies.yaml = config/config.yaml but for `studies`, where every study is on
    (the reproduction's outputs are the same files; issue 17)."""
    from saltpipe.config import SWITCH_STUDIES

    full = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    studies = yaml.safe_load((ROOT / "config" / "studies.yaml").read_text())
    assert {k: v for k, v in studies.items() if k != "studies"} == \
        {k: v for k, v in full.items() if k != "studies"}
    on = validate(studies)["studies"]
    assert all(on[name]["run"] for name in [*SWITCH_STUDIES, "threshold"])
    assert on["law_uncertainty"]["samples"] == 32
    assert set(on) == set(load_schema()["properties"]["studies"]["properties"])


def test_ci_config_is_complete_on_its_own():
    """ci.yaml spells out every top-level section instead of relying on config.yaml (but
    sweep: its cases are explicit)."""
    raw = yaml.safe_load((ROOT / "config" / "ci.yaml").read_text())
    assert set(raw) == set(load_schema()["properties"]) - {"sweep"}


def test_package_schema_is_the_config_schema():
    assert load_schema() == yaml.safe_load((ROOT / "config" / "schema.yaml").read_text())


def test_defaults_are_filled_from_the_schema():
    config = validate(minimal())
    assert config["contact"]["k_n"] == 1e7 and config["contact"]["gamma_n"] == 181.8
    assert config["rebound"]["source"] == "fitted" and config["rebound"]["fit_to"] == "e_vec"
    assert config["pt_analytic"]["members"] == 400
    assert config["impact_shots"]["speed"] == 20 and config["impact_shots"]["shots_per_angle"] >= 2000
    law = rebound_law({**config, "rebound": {**config["rebound"], "source": "paper"}})
    assert (law.a, law.b, law.a_y, law.b_y) == (0.86, 0.1, 1.44, 0.68)
    # the paper's law (§3), typed once, in the schema: the Python constant is the same
    from saltpipe.params import PAPER_REBOUND_LAW
    assert (PAPER_REBOUND_LAW.a, PAPER_REBOUND_LAW.b, PAPER_REBOUND_LAW.a_y,
            PAPER_REBOUND_LAW.b_y) == (0.86, 0.1, 1.44, 0.68)


def test_case_settings_override_the_top_level_defaults():
    config = validate({"pt_analytic": {"members": 50}, "figures": minimal()["figures"],
                       "cases": [{"St": 100, "Sh": 0.05}, {"St": 60, "Sh": 0.05,
                                                            "pt_analytic": {"members": 9}}]})
    assert [c.analytic.members for c in cases(config)] == [50, 9]


@pytest.mark.parametrize("spelling, name", [
    ("1e-4", "M0.0001"), ("1.2e-2", "M0.012"), ("0.012", "M0.012"), ("1.9e-5", "M1.9e-05"),
    ("0.00019", "M0.00019")])
def test_yaml_numbers_without_a_dot_are_numbers(spelling, name):
    value = yaml.safe_load(f"x: {spelling}")["x"]
    config = validate({"cases": [{"St": 100, "Sh": value}]})
    sh = config["cases"][0]["Sh"]
    assert isinstance(sh, float)
    assert "M" + number_name(sh) == name


def test_case_names_are_canonical():
    assert case_name(100, 0.05) == "St100_Sh0.05"
    assert case_name(60.0, "5e-2") == "St60_Sh0.05"
    assert case_name(1e2, 7.5e-2) == "St100_Sh0.075"
    assert case_name(0.1 + 0.2, 0.05) == "St0.3_Sh0.05"  # no arithmetic noise in paths


def _error(config) -> str:
    with pytest.raises(ConfigError) as info:
        validate(config)
    return str(info.value)


def _error_after(change) -> str:
    """The error of the minimal config after change(config)."""
    config = copy.deepcopy(minimal())
    change(config)
    return _error(config)


@pytest.mark.parametrize("change, expected", [
    (lambda c: c["cases"][0].update(St=-1), ["cases[0].St", "-1", "> 0"]),
    (lambda c: c["cases"][0].update(Sh=0), ["cases[0].Sh", "0", "> 0"]),
    (lambda c: c["cases"][0].update(St="fast"), ["cases[0].St", "'fast'", "expected a number"]),
    (lambda c: c["cases"][0].update(Re=3), ["cases[0].Re", "unknown key", "St, Sh"]),
    (lambda c: c.update(contakt={}), ["contakt", "unknown key", "contact"]),
    (lambda c: c.update(rebound={"source": "fit"}), ["rebound.source", "'fit'", "paper, fitted"]),
    (lambda c: c.update(pt_analytic={"members": 2}), ["pt_analytic.members", "2", ">= 5"]),
    (lambda c: c.update(pt_analytic={"members": 10.5}), ["pt_analytic.members", "10.5", "integer"]),
    (lambda c: c.update(contact={"k_n": 0}), ["contact.k_n", "0", "> 0"]),
    (lambda c: c.update(cases=[]), ["cases", "none given", "sweep"]),
    (lambda c: c.pop("cases"), ["cases", "none given", "sweep"]),
    (lambda c: c["cases"].append({"St": 1e2, "Sh": "5e-2"}), ["cases[1]", "St100_Sh0.05", "cases[0]"]),
    (lambda c: c.update(rebound={"paper": {"a": 0.9}}), ["rebound.paper", "a_y - b_y"]),
    (lambda c: c.update(critical_shields={"St_min": 100, "St_max": 10}), ["critical_shields.St_min"]),
    (lambda c: c["figures"].update(main_case={"St": 60, "Sh": 0.05}), ["figures.main_case", "St60_Sh0.05"]),
    (lambda c: c["cases"][0].update(dc={"hold_ups": [0.012, 1.2e-2]}), ["cases[0].dc.hold_ups", "twice"]),
    (lambda c: c.update(dc={"block_time": 0.3}), ["dc.block_time", "fluid_interval"]),
    (lambda c: c.update(dc={"mode": "fast"}), ["dc.mode", "'fast'", "multirate, uniform"]),
    (lambda c: c.update(dc={"averaging_time": 7000}), ["max_time", "averaging_time"]),
    (lambda c: c.update(shot_convergence={"steps_per_contact": [2, 12]}),
     ["shot_convergence.steps_per_contact[0]", "2", ">= 4"]),
    (lambda c: c.update(shot_convergence={"steps_per_contact": [12, 12]}),
     ["shot_convergence.steps_per_contact", "twice"]),
    (lambda c: c.update(shot_convergence={"steps_per_contact": [50, 1000]}),
     ["shot_convergence.reference_steps_per_contact", "800", "1000"]),
    (lambda c: c.update(shot_convergence={"repeats": 1}), ["shot_convergence.repeats", "1", ">= 3"]),
    (lambda c: c.update(shot_convergence={"angles": [0, 90]}), ["shot_convergence.angles[0]", "> 0"]),
    (lambda c: c.update(dc={"fluid_torque": "magnus"}), ["dc.fluid_torque", "'magnus'", "none, stokes"]),
    (lambda c: c.update(dc={"bed_variant": "stripes"}), ["dc.bed_variant", "'stripes'", "inherit, regular, random"]),
    (lambda c: c.update(studies={"fluid_torque": {"run": True}}),
     ["studies.fluid_torque.run = true", "main case (St100_Sh0.05) has no dc.hold_ups"]),
    (lambda c: (c.update(studies={"fluid_torque": {"run": True, "hold_ups": [0.02]}}),
                c["cases"][0].update(dc={"hold_ups": [0.012]})),
     ["studies.fluid_torque.hold_ups", "0.02", "0.012"]),
    (lambda c: (c.update(studies={"fluid_torque": {"run": True}}, dc={"fluid_torque": "stokes"}),
                c["cases"][0].update(dc={"hold_ups": [0.012]})),
     ["studies.fluid_torque.run = true", "dc.fluid_torque = none", "'stokes'"]),
    # saltpipe 0.2's spelling of the fluid-torque study: said in the new one
    (lambda c: c.update(studies={"fluid_torque": True, "fluid_torque_hold_ups": [0.012]}),
     ["studies.fluid_torque, studies.fluid_torque_hold_ups", "spelling of saltpipe 0.2",
      "studies.fluid_torque: {run: true, hold_ups: [0.012]}"]),
    (lambda c: (c.update(studies={"collisions": {"run": True}}, dc={"collisions": "binary"}),
                c["cases"][0].update(dc={"hold_ups": [0.012]})),
     ["studies.collisions.run = true", "dc.collisions = none", "'binary'"]),
    (lambda c: (c.update(studies={"collisions": {"run": True}}, dc={"mode": "uniform"}),
                c["cases"][0].update(dc={"hold_ups": [0.012]})),
     ["studies.collisions.run = true", "dc.collisions = binary", "not valid", "multirate"]),
    (lambda c: (c.update(studies={"random_bed": {"run": True, "hold_ups": [0.012]}},
                         bed={"variant": "random"}),
                c["cases"][0].update(dc={"hold_ups": [0.012]})),
     ["studies.random_bed.run = true", "already runs on a random bed", "dc.bed_variant = regular"]),
    (lambda c: (c.update(studies={"random_bed": {"run": True, "hold_ups": [0.012]}},
                         bed={"polydispersity": 0}),
                c["cases"][0].update(dc={"hold_ups": [0.012]})),
     ["studies.random_bed.run = true", "bed.polydispersity", "must be positive"]),
    (lambda c: c.update(studies={"threshold": {"bracket": [0.05, 0.031]}}),
     ["studies.threshold.bracket", "[0.05, 0.031]", "lower < upper"]),
    (lambda c: c.update(studies={"threshold": {"bracket": [0, 0.05]}}),
     ["studies.threshold.bracket[0]", "0", "> 0"]),
    (lambda c: c.update(studies={"threshold": {"bracket": [0.031]}}),
     ["studies.threshold.bracket", "at least 2"]),
    (lambda c: c.update(studies={"threshold": {"seeds": 4, "max_seeds": 3}}),
     ["studies.threshold.max_seeds", "3", "studies.threshold.seeds = 4"]),
    (lambda c: c.update(studies={"threshold": {"seeds": 1}}), ["studies.threshold.seeds", "1", ">= 2"]),
    (lambda c: c.update(studies={"threshold": {"tolerance": 0}}),
     ["studies.threshold.tolerance", "0", ">= 0.0001"]),
    (lambda c: c.update(studies={"threshold": {"case": {"St": 60, "Sh": 0.05}}}),
     ["studies.threshold.case", "St60_Sh0.05", "not one of the cases", "St100_Sh0.05"]),
    (lambda c: c.update(studies={"law_uncertainty": {"samples": 4}}, rebound={"source": "paper"}),
     ["studies.law_uncertainty.samples = 4", "needs rebound.source = fitted"]),
    (lambda c: c.update(studies={"law_uncertainty": {"samples": 30}}, rebound={"bootstrap": 20}),
     ["studies.law_uncertainty.samples = 30", "rebound.bootstrap = 20"]),
    (lambda c: c.update(studies={"law_uncertainty": {"samples": -1}}),
     ["studies.law_uncertainty.samples", "-1", ">= 0"]),
    (lambda c: c.update(studies={"law_uncertainty": 4}),
     ["studies.law_uncertainty", "expected a mapping of keys"]),
])
def test_bad_configs_are_rejected_with_the_key_the_value_and_what_is_allowed(change, expected):
    message = _error_after(change)
    for part in expected:
        assert part in message, message
    assert "Traceback" not in message


NAN, INF = float("nan"), float("inf")


@pytest.mark.parametrize("change, expected", [
    # every number must be finite: jsonschema's bounds let NaN through
    (lambda c: c.update(contact={"k_n": NAN}), ["contact.k_n = nan", "finite"]),
    (lambda c: c.update(impact_shots={"speed": NAN}), ["impact_shots.speed = nan", "finite"]),
    (lambda c: c.update(dc={"polydispersity": NAN}), ["dc.polydispersity = nan", "finite"]),
    (lambda c: c.update(dc={"checkpoint_interval": NAN}), ["dc.checkpoint_interval = nan", "finite"]),
    (lambda c: c.update(dc={"domain_length": INF}), ["dc.domain_length = inf", "finite"]),
    (lambda c: c["cases"][0].update(St=INF), ["cases[0].St = inf", "finite"]),
    (lambda c: c["cases"][0].update(St=NAN), ["cases[0].St = nan", "finite"]),
    (lambda c: c.update(rebound={"paper": {"a": INF}}), ["rebound.paper.a = inf", "finite"]),
    (lambda c: c.update(dc={"max_time": INF}), ["dc.max_time = inf", "finite"]),
    (lambda c: c.update(dc={"fluid_interval": NAN}), ["dc.fluid_interval = nan", "finite"]),
    (lambda c: c.update(dc={"block_time": INF}), ["dc.block_time = inf", "finite"]),
    (lambda c: c["cases"][0].update(dc={"hold_ups": [NAN]}), ["cases[0].dc.hold_ups[0] = nan", "finite"]),
    (lambda c: c["cases"][0].update(dc={"hold_ups": ["nan"]}), ["cases[0].dc.hold_ups[0] = nan", "finite"]),
    # and within the range its physics allows (the maximum's reason in the schema)
    (lambda c: c["cases"][0].update(St=1e300), ["cases[0].St = 1e+300", "<= 1e+06", "vacuum"]),
    (lambda c: c["cases"][0].update(dc={"hold_ups": [1e300]}), ["cases[0].dc.hold_ups[0]", "<= 1"]),
    (lambda c: c.update(dc={"grid_height": 1e300}), ["dc.grid_height", "<= 100000", "bins"]),
    (lambda c: c["cases"][0].update(dc={"hold_ups": [1e-4 * (1 + i) for i in range(10**4)]}),
     ["cases[0].dc.hold_ups", "10000 entries, more than the 500 allowed", "DC job"]),
])
def test_non_finite_and_out_of_range_numbers_are_rejected_before_any_job(change, expected):
    """In-process (no Snakemake subprocess): each gives one clear line naming the key."""
    message = _error_after(change)
    for part in expected:
        assert part in message, message
    assert message.count("\n  - ") == 1, message        # said once, not once per bound
    assert "Traceback" not in message


#: one mistake per line, each in one key of config/ci.yaml: (section, key, value, the words
#: the message must hold besides the key and the value)
ONE_KEY_MISTAKES = [
    ("impact_shots", "angles", [0, 10], "must be > 0"),
    ("impact_shots", "angles", [10, 95], "must be <= 90"),
    ("impact_shots", "angles", [], "at least 2"),
    ("impact_shots", "shots_per_angle", 0, "must be >= 2"),
    ("impact_shots", "shots_per_angle", 10**12, "must be <= 1e+07"),
    ("impact_shots", "speed", -1, "must be > 0"),
    ("impact_shots", "speed", 1e6, "must be <= 1000"),
    ("impact_shots", "steps_per_contact", 1, "must be >= 4"),
    ("impact_shots", "clearance", -1, "must be > 0"),
    ("impact_shots", "incoming_spin", INF, "finite"),
    ("impact_shots_sensitivity", "speeds", [5, 1e5], "must be <= 1000"),
    ("bed", "count", 2, "must be >= 3"),
    ("bed", "count", 10**9, "must be <= 1e+06"),
    ("bed", "polydispersity", 2, "must be <= 0.5"),
    ("bed", "variant", "hexagonal", "regular, random"),
    ("contact", "k_n", -1, "must be > 0"),
    ("contact", "k_n", 1e30, "must be <= 1e+12"),
    ("contact", "mu", -1, "must be >= 0"),
    ("rebound", "bootstrap", -1, "must be >= 2"),
    ("rebound", "fit_to", "e_z", "e_vec, e"),
    ("pt_analytic", "members", 10**9, "must be <= 100000"),
    ("pt_numeric", "tolerance", 0, "must be > 0"),
    ("pt_numeric", "tolerance", 2, "must be <= 0.1"),
    ("pt_numeric", "max_nodes", 1, "must be >= 100"),
    ("pt_numeric", "concentration_cap", 1.5, "must be < 1"),
    ("dc", "seed", -1, "must be >= 0"),
    ("dc", "seed", "abc", "expected an integer"),
    ("dc", "bin_height", 0, "must be > 0"),
    ("dc", "bin_height", 1e6, "must be <= 10"),
    ("dc", "fluid_interval", 1e6, "must be <= 100"),
    ("dc", "flight_step", -1, "must be > 0"),
    ("dc", "steps_per_contact", 0, "must be >= 5"),
    ("dc", "coupling", "three_way", "two_way, one_way"),
    ("dc", "freeze_speed", -1, "must be >= 0"),
    ("dc", "deposition_fraction", 2, "must be <= 1"),
    ("dc", "steady_tolerance", 0, "must be > 0"),
    ("dc", "fluid_origin", "middle", "top, centres"),
    ("figures", "dpi", 0, "must be >= 50"),
    ("figures", "dpi", 10**6, "must be <= 1200"),
    ("critical_shields", "count", 0, "must be >= 2"),
    ("trajectory", "samples", 1, "must be >= 3"),
    ("dc_convergence", "seeds", 0, "must be >= 2"),
    ("dc_extremes", "domain_length", 0, "must be >= 16"),
    ("verification", "lammps", "maybe", "true or false"),
    ("studies", "magnus", True, "unknown key"),
]


@pytest.mark.parametrize("section, key, value, words", ONE_KEY_MISTAKES,
                         ids=[f"{s}.{k}={v!r}"[:40] for s, k, v, _ in ONE_KEY_MISTAKES])
def test_a_mistake_in_one_key_is_named_with_its_value(section, key, value, words):
    config = copy.deepcopy(minimal())
    config.setdefault(section, {})[key] = value
    message = _error(config)
    assert f"{section}.{key}" in message and words in message, message
    assert "Traceback" not in message


def test_every_problem_is_reported_in_one_message():
    message = _error({**minimal(), "cases": [{"St": -1, "Sh": -2}], "bogus": 1})
    assert message.count("\n  - ") == 3


def test_rebound_law_source_selects_paper_or_fitted(tmp_path):
    config = validate({"rebound": {"source": "paper"}, **minimal()})
    assert rebound_law(config).source == "paper"
    fitted = validate(minimal())
    assert fitted["rebound"]["source"] == "fitted"
    with pytest.raises(ConfigError, match="law.nc"):
        rebound_law(fitted)


def test_schema_entries_carry_descriptions_with_units():
    def walk(schema, path):
        for key, sub in schema.get("properties", {}).items():
            assert "description" in sub, f"{path}{key} has no description"
            walk(sub, f"{path}{key}.")
        if "items" in schema:
            walk(schema["items"], path + "[].")
    walk(load_schema(), "")


@pytest.mark.parametrize("name", ["fluid_torque", "random_bed", "collisions"])
def test_a_switch_study_reruns_the_main_cases_grid_or_its_chosen_part(name):
    from saltpipe.config import SWITCH_STUDIES, switch_run_settings, switch_study

    config = copy.deepcopy(minimal())
    config["cases"].insert(0, {"St": 60, "Sh": 0.05, "dc": {"hold_ups": [1e-3]}})
    config["cases"][1]["dc"] = {"hold_ups": [3e-2, 1.2e-2, 1.6e-3]}
    config["studies"] = {name: {"run": True, "hold_ups": []}}
    runs = switch_study(validate(config), name)
    assert runs.case == "St100_Sh0.05" and runs.on     # figures.main_case, not cases[0]
    assert runs.hold_ups == (1.6e-3, 1.2e-2, 3e-2)     # the grid's order (its run indices)
    config["studies"][name]["hold_ups"] = ["3e-2", 1.6e-3]
    assert switch_study(validate(config), name).hold_ups == (1.6e-3, 3e-2)
    study = SWITCH_STUDIES[name]
    assert switch_run_settings(validate(config), name)[study.key] == study.value
    assert runs.arms[1] == study.value and runs.arms[0] in study.baseline + ("regular",)
    # the switched runs' own numerics: the collisions' taller fluid grid and its sparse
    # solve, nothing else's
    grid_height = validate(config)["dc"]["grid_height"]
    assert switch_run_settings(validate(config), name)["grid_height"] == (
        20000 if name == "collisions" else grid_height)
    assert switch_run_settings(validate(config), name)["fluid_solve"] == (
        "sparse" if name == "collisions" else "full")
    off = validate(minimal())
    assert off["studies"][name] == {"run": False, "hold_ups": [] if name != "random_bed"
                                    else [1.2e-2, 3.1e-2],
                                    **({"grid_height": 20000, "fluid_solve": "sparse"}
                                       if name == "collisions" else {})}
    assert not switch_study(off, name).on


def test_a_runs_seed_comes_from_its_own_identity():
    """config.run_seed: the same for any spelling of the hold-up, different across hold-ups,
    cases, replicates and dc.seed; the value is the documented hash, recomputed here."""
    import hashlib

    from saltpipe.config import run_seed

    expected = int.from_bytes(hashlib.sha256(b"11|St100_Sh0.05|M0.012|0").digest()[:8],
                              "little") >> 1
    assert run_seed(11, "St100_Sh0.05", 1.2e-2) == run_seed(11, "St100_Sh0.05", "0.012") == expected
    seeds = {run_seed(11, "St100_Sh0.05", 0.012), run_seed(11, "St100_Sh0.05", 0.019),
             run_seed(11, "St60_Sh0.05", 0.012), run_seed(12, "St100_Sh0.05", 0.012),
             run_seed(11, "St100_Sh0.05", 0.012, replicate=1)}
    assert len(seeds) == 5 and all(0 <= s < 2**63 for s in seeds)


def test_a_yaml_syntax_error_names_the_file_the_line_and_the_column(tmp_path):
    from saltpipe.config import load_config

    path = tmp_path / "broken.yaml"
    path.write_text("contact:\n  k_n: 1.0e+7\n  mu: [0.5\nbed: {}\n")
    with pytest.raises(ConfigError) as err:
        load_config(path)
    message = str(err.value)
    assert message.startswith(f"{path}:4:") and "not valid YAML" in message, message
    with pytest.raises(ConfigError, match="cannot be read"):
        load_config(tmp_path / "missing.yaml")
