"""Configuration: YAML -> validated dict -> parameter dataclasses.

The schema (config/schema.yaml, shipped in the package as saltpipe/schema.yaml) gives
every key its type, range, default and units. :func:`validate` is used by the Snakefile
and by anyone calling saltpipe outside Snakemake, so both see the same rules and the same
messages: a bad config raises :class:`ConfigError` whose text names each offending key,
its value and what is allowed.

Over 500 lines: the checks across sections (each a few lines, kept beside the validation
that runs them) and the tables of the studies that the checks read.
"""
from __future__ import annotations

import copy
import hashlib
import math
from dataclasses import dataclass, fields
from importlib import resources
from pathlib import Path

import yaml

from .grids import (case_name, expand_sweep, hold_up_problems, is_fold_grid, known_hold_ups,
                    number_name, run_name, sweep_problems)
from .params import SAFE_LOADER
from .params import (AnalyticFamilyOptions, AuditBounds, BedOptions, ContactLaw, DCError,
                     DCOptions, Flow, NumericOptions, ReboundLaw, ShotOptions, particle_count)


class ConfigError(ValueError):
    """A configuration that does not satisfy the schema; the message is for the user."""


def load_schema() -> dict:
    with resources.files("saltpipe").joinpath("schema.yaml").open() as fh:
        return yaml.load(fh, Loader=SAFE_LOADER)


def run_seed(base_seed: int, case: str, hold_up, replicate: int = 0) -> int:
    """The seed of one DC run from its own identity: a stable hash (SHA-256) of dc.seed,
    the case name, the hold-up's canonical name and a replicate index (multi-seed
    studies), so that adding or inserting a hold-up leaves every other run's seed (and
    result) as it was. In [0, 2**63)."""
    text = f"{int(base_seed)}|{case}|{run_name(hold_up)}|{int(replicate)}"
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "little") >> 1


def pt_case_entry(case: "Case") -> dict:
    """A case's resolved settings as the PT rules take them: without its DC grid, which
    their outputs do not depend on (adding a hold-up re-runs no PT job)."""
    return {k: v for k, v in case.config.items() if k != "dc"}


def _coerce_numbers(value, schema: dict):
    """Read numbers that YAML left as strings (PyYAML takes 1e-4, without a dot, for a
    string) wherever the schema expects a number."""
    kind = schema.get("type")
    if isinstance(value, str) and kind == "boolean" and value.lower() in ("true", "false"):
        return value.lower() == "true"   # snakemake --config 'figures={with_dc: false}'
    if isinstance(value, str) and kind in ("number", "integer"):
        try:
            number = float(value)
        except ValueError:
            return value
        return int(number) if kind == "integer" and number.is_integer() else number
    if isinstance(value, dict) and "properties" in schema:
        props = schema["properties"]
        return {k: _coerce_numbers(v, props.get(k, {})) for k, v in value.items()}
    if isinstance(value, list) and "items" in schema:
        return [_coerce_numbers(v, schema["items"]) for v in value]
    return value


def _non_finite(value, path=()):
    """Key paths and values of every NaN or infinite number in a config (jsonschema's
    bounds do not reject NaN, and YAML spells them .nan, .inf)."""
    if isinstance(value, float) and not math.isfinite(value):
        yield path, value
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from _non_finite(v, (*path, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _non_finite(v, (*path, i))


def _fill_defaults(value, schema: dict):
    if isinstance(value, dict) and "properties" in schema:
        for key, sub in schema["properties"].items():
            if key not in value and "default" in sub:
                value[key] = copy.deepcopy(sub["default"])
            if key in value:
                _fill_defaults(value[key], sub)
    elif isinstance(value, list) and "items" in schema:
        for item in value:
            _fill_defaults(item, schema["items"])
    return value


def _key_path(path) -> str:
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text or "<top level>"


_TYPE_WORDS = {"number": "a number", "integer": "an integer", "object": "a mapping of keys",
               "array": "a list", "string": "a string", "boolean": "true or false"}


_BOUND_WORDS = {"exclusiveMinimum": ">", "minimum": ">=", "exclusiveMaximum": "<", "maximum": "<="}


def _describe(error) -> str:
    """One line for a jsonschema.ValidationError."""
    where = _key_path(error.absolute_path)
    value = error.instance
    kind, limit = error.validator, error.validator_value
    if kind == "additionalProperties":
        allowed = list(error.schema.get("properties", {}))
        extra = sorted(set(value) - set(allowed))
        prefix = "" if where == "<top level>" else where + "."
        return "; ".join(f"{prefix}{k}: unknown key (allowed keys: {', '.join(allowed)})"
                         for k in extra)
    if kind == "required":
        missing = [k for k in limit if k not in value]
        return f"{where}: missing required key {', '.join(missing)}"
    if kind == "type":
        what = f"expected {_TYPE_WORDS.get(limit, limit)}"
    elif kind == "enum":
        what = "allowed values: " + ", ".join(map(str, limit))
    elif kind in _BOUND_WORDS:
        what = f"must be {_BOUND_WORDS[kind]} {limit:g}"
    elif kind == "minItems":
        what = f"needs at least {limit} entries"
    elif kind == "maxItems":
        what = f"has {len(value)} entries, more than the {limit} allowed"
        value = f"[{len(value)} entries]"
    elif kind == "uniqueItems":
        what = "a value appears twice"
    else:
        what = error.message
    description = error.schema.get("description")
    hint = f" ({description})" if description else ""
    return f"{where} = {value!r}: {what}{hint}"


def _cross_checks(config: dict) -> list[str]:
    problems = []
    names = {}
    for i, case in enumerate(config["cases"]):
        name = case_name(case["St"], case["Sh"])
        if name in names:
            problems.append(f"cases[{i}] = {name}: the same case as cases[{names[name]}]")
        names.setdefault(name, i)
    cs = config["critical_shields"]
    if not cs["St_min"] < cs["St_max"]:
        problems.append(f"critical_shields.St_min = {cs['St_min']!r}: must be below "
                        f"critical_shields.St_max = {cs['St_max']!r}")
    if not cs["curves_rebound_vy_min"] < cs["curves_rebound_vy_max"]:
        problems.append(f"critical_shields.curves_rebound_vy_min = {cs['curves_rebound_vy_min']!r}: "
                        f"must be below curves_rebound_vy_max = {cs['curves_rebound_vy_max']!r}")
    conv = config["shot_convergence"]
    if conv["reference_steps_per_contact"] <= max(conv["steps_per_contact"]):
        problems.append(f"shot_convergence.reference_steps_per_contact = "
                        f"{conv['reference_steps_per_contact']!r}: must be above every "
                        f"shot_convergence.steps_per_contact (largest {max(conv['steps_per_contact'])})")
    figures = config["figures"]
    figures.setdefault("main_case", {k: config["cases"][0][k] for k in ("St", "Sh")})
    figures.setdefault("fig14_cases", _default_fig14_cases(config))
    config["dc_check"].setdefault("run", "sweep" in config)
    for key, entries in (("figures.main_case", [figures["main_case"]]),
                         ("figures.fig14_cases", figures["fig14_cases"])):
        for entry in entries:
            name = case_name(entry["St"], entry["Sh"])
            if name not in names:
                problems.append(f"{key} = {name}: not one of the cases ({', '.join(names)})")
    for i, entry in enumerate(config["cases"]):
        grid = [number_name(m) for m in known_hold_ups(entry)]
        if len(set(grid)) != len(grid):
            problems.append(f"cases[{i}].dc.hold_ups = {entry['dc']['hold_ups']!r}: a hold-up appears twice")
        problems += fit_problems(f"cases[{i}]", entry, dc_settings(config, entry),
                                 known_hold_ups(entry))
    top_level = None
    try:   # the run's own checks, with the key paths of the config
        dc_options(config["dc"]).check()
    except DCError as err:
        top_level = str(err)
        problems.append(top_level)
    for i, entry in enumerate(config["cases"]):
        if set(entry.get("dc", {})) - {"hold_ups"}:   # the case overrides some settings
            try:
                dc_options(dc_settings(config, entry)).check()
            except DCError as err:
                if str(err) != top_level:      # (the top-level problem is said once)
                    problems.append(f"cases[{i}].dc: {err}")
    problems += _dc_study_checks(config)
    problems += _switch_study_checks(config)
    problems += _threshold_study_checks(config)
    problems += _law_uncertainty_study_checks(config)
    try:   # (the law's own check: a - b = a_y - b_y)
        paper_rebound_law(config)
    except ValueError as err:
        problems.append(f"rebound.paper: {err}")
    return problems


def validate(config: dict, critical_shields=None) -> dict:
    """Return a validated copy of config with its defaults filled in and its sweep section
    expanded into cases (grids.expand_sweep).

    Numbers written as strings are read as numbers first. Raises ConfigError listing
    every problem, one line each, if the config breaks the schema.
    critical_shields(St, law) -> Sh_c: the transport threshold that resolves a sweep given
    by Sh_over_critical, called with the paper's law (rebound.paper): the analytical PT's
    (saltpipe.load_config and the workflow give pt.analytic's; this module imports no
    solver). Without it such a sweep is an error.
    """
    import jsonschema   # (here: only the validation needs it)

    schema = load_schema()
    checked = _coerce_numbers(copy.deepcopy(dict(config)), schema)
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(checked), key=lambda e: list(map(str, e.absolute_path)))
    non_finite = list(_non_finite(checked))
    flagged = {tuple(where) for where, _ in non_finite}
    problems = [f"{_key_path(where)} = {value!r}: must be a finite number"
                for where, value in non_finite]
    # (a NaN also breaks every bound: say it once, as not finite; a list that is too long
    # is said once, not once per entry)
    too_long = [tuple(e.absolute_path) for e in errors if e.validator == "maxItems"]
    problems += [_describe(e) for e in errors if tuple(e.absolute_path) not in flagged
                 and not any(tuple(e.absolute_path)[:len(p)] == p and len(e.absolute_path) > len(p)
                             for p in too_long)]
    problems += _old_study_spelling(checked)
    problems += _grid_form_problems(checked)
    if not problems:
        _fill_defaults(checked, schema)
        problems = expand_sweep(checked, _paper_threshold(checked, critical_shields))
        if not problems and not checked.get("cases"):
            problems = ["cases: none given (give cases, a sweep section, or both)"]
        if not problems:
            problems = _cross_checks(checked)
    if problems:
        raise ConfigError("invalid configuration:\n" + "\n".join(f"  - {p}" for p in problems))
    return checked


def _paper_threshold(config: dict, critical_shields):
    """St -> critical_shields(St, the paper's law), or None (no function, or no valid law:
    the cross checks say why)."""
    if critical_shields is None:
        return None
    try:
        law = paper_rebound_law(config)
    except ValueError:
        return lambda St: float("nan")
    return lambda St: critical_shields(St, law)


def _grid_form_problems(config: dict) -> list[str]:
    """The forms of every case's and the sweep's dc.hold_ups and the sweep's Sh (the schema
    takes a list or a mapping; grids.hold_up_problems says what is wrong with either)."""
    problems = []
    cases = config.get("cases")
    if isinstance(cases, list):
        for i, entry in enumerate(cases):
            if isinstance(entry, dict) and "hold_ups" in entry.get("dc", {}):
                problems += hold_up_problems(f"cases[{i}].dc.hold_ups", entry["dc"]["hold_ups"])
    if isinstance(config.get("sweep"), dict):
        problems += sweep_problems(config["sweep"])
    return problems


def _old_study_spelling(config: dict) -> list[str]:
    """saltpipe 0.2's studies.fluid_torque (a boolean) and studies.fluid_torque_hold_ups,
    said in the new spelling (each switch study is a section {run, hold_ups})."""
    studies = config.get("studies")
    if not isinstance(studies, dict):
        return []
    old = [k for k in ("fluid_torque", "fluid_torque_hold_ups")
           if k in studies and (k != "fluid_torque" or isinstance(studies[k], bool))]
    if not old:
        return []
    run = studies.get("fluid_torque", False)
    return [f"studies.{', studies.'.join(old)}: the spelling of saltpipe 0.2; write "
            f"studies.fluid_torque: {{run: {str(run).lower() if isinstance(run, bool) else 'true'}, "
            f"hold_ups: {studies.get('fluid_torque_hold_ups', [])!r}}}"]


def section_defaults() -> dict:
    """Every section of the schema with its defaults (no cases): the settings of a stage
    run outside a config, e.g. the LAMMPS cross-check's command line."""
    return _fill_defaults({}, load_schema())


def read_yaml(path):
    """The YAML document of a file; ConfigError naming the file, the line and the column
    of a syntax error (PyYAML's marks count from 0)."""
    path = Path(path)
    try:
        with path.open() as fh:
            return yaml.safe_load(fh)
    except OSError as err:
        raise ConfigError(f"{path}: cannot be read ({err.strerror})") from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark is not None else str(path)
        problem = getattr(err, "problem", None) or str(err)
        context = getattr(err, "context", None)
        raise ConfigError(f"{where}: not valid YAML: {problem}"
                          + (f" ({context})" if context else "")) from None


def load_config(path, critical_shields=None) -> dict:
    """Read a YAML config file and validate it (critical_shields: as validate's;
    saltpipe.load_config gives the analytical PT's)."""
    path = Path(path)
    raw = read_yaml(path)
    if not isinstance(raw, dict):
        raise ConfigError(f"{path}: expected a mapping of keys at the top level")
    return validate(raw, critical_shields)


@dataclass(frozen=True)
class Case:
    """One (St, Sh) case of a validated config and its per-stage settings."""

    name: str
    flow: Flow
    analytic: AnalyticFamilyOptions
    config: dict

    def numeric(self):
        """NumericOptions of this case's numerical PT (from its resolved pt_numeric)."""
        return numeric_options(self.config["pt_numeric"])


_CASTS = {"float": float, "int": int, "str": str}


def options(cls, settings: dict):
    """The one way a config section becomes a parameter dataclass: every field of cls that
    the section sets, cast to the field's type; fields it leaves out keep their defaults
    (the schema's)."""
    def cast(f):
        return _CASTS.get(f.type if isinstance(f.type, str) else f.type.__name__, lambda v: v)

    return cls(**{f.name: cast(f)(settings[f.name]) for f in fields(cls) if f.name in settings})


def numeric_options(n: dict) -> NumericOptions:
    """NumericOptions from a (resolved) pt_numeric section."""
    return options(NumericOptions, n)


def make_case(entry: dict, analytic_defaults: dict, numeric_defaults: dict | None = None) -> Case:
    """One case from its config entry; per-stage keys it leaves out come from the
    top-level defaults. Case.config is the entry with every setting resolved."""
    analytic = {**analytic_defaults, **entry.get("pt_analytic", {})}
    numeric = {**(numeric_defaults or {}), **entry.get("pt_numeric", {})}
    return Case(
        name=case_name(entry["St"], entry["Sh"]),
        flow=Flow(St=float(entry["St"]), Sh=float(entry["Sh"])),
        analytic=options(AnalyticFamilyOptions, analytic),
        config={**entry, "pt_analytic": analytic, "pt_numeric": numeric},
    )


def cases(config: dict) -> list[Case]:
    """The cases of a validated config, each with its settings resolved."""
    return [make_case(entry, config["pt_analytic"], config["pt_numeric"])
            for entry in config["cases"]]


def case(config: dict, name: str) -> Case:
    for c in cases(config):
        if c.name == name:
            return c
    raise KeyError(f"case {name!r} is not in the config; known: {[c.name for c in cases(config)]}")


def paper_rebound_law(config: dict) -> ReboundLaw:
    """The paper's pinned coefficients, rebound.paper."""
    p = config["rebound"]["paper"]
    return ReboundLaw(a=float(p["a"]), b=float(p["b"]), a_y=float(p["a_y"]),
                      b_y=float(p["b_y"]), source="paper")


def dc_settings(config: dict, entry: dict) -> dict:
    """The resolved DC settings of one case entry: top-level dc with the case's overrides
    (hold_ups removed)."""
    own = {k: v for k, v in entry.get("dc", {}).items() if k != "hold_ups"}
    return {**config["dc"], **own}


def _default_fig14_cases(config: dict) -> list[dict]:
    """figures.fig14_cases when not given: every case; with a sweep, the explicit cases if
    any, else the main case and the next two cases of its St."""
    cases = config["cases"]
    pick = cases
    if "sweep" in config:
        explicit = [c for c in cases if "sweep_point" not in c]
        if explicit:
            pick = explicit
        else:
            main = main_case_entry(config)
            same = [c for c in cases if float(c["St"]) == float(main["St"])] if main else []
            k = same.index(main) if main in same else 0
            pick = same[k:k + 3] or cases[:1]
    return [{k: c[k] for k in ("St", "Sh")} for c in pick]


def fit_problems(where: str, entry: dict, dc: dict, hold_ups) -> list[str]:
    """The hold-ups of a case whose particles (params.particle_count) do not fit in the
    initial row, dc.initial_spacing apart along dc.domain_length: one line each."""
    problems = []
    length, spacing = float(dc["domain_length"]), float(dc["initial_spacing"])
    for M in hold_ups:
        n = particle_count(float(M), length, float(dc["polydispersity"]))
        if n * spacing > length:
            problems.append(f"{where}.dc.hold_ups: M = {float(M):g} needs {n} particles, which do "
                            f"not fit in one row dc.initial_spacing = {spacing:g} apart along "
                            f"dc.domain_length = {length:g} (the DC runs start from such a row)")
    return problems


def main_case_entry(config: dict) -> dict | None:
    """The cases entry of figures.main_case (None if it is not one of the cases)."""
    main = case_name(config["figures"]["main_case"]["St"], config["figures"]["main_case"]["Sh"])
    return next((e for e in config["cases"] if case_name(e["St"], e["Sh"]) == main), None)


def dc_study_settings(config: dict) -> dict:
    """Resolved DC settings of the work-precision study (section dc_convergence): the main
    case's, with the study's domain length, averaging window and time limit."""
    study = config["dc_convergence"]
    return {**dc_settings(config, main_case_entry(config)),
            **{k: study[k] for k in ("domain_length", "averaging_time", "max_time")}}


def _dc_study_checks(config: dict) -> list[str]:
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


def _switch_study_checks(config: dict) -> list[str]:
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
            problems.append(f"{key}.run = true: the switched runs (dc.{study.key} = "
                            f"{study.value}) are not valid: {err}")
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


def _threshold_study_checks(config: dict) -> list[str]:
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


def _law_uncertainty_study_checks(config: dict) -> list[str]:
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


def dc_options(settings: dict) -> DCOptions:
    """DCOptions from resolved DC settings (seed is not an option of one run; the audit's
    bounds, dc.audit, an AuditBounds)."""
    settings = dict(settings)
    if isinstance(settings.get("audit"), dict):
        settings["audit"] = options(AuditBounds, settings["audit"])
    return options(DCOptions, settings)


def contact_law(config: dict, **changes) -> ContactLaw:
    return options(ContactLaw, {**config["contact"], **changes})


def shot_options(config: dict, **changes) -> ShotOptions:
    return options(ShotOptions, {**config["impact_shots"], **changes})


def bed_options(config: dict, **changes) -> BedOptions:
    """BedOptions of the bed section (dem.bed.bed_from builds the bed from them)."""
    return options(BedOptions, {**config["bed"], **changes})


__all__ = ["ConfigError", "validate", "load_config", "section_defaults", "cases", "case", "case_name",
           "number_name", "make_case", "paper_rebound_law", "contact_law", "options",
           "shot_options", "bed_options", "numeric_options", "dc_settings", "dc_options",
           "dc_study_settings", "main_case_entry", "SWITCH_STUDIES", "SwitchStudy", "SwitchRuns",
           "switch_study", "switch_run_settings", "threshold_study", "law_uncertainty_samples"]
