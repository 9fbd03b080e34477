"""Configs that passed the dry run and failed, or gave another result, once run (issue 29,
class 2): each class of tests/config_cases.py refused before any job with a message naming
the key (or, for an integral float, read as the integer), a few through `snakemake -n` as a
user runs it; the DC memory estimate against a hand count; every config snippet of the
README and docs/ validated."""
import copy
import math
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import config_cases
from saltpipe.config import ConfigError, validate
from saltpipe.params import DC_WORDS, DCOptions, dc_memory_bytes

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))
CASES = [(name, case) for name, cases in config_cases.CLASSES.items() for case in cases]


@pytest.mark.parametrize("name, case", CASES, ids=[f"{n}: {c[0]}" for n, c in CASES])
def test_each_case_is_refused_naming_the_key_or_read_as_an_integer(name, case):
    handled, message = config_cases.outcome(case, coerced=name == config_cases.INTEGERS)
    assert handled, message


def test_an_integral_float_becomes_the_int_everywhere_the_schema_says_integer():
    config = validate(config_cases.edited(config_cases.base_config(), {
        "critical_shields.count": 12.0, "cases[1].dc.hold_ups": {"from": 1e-3, "to": 1e-2,
                                                                  "count": 3.0}}))
    assert type(config["critical_shields"]["count"]) is int
    assert config["cases"][1]["dc"]["hold_ups"] == [1e-3, 3.2e-3, 1e-2]   # (10^-2.5: 3.16e-3)


@pytest.mark.parametrize("edits, keys", [
    ({"dc.bin_height": 1e-9, "cases[1].dc.hold_ups": [1e-7]},
     ["dc.bin_height", "cases[1].dc.hold_ups: M = 1e-07 is below half"]),
    ({"impact_shots.angles": [2, 5, 10, 10, 90]}, ["impact_shots.angles[3]"]),
])
def test_the_dry_run_refuses_before_any_job_naming_the_key(tmp_path, edits, keys):
    config = config_cases.edited(config_cases.base_config(), edits)
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    run = subprocess.run([SNAKEMAKE, "-n", "-s", str(ROOT / "Snakefile"), "--directory",
                          str(tmp_path), "--cores", "1", "--configfile", str(path)],
                         capture_output=True, text=True, timeout=300,
                         env={**os.environ, "NUMBA_NUM_THREADS": "1"})
    assert run.returncode != 0
    assert all(key in run.stderr for key in keys), run.stderr
    assert "Traceback" not in run.stderr + run.stdout


# --- the memory estimate -------------------------------------------------------------
def test_the_memory_estimate_counts_the_words_by_hand():
    """N = 100 particles (records: max(1024, 6400) rows), 100 / 0.5 = 200 bins, 1000 / 0.5 =
    2000 time-series rows and 1000 / 100 = 10 blocks: 8 (38 x 100 + 22 x 6400 + 15 x 200 +
    5 x 2000 + 7 x 10) = 8 x 157670 bytes; a collision log adds 7 words per record row."""
    opts = DCOptions(grid_height=100.0, bin_height=0.5, max_time=1000.0, fluid_interval=0.5,
                     block_time=100.0)
    assert dc_memory_bytes(100, opts) == 8 * 157670
    colliding = DCOptions(grid_height=100.0, bin_height=0.5, max_time=1000.0,
                          fluid_interval=0.5, block_time=100.0, collisions="binary")
    assert dc_memory_bytes(100, colliding) == 8 * (157670 + 7 * 6400)


def test_the_memory_estimate_of_the_issues_grid_exceeds_its_first_array():
    """dc.bin_height = 1e-9 under a 2000 d grid: U alone, 2e12 + 1 doubles, is the 14.6 TiB
    numpy could not allocate (issue 29); the estimate holds 15 such arrays."""
    opts = DCOptions(bin_height=1e-9, grid_height=2000.0)
    first = (2000 / 1e-9 + 1) * 8
    assert first / 2**40 == pytest.approx(14.55, abs=0.01)
    assert dc_memory_bytes(100, opts) >= 15 * (first - 8)


def test_the_words_are_the_kernels_layout_and_a_state_holds_them():
    from saltpipe.dc import collisions, layout, run
    from saltpipe.dem.bed import make_bed
    from saltpipe.params import Flow

    assert DC_WORDS["record"] == layout.N_JUMP + layout.N_BOUNCE
    assert DC_WORDS["particle"] == 2 + 2 + 1 + 1 + 1 + 1 + 8 + 1 + layout.N_BOOK + layout.N_FLAGS + 1
    assert DC_WORDS["collision"] == collisions.N_LOG
    assert DC_WORDS["series"] == layout.N_SERIES and DC_WORDS["block"] == layout.N_ACC + 1
    opts = DCOptions(domain_length=1024.0, grid_height=300.0, bin_height=0.5)
    state = run.initial_state(0.05, Flow(St=100.0, Sh=0.05), opts, make_bed("regular", 64), 3)
    n, bins = len(state.radius), math.ceil(300 / 0.5)
    held = sum(getattr(state, name).nbytes for name in run.STATE_ARRAYS)
    # (the estimate's fluid words, 15 a bin, include the solve's 5 work arrays)
    lower = 8 * (DC_WORDS["particle"] * n + DC_WORDS["record"] * max(1024, 64 * n) + 10 * bins)
    assert lower <= held <= lower + 1024


# --- the snippets of the docs ----------------------------------------------------------
#: the marker on the line before a ```yaml block: each line a case's entry, or a bad example
SNIPPET_MARK = re.compile(r"<!-- config snippet: (each line a case's entry|invalid) -->\s*$")
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def _snippets():
    for path in DOCS:
        lines = path.read_text().splitlines()
        for i, line in enumerate(lines):
            if line.strip() == "```yaml":
                end = lines.index("```", i + 1)
                mark = SNIPPET_MARK.search(lines[i - 1]) if i else None
                yield (f"{path.name}:{i + 1}", "\n".join(lines[i + 1:end]),
                       mark.group(1) if mark else None)


SNIPPETS = list(_snippets())


def _merged(base: dict, part: dict) -> dict:
    """base with a snippet's sections merged in: a mapping key by key, the cases appended."""
    config = copy.deepcopy(base)
    for key, value in part.items():
        if key == "cases":
            config["cases"] = config["cases"] + value
        elif isinstance(value, dict) and isinstance(config.get(key), dict):
            config[key] = _merged(config[key], value)
        else:
            config[key] = value
    return config


def _validated(part: dict) -> dict:
    """part merged into config/config.yaml (the config the docs describe), validated."""
    from saltpipe import analytic_critical_shields
    from saltpipe.config import read_yaml

    base = read_yaml(ROOT / "config" / "config.yaml")
    return validate(_merged(base, part), analytic_critical_shields)


def test_the_docs_have_config_snippets():
    assert len(SNIPPETS) >= 5 and any(kind for _, _, kind in SNIPPETS)


@pytest.mark.parametrize("where, text, kind", SNIPPETS, ids=[s[0] for s in SNIPPETS])
def test_each_config_snippet_of_the_docs_validates(where, text, kind):
    """A snippet merged into config/config.yaml validates (a case's entry: a case St = 200,
    Sh = 0.04 with it; a block marked invalid must not)."""
    if kind == "each line a case's entry":
        for line in filter(str.strip, text.splitlines()):
            _validated({"cases": [{"St": 200, "Sh": 0.04, **yaml.safe_load(line)}]})
    elif kind == "invalid":
        with pytest.raises(ConfigError):
            _validated(yaml.safe_load(text))
    else:
        _validated(yaml.safe_load(text))


def test_a_case_may_set_dc_collisions_as_the_users_guide_says():
    config = _validated({"cases": [{"St": 200, "Sh": 0.04,
                                    "dc": {"hold_ups": [1e-3], "collisions": "count"}}]})
    assert config["cases"][-1]["dc"]["collisions"] == "count"


# --- a fluid grid below the jumps: a warning when the DC job starts --------------------
def test_the_grid_warning_compares_with_twice_the_highest_analytical_jump():
    """The highest jump is the family's M = 0 end on its high-w branch, w_hi: with the
    linear drag C = 18 / St of the vertical motion, y' = w e^(-Ct) - (1 - e^(-Ct)) / C,
    its apex is H = w / C - ln(1 + C w) / C^2 (146.6 d at St = 100, Sh = 0.05)."""
    from saltpipe.config import paper_rebound_law, section_defaults
    from saltpipe.params import Flow
    from saltpipe.pt.analytic import critical_shields, family_ends
    from saltpipe.stages.dc import grid_warning

    law = paper_rebound_law(section_defaults())
    w = family_ends(Flow(St=100.0, Sh=0.05), law, critical_shields(100.0, law).rebound_vy)[1]
    C = 18 / 100.0
    highest = w / C - math.log(1 + C * w) / C**2
    warning = grid_warning(100.0, 0.05, 1.0)
    assert warning and "dc.grid_height = 1 is below twice" in warning
    assert float(re.search(r"\((\S+) d at M -> 0", warning).group(1)) == pytest.approx(
        highest, rel=1e-3)
    assert grid_warning(100.0, 0.05, 2.001 * highest) is None
    assert grid_warning(100.0, 0.05, 1.999 * highest) is not None
    assert grid_warning(20.0, 0.1, 1.0) is None        # (below the threshold: no PT)


def test_a_dc_job_with_a_low_grid_warns_when_it_starts(monkeypatch, caplog):
    from saltpipe.stages import dc as stage
    from saltpipe.targets import dc_run_config

    class Started(Exception):
        pass

    def started(*args, **kwargs):
        raise Started

    config = validate(config_cases.edited(config_cases.base_config(), {"dc.grid_height": 1}))
    monkeypatch.setattr(stage, "simulate_with_checkpoints", started)
    with caplog.at_level("WARNING", logger="saltpipe"), pytest.raises(Started):
        stage.dc_run(dc_run_config(config, "St100_Sh0.05", "0.012"), "unused.nc")
    assert any("dc.grid_height = 1 is below twice" in r.getMessage() for r in caplog.records)


# --- the particle count nearest the target ----------------------------------------------
def test_the_paper_grids_runs_simulate_the_hold_up_nearest_their_target():
    """config/config.yaml's main-case runs: with each run's own seed and diameter draws, the
    count nearest the target is never further from it than the expected count's (which
    simulated 1.354e-3 for 1.6e-3, -15.4 %, issue 29), and within one particle of it."""
    from saltpipe.config import case_name, dc_options, dc_settings, read_yaml, run_seed
    from saltpipe.dc import run
    from saltpipe.grids import known_hold_ups

    config = validate(read_yaml(ROOT / "config" / "config.yaml"))
    entry = config["cases"][0]
    opts = dc_options(dc_settings(config, entry))
    name = case_name(entry["St"], entry["Sh"])
    one = math.pi / 6 * 1.1**3 / opts.domain_length          # (the largest particle's)
    for M in known_hold_ups(entry):
        seed = run_seed(int(config["dc"]["seed"]), name, M)
        d = run.particle_diameters(M, opts, seed)
        realised = math.pi / 6 * float(np.sum(d**3)) / opts.domain_length
        p = opts.polydispersity
        drawn = np.random.default_rng(seed).uniform(1 - p, 1 + p, run.particle_count(M, opts))
        expected = math.pi / 6 * float(np.sum(drawn**3)) / opts.domain_length
        assert np.array_equal(d, np.random.default_rng(seed).uniform(1 - p, 1 + p, d.size))
        assert abs(realised - M) <= abs(expected - M) + 1e-15
        assert abs(realised - M) <= one / 2
        if M == 1.6e-3:
            assert (expected - M) / M == pytest.approx(-0.154, abs=1e-3)
            assert abs(realised - M) / M < 0.03
