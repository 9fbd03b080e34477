"""Grids of a config: canonical names of numbers, the forms of a case's DC hold-ups, and
the expansion of a sweep section into cases (the config layer: no solver, no io).

A case's dc.hold_ups takes three forms:
- a list of M, used as written;
- {from, to, count}: count values spaced evenly in log M, each rounded to
  HOLD_UP_DIGITS significant figures (the rounded values name the run files);
- {fold_fractions: [f, ...]} (and optionally from, to, count beside): fractions of the
  case's numerical-PT fold M_max, rounded alike once the PT has run (fold_grid); a case
  without a fold takes from/to/count.

A sweep section {St: [...], Sh: [...] or Sh_over_critical: [...], dc, pt_numeric}
expands into one case per (St, Sh), St-major, after the explicit cases; Sh from
Sh_over_critical is rounded to SHIELDS_DIGITS significant figures, with Sh_c from a
function the caller gives (the analytical PT's with the paper's law: the workflow's).
"""
from __future__ import annotations

import logging
import math

import numpy as np

log = logging.getLogger("saltpipe")

#: significant figures of a generated hold-up and of a Sh from Sh_over_critical
HOLD_UP_DIGITS, SHIELDS_DIGITS = 2, 3
#: the keys of a hold-up grid written as a range, and as fractions of the fold
RANGE_KEYS = ("from", "to", "count")
FOLD_KEY = "fold_fractions"


def number_name(x) -> str:
    """Canonical spelling of a number in paths: format(float(x), 'g') (docs/outputs.md)."""
    return format(float(x), "g")


def case_name(St, Sh) -> str:
    """Canonical case name, e.g. St100_Sh0.05."""
    return f"St{number_name(St)}_Sh{number_name(Sh)}"


def run_name(hold_up) -> str:
    """Canonical name of a DC run of a case, e.g. M0.012 (results/dc/<case>/M0.012.nc)."""
    return f"M{number_name(hold_up)}"


def significant(x: float, digits: int) -> float:
    """x rounded to `digits` significant figures (as its name spells it)."""
    return float(f"{float(x):.{digits}g}")


def _positive_number(value) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value) and value > 0)


def hold_up_problems(where: str, spec) -> list[str]:
    """The mistakes of one dc.hold_ups (at key path `where`) that its schema cannot say, one
    line each: a range without all of from, to and count, from not below to, a range whose
    values round to the same name, a fraction given twice (the schema checks each value)."""
    if not isinstance(spec, dict):
        return []
    problems = []
    ranged = [k for k in RANGE_KEYS if k in spec]
    if ranged and len(ranged) != len(RANGE_KEYS):
        problems.append(f"{where}: {', '.join(ranged)} without "
                        f"{', '.join(k for k in RANGE_KEYS if k not in spec)}: a range needs "
                        "from, to and count")
    if FOLD_KEY not in spec and not ranged:
        problems.append(f"{where} = {spec!r}: give from, to and count, or {FOLD_KEY}")
    if (all(_positive_number(spec.get(k)) for k in ("from", "to"))
            and not spec["from"] < spec["to"]):
        problems.append(f"{where}: from = {spec['from']!r} must be below to = {spec['to']!r}")
    if not problems and len(ranged) == len(RANGE_KEYS) and _positive_number(spec["count"]):
        grid = range_grid(spec)
        if len(set(map(number_name, grid))) != len(grid):
            problems.append(f"{where} = {spec!r}: some of the {spec['count']} hold-ups round to the "
                            f"same {HOLD_UP_DIGITS} significant figures; give fewer, or a wider range")
    fractions = spec.get(FOLD_KEY)
    if isinstance(fractions, list) and all(_positive_number(f) for f in fractions):
        fold = [significant(f, HOLD_UP_DIGITS) for f in fractions]
        if len(set(fold)) != len(fold):
            problems.append(f"{where}.{FOLD_KEY} = {fractions!r}: a fraction appears twice (to "
                            f"{HOLD_UP_DIGITS} significant figures)")
    return problems


def range_grid(spec: dict) -> list[float]:
    """The hold-ups of {from, to, count}: log-spaced, rounded to HOLD_UP_DIGITS figures."""
    values = np.geomspace(float(spec["from"]), float(spec["to"]), int(spec["count"]))
    return [significant(m, HOLD_UP_DIGITS) for m in values]


def resolved_hold_ups(spec):
    """A hold-up grid as the validated config holds it: a list as written, a range as its
    rounded list, a fold grid ({fold_fractions}, maybe with a range) kept as given."""
    if isinstance(spec, dict) and FOLD_KEY not in spec:
        return range_grid(spec)
    return spec


def is_fold_grid(spec) -> bool:
    """Whether the grid is fractions of the fold M_max (known after the case's PT)."""
    return isinstance(spec, dict) and FOLD_KEY in spec


def fold_grid(spec: dict, fold_hold_up: float) -> list[float]:
    """The hold-ups of {fold_fractions, ...} once the fold M_max is known: each fraction
    times M_max rounded to HOLD_UP_DIGITS figures, in increasing order; without a fold (NaN
    or not positive), the range beside it (ValueError if there is none)."""
    if math.isfinite(fold_hold_up) and fold_hold_up > 0:
        return sorted({significant(f * fold_hold_up, HOLD_UP_DIGITS) for f in spec[FOLD_KEY]})
    if all(k in spec for k in RANGE_KEYS):
        return range_grid(spec)
    raise ValueError("no fold (no numerical PT family) and no from/to/count to fall back on")


def known_hold_ups(entry: dict) -> list[float]:
    """The hold-ups of a case entry known without running anything (empty for a fold
    grid)."""
    spec = entry.get("dc", {}).get("hold_ups", [])
    return [] if is_fold_grid(spec) else [float(m) for m in resolved_hold_ups(spec)]


#: the variants of a case's convergence check (dc_check): the grid run with a second
#: seed, with twice n_c, or with twice the fluid grid's height
DC_CHECK_VARIANTS = ("seed", "steps_per_contact", "grid_height")


def check_hold_up(hold_ups) -> float:
    """The hold-up of a case's convergence check: the grid's nearest the geometric mean of
    its hold-ups in log M (the lower of two equally near)."""
    values = sorted(float(m) for m in hold_ups)
    centre = float(np.mean(np.log(values)))
    return min(values, key=lambda m: (round(abs(math.log(m) - centre), 12), m))


def sweep_problems(sweep: dict) -> list[str]:
    """The mistakes of a sweep section the schema cannot say: Sh and Sh_over_critical both
    given, or neither; the form of its dc.hold_ups."""
    problems = []
    given = [k for k in ("Sh", "Sh_over_critical") if k in sweep]
    if len(given) != 1:
        problems.append("sweep: give Sh or Sh_over_critical, not "
                        + ("both" if given else "neither"))
    if "hold_ups" in sweep.get("dc", {}):
        problems += hold_up_problems("sweep.dc.hold_ups", sweep["dc"]["hold_ups"])
    return problems


def expand_sweep(config: dict, critical_shields=None) -> list[str]:
    """Replace config["cases"] by the explicit cases then the sweep's (in place), and
    return the mistakes found. critical_shields(St) -> Sh_c: the threshold of
    Sh_over_critical (None: such a sweep is a mistake, said so). A generated case equal to
    an explicit one is the explicit one (a log line says so); two cases of different
    numbers that share a name are a mistake naming both. Cases generated by an earlier
    expansion (sweep_point) are made again, so that expanding twice changes nothing."""
    explicit = [c for c in config.get("cases") or [] if "sweep_point" not in c]
    sweep = config.get("sweep")
    problems = []
    generated = []
    if sweep is not None:
        by_critical = "Sh_over_critical" in sweep
        if by_critical and critical_shields is None:
            return ["sweep.Sh_over_critical: resolving it needs the analytical Sh_c(St); "
                    "validate with saltpipe.load_config, or config.validate(config, "
                    "critical_shields=...)"]
        dc = {"scaling": "auto", **{k: v for k, v in sweep.get("dc", {}).items()}}
        if "hold_ups" in dc:
            dc["hold_ups"] = resolved_hold_ups(dc["hold_ups"])
        for St in sweep["St"]:
            if by_critical:
                threshold = float(critical_shields(float(St)))
                if not (math.isfinite(threshold) and threshold > 0):
                    problems.append(f"sweep.St = {St!r}: the analytical Sh_c of the paper's law "
                                    "was not found there, so Sh_over_critical has no Sh")
                    continue
                values = [(significant(f * threshold, SHIELDS_DIGITS), {"Sh_over_critical": f})
                          for f in sweep["Sh_over_critical"]]
            else:
                values = [(Sh, {}) for Sh in sweep["Sh"]]
            for Sh, point in values:
                entry = {"St": St, "Sh": Sh, "dc": dict(dc), "sweep_point": point}
                if sweep.get("pt_numeric"):
                    entry["pt_numeric"] = dict(sweep["pt_numeric"])
                generated.append(entry)
    cases, names = [], {}
    for where, entry in ([(f"cases[{i}]", c) for i, c in enumerate(explicit)]
                         + [("sweep", c) for c in generated]):
        name = case_name(entry["St"], entry["Sh"])
        if name not in names:
            names[name] = (where, entry)
            cases.append(entry)
            continue
        first_where, first = names[name]
        same = (float(first["St"]), float(first["Sh"])) == (float(entry["St"]), float(entry["Sh"]))
        if where != "sweep":     # (two explicit cases: the cross checks say it)
            cases.append(entry)
            continue
        if same and first_where != "sweep":
            log.info("sweep: the case %s is %s, whose settings win", name, first_where)
            continue
        if same:
            problems.append(f"sweep: the case {name} comes twice (a value repeated)")
            continue
        problems.append(f"{where}: St = {entry['St']!r}, Sh = {entry['Sh']!r} and {first_where}: "
                        f"St = {first['St']!r}, Sh = {first['Sh']!r} share the name {name}: "
                        "two different cases cannot (case names keep 6 significant figures, "
                        "number_name: give values that differ within them)")
    if explicit or generated:
        config["cases"] = cases
    for entry in explicit:
        if "hold_ups" in entry.get("dc", {}):
            entry["dc"]["hold_ups"] = resolved_hold_ups(entry["dc"]["hold_ups"])
    return problems
