"""The study sections of a config (dc_convergence, studies.*): their settings as the rules
and stages take them (the DC work-precision study's, the switch studies' runs, the
threshold study's case, the law-uncertainty study's samples) and their checks across
sections (*_problems, one line each, run by validate)."""
from __future__ import annotations

from dataclasses import dataclass

from ..grids import case_name, is_fold_grid, known_hold_ups, number_name
from ..params import DCError
from .settings import dc_options, dc_settings, main_case_entry


def dc_study_settings(config: dict) -> dict:
    """Resolved DC settings of the work-precision study (section dc_convergence): the main
    case's, with the study's domain length, averaging window and time limit."""
    study = config["dc_convergence"]
    return {**dc_settings(config, main_case_entry(config)),
            **{k: study[k] for k in ("domain_length", "averaging_time", "max_time")}}


def dc_study_problems(config: dict) -> list[str]:
    """The DC work-precision study's settings (dc_study_settings) and each value of its
    knobs checked as a DC run's (DCOptions.check): one line each."""
    if main_case_entry(config) is None:
        return []     # (reported above)
    base = dc_options(dc_study_settings(config))
    problems = []
    try:
        base.check()
    except DCError as err:
        problems.append(f"dc_convergence: {err}")
    for knob, values in config["dc_convergence"]["knobs"].items():
        if knob == "seeds":
            continue
        for v in values:
            try:
                base.with_knob(knob, v).check()
            except DCError as err:
                problems.append(f"dc_convergence.knobs.{knob} = {v!r}: {err}")
    return problems


@dataclass(frozen=True)
class SwitchStudy:
    """A study that re-runs the main case's DC grid (or its part: studies.<name>.hold_ups)
    with one DC setting switched, dc.<key> = value, beside the grid's own runs (the
    baseline arm, not re-run: the grid must have dc.<key> in `baseline`), with the grid's
    seeds. `label` names the baseline arm in the study's dataset (None: the grid's value)."""
    name: str
    key: str
    value: str
    baseline: tuple[str, ...]
    label: str | None = None
    #: numerical dc settings the study's section sets for its switched runs only (not
    #: physics: a grid's height changes no result where no particle reaches it, a fluid
    #: solve the same solution to round-off)
    numerics: tuple[str, ...] = ()


#: the switch studies, by name (studies.<name>: {run, hold_ups})
SWITCH_STUDIES = {
    "fluid_torque": SwitchStudy("fluid_torque", "fluid_torque", "stokes", ("none",)),
    "random_bed": SwitchStudy("random_bed", "bed_variant", "random", ("inherit", "regular"),
                              label="regular"),
    # (collisions knock particles far above the layer: the fluid grid of the switched runs
    # reaches studies.collisions.grid_height, the grid runs' stays dc.grid_height, and is
    # solved by studies.collisions.fluid_solve)
    "collisions": SwitchStudy("collisions", "collisions", "binary", ("none",),
                              numerics=("grid_height", "fluid_solve")),
}


@dataclass(frozen=True)
class SwitchRuns:
    """The runs of one switch study in a config: its case (None: the main case is not one
    of the cases), its hold-ups in the grid's order, and whether the build makes it."""
    study: SwitchStudy
    case: str | None
    hold_ups: tuple[float, ...]
    on: bool
    #: the dc settings of the switched runs that differ from the grid's: {key: value} and
    #: the study's numerics
    switched: dict

    @property
    def arms(self) -> tuple[str, str]:
        """The arms' labels: the baseline's (the grid's value), the switched value."""
        return (self.study.label or self.study.baseline[0], self.study.value)


def switch_study(config: dict, name: str) -> SwitchRuns:
    """The runs of the switch study `name` (SWITCH_STUDIES): the main case's DC grid, or
    the hold-ups of studies.<name>.hold_ups in it (empty: the whole grid)."""
    study = SWITCH_STUDIES[name]
    settings = config.get("studies", {}).get(name, {})
    entry = main_case_entry(config)
    grid = sorted(known_hold_ups(entry or {}))
    chosen = {number_name(m) for m in settings.get("hold_ups", [])}
    hold_ups = tuple(m for m in grid if not chosen or number_name(m) in chosen)
    case = None if entry is None else case_name(entry["St"], entry["Sh"])
    switched = {study.key: study.value, **{k: settings[k] for k in study.numerics if k in settings}}
    return SwitchRuns(study, case, hold_ups, bool(settings.get("run", False)) and bool(hold_ups),
                      switched)


def switch_run_settings(config: dict, name: str) -> dict:
    """The resolved DC settings of the switch study's runs: the main case's, switched."""
    return {**dc_settings(config, main_case_entry(config)), **switch_study(config, name).switched}


def switch_study_problems(config: dict) -> list[str]:
    """Each switch study that runs: the main case's grid known before any job and holding
    the study's hold-ups, the grid's own runs its baseline arm, its switched runs valid:
    one line each."""
    problems = []
    for name, study in SWITCH_STUDIES.items():
        settings = config.get("studies", {}).get(name, {})
        if not settings.get("run", False):
            continue
        key = f"studies.{name}"
        entry = main_case_entry(config)
        if entry is None:
            continue     # (said once, for figures.main_case)
        main = case_name(entry["St"], entry["Sh"])
        grid = [number_name(m) for m in known_hold_ups(entry)]
        if is_fold_grid(entry.get("dc", {}).get("hold_ups")):
            problems.append(f"{key}.run = true: the main case ({main}) has its DC grid as "
                            "fold_fractions, known only once its PT has run; a study re-runs a "
                            "grid known before any job: give the main case's hold_ups as a list "
                            "or as from/to/count")
            continue
        if not grid:
            problems.append(f"{key}.run = true: the main case ({main}) has no dc.hold_ups to re-run")
        for m in settings.get("hold_ups", []):
            if grid and number_name(m) not in grid:
                problems.append(f"{key}.hold_ups: {m!r} is not one of the main case's dc.hold_ups "
                                f"({', '.join(grid)}); the study compares with the grid's own run")
        own = dc_settings(config, entry)
        if own.get(study.key) not in study.baseline:
            problems.append(f"{key}.run = true: needs dc.{study.key} = {' or '.join(study.baseline)} "
                            f"for {main} (the study's {study.label or study.baseline[0]} arm is the "
                            f"DC grid's own runs), not {own.get(study.key)!r}")
        elif study.key == "bed_variant" and own.get(study.key) == "inherit" \
                and config["bed"]["variant"] == "random":
            problems.append(f"{key}.run = true: the DC grid already runs on a random bed "
                            "(bed.variant = random, dc.bed_variant = inherit); set "
                            "dc.bed_variant = regular for the grid")
        if study.key == "bed_variant" and not config["bed"]["polydispersity"] > 0:
            problems.append(f"{key}.run = true: the random bed takes bed.polydispersity, "
                            f"{config['bed']['polydispersity']!r}: must be positive, or the "
                            "random bed is the regular one")
        try:
            dc_options(switch_run_settings(config, name)).check()
        except DCError as err:
            text = str(err)
            for numeric in study.numerics:   # (a setting of the study's own section)
                if numeric in settings:
                    text = text.replace(f"dc.{numeric} =", f"{key}.{numeric} =")
            problems.append(f"{key}.run = true: the switched runs (dc.{study.key} = "
                            f"{study.value}) are not valid: {text}")
    return problems


def threshold_study(config: dict) -> tuple[dict | None, dict]:
    """The threshold study's case entry (studies.threshold.case, else figures.main_case;
    None if it is not one of the cases) and its settings (studies.threshold, with the
    case's dc.deposition_fraction). (studies.threshold.run says whether the default build
    makes it.)"""
    study = dict(config.get("studies", {}).get("threshold", {}))
    chosen = study.get("case") or config["figures"]["main_case"]
    name = case_name(chosen["St"], chosen["Sh"])
    entry = next((e for e in config["cases"] if case_name(e["St"], e["Sh"]) == name), None)
    if entry is not None:
        study["deposition_fraction"] = float(dc_settings(config, entry)["deposition_fraction"])
    return entry, study


def threshold_study_problems(config: dict) -> list[str]:
    """studies.threshold: its bracket ordered, max_seeds at least seeds, its case one of
    the cases: one line each."""
    study = config.get("studies", {}).get("threshold", {})
    problems = []
    lower, upper = study["bracket"]
    if not lower < upper:
        problems.append(f"studies.threshold.bracket = {study['bracket']!r}: must be [lower, upper] "
                        "with lower < upper (hold-ups bracketing the onset of deposition)")
    if study["max_seeds"] < study["seeds"]:
        problems.append(f"studies.threshold.max_seeds = {study['max_seeds']!r}: must be >= "
                        f"studies.threshold.seeds = {study['seeds']!r}")
    entry, _ = threshold_study(config)
    if entry is None and study.get("case"):    # (a bad figures.main_case is said above)
        problems.append(f"studies.threshold.case = {case_name(study['case']['St'], study['case']['Sh'])}"
                        ": not one of the cases "
                        f"({', '.join(case_name(e['St'], e['Sh']) for e in config['cases'])})")
    return problems


def law_uncertainty_samples(config: dict) -> int:
    """The bootstrap samples the law-uncertainty study solves (studies.law_uncertainty.
    samples): 0 when it is off."""
    return int(config.get("studies", {}).get("law_uncertainty", {}).get("samples", 0))


def law_uncertainty_problems(config: dict) -> list[str]:
    """studies.law_uncertainty.samples (when not 0): the fitted law's bootstrap samples,
    so rebound.source = fitted and no more than rebound.bootstrap: one line each."""
    samples = law_uncertainty_samples(config)
    if samples == 0:
        return []
    problems = []
    key = f"studies.law_uncertainty.samples = {samples}"
    if config["rebound"]["source"] != "fitted":
        problems.append(f"{key}: needs rebound.source = fitted (the samples are the fitted "
                        f"law's bootstrap; with the paper's law there is none to carry through "
                        f"the PT); set samples to 0 or rebound.source to fitted")
    if samples > int(config["rebound"]["bootstrap"]):
        problems.append(f"{key}: more than the rebound.bootstrap = {config['rebound']['bootstrap']} "
                        "samples law.nc holds")
    return problems
