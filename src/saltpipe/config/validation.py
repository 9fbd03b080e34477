"""A config file read and checked: the schema's rules (config/schema.yaml, shipped as
saltpipe/schema.yaml) with one line per problem naming the key, its value and what is
allowed, the defaults filled in, the sweep expanded into cases, and the checks across
sections (the studies' in saltpipe.config.studies)."""
from __future__ import annotations

import copy
import math
from importlib import resources

import yaml

from ..grids import (case_name, expand_sweep, hold_up_problems, known_hold_ups, number_name,
                     sweep_problems)
from ..params import SAFE_LOADER, DCError
from .reading import read_config_file
from .runs import run_problems
from .settings import (ConfigError, dc_options, dc_settings, main_case_entry, paper_rebound_law)
from .studies import (dc_study_problems, law_uncertainty_problems, switch_study_problems,
                      threshold_study_problems)


def load_schema() -> dict:
    with resources.files("saltpipe").joinpath("schema.yaml").open() as fh:
        return yaml.load(fh, Loader=SAFE_LOADER)


def _coerce_numbers(value, schema: dict):
    """Read numbers that YAML left as strings (PyYAML takes 1e-4, without a dot, for a
    string) wherever the schema expects a number, and an integral float (12.0, 1.2e1) as
    the int it spells wherever the schema expects an integer (one that is not integral
    stays a float, which the schema refuses)."""
    kind = schema.get("type")
    if isinstance(value, str) and kind == "boolean" and value.lower() in ("true", "false"):
        return value.lower() == "true"   # snakemake --config 'figures={with_dc: false}'
    if isinstance(value, str) and kind in ("number", "integer"):
        try:
            number = float(value)
        except ValueError:
            return value
        return int(number) if kind == "integer" and number.is_integer() else number
    if (kind == "integer" and isinstance(value, float) and math.isfinite(value)
            and value.is_integer()):
        return int(value)   # (jsonschema takes 12.0 for an integer; numpy does not)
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
        return _repeated(where, value, error.schema.get("description"))
    else:
        what = error.message
    description = error.schema.get("description")
    hint = f" ({description})" if description else ""
    return f"{where} = {value!r}: {what}{hint}"


def _repeated(where: str, values: list, description) -> str:
    """One line for a list with a repeated value (the schema's uniqueItems): the index of
    the first repetition and of the value it repeats (equal as numbers: 10 and 10.0)."""
    for j, value in enumerate(values):
        for i in range(j):
            if values[i] == value:
                hint = f" ({description})" if description else ""
                return (f"{where}[{j}] = {value!r}: the same value as {where}[{i}] (a value "
                        f"given twice); give each value once{hint}")
    return f"{where} = {values!r}: a value appears twice"


def _case_names(config: dict) -> tuple[dict, list[str]]:
    """{case name: index of its first case} and a line for each case whose name another
    case has: names keep 6 significant figures (grids.number_name), so values that differ
    further down are the same case by name."""
    names, problems = {}, []
    for i, case in enumerate(config["cases"]):
        name = case_name(case["St"], case["Sh"])
        if name in names:
            k = names[name]
            first = config["cases"][k]
            same = [(key, first[key], case[key]) for key in ("St", "Sh")
                    if float(first[key]) != float(case[key])]
            why = ("; ".join(f"{key} = {b!r} and {a!r}" for key, a, b in same)
                   + " differ only past the 6 significant figures that case names keep "
                   "(grids.number_name), so both are named so: give values that differ within "
                   "6 significant figures, or one case") if same else "the same St and Sh"
            problems.append(f"cases[{i}] = {name} (St = {case['St']!r}, Sh = {case['Sh']!r}): "
                            f"the same case as cases[{k}] (St = {first['St']!r}, Sh = "
                            f"{first['Sh']!r}): {why}")
        names.setdefault(name, i)
    return names, problems


def _cross_checks(config: dict) -> list[str]:
    names, problems = _case_names(config)
    numeric = config["pt_numeric"]
    for key, values in (("pt_numeric.initial_nodes", [numeric["initial_nodes"]]),
                        ("pt_convergence.initial_nodes", config["pt_convergence"]["initial_nodes"])):
        for j, nodes in enumerate(values):
            if nodes > numeric["max_nodes"]:
                at = key if key.startswith("pt_numeric") else f"{key}[{j}]"
                problems.append(f"{at} = {nodes!r}: must be at most pt_numeric.max_nodes = "
                                f"{numeric['max_nodes']!r} (the collocation mesh starts "
                                "from these nodes and may grow up to max_nodes)")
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
    problems += dc_study_problems(config)
    problems += run_problems(config)
    problems += switch_study_problems(config)
    problems += threshold_study_problems(config)
    problems += law_uncertainty_problems(config)
    try:   # (the law's own check: a - b = a_y - b_y)
        paper_rebound_law(config)
    except ValueError as err:
        problems.append(f"rebound.paper: {err}")
    return _said_once(problems)


def _said_once(problems: list[str]) -> list[str]:
    """The problems without those that repeat an earlier one for another run of the same
    settings (a study's runs of the main case's, a knob of the DC study): a line is left
    out when it ends with an earlier line's finding, that line without its key prefix
    ("cases[0].dc: ", "cases[0].dc.hold_ups: ") or whole."""
    findings, kept = [], []
    for problem in problems:
        if any(problem.endswith(f) for f in findings):
            continue
        kept.append(problem)
        head, sep, body = problem.partition(": ")
        findings.append(body if sep and " = " not in head and " = " in body else problem)
    return kept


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


def load_config(path, critical_shields=None) -> dict:
    """Read a config file as Snakemake reads it (config.reading: every problem of the file
    named with its line) and validate it (critical_shields: as validate's;
    saltpipe.load_config gives the analytical PT's)."""
    return validate(read_config_file(path), critical_shields)
