"""A validated config's settings as saltpipe's parameter objects: the cases, each stage's
options (options: the one way a section becomes a dataclass), the resolved DC settings of
a case, the paper's rebound law and the seed of a DC run; ConfigError, the error of every
config check."""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, fields

from ..grids import case_name, run_name
from ..params import (AnalyticFamilyOptions, AuditBounds, BedOptions, ContactLaw, DCOptions,
                      Flow, NumericOptions, ReboundLaw, ShotOptions)


class ConfigError(ValueError):
    """A configuration that does not satisfy the schema; the message is for the user."""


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


def main_case_entry(config: dict) -> dict | None:
    """The cases entry of figures.main_case (None if it is not one of the cases)."""
    main = case_name(config["figures"]["main_case"]["St"], config["figures"]["main_case"]["Sh"])
    return next((e for e in config["cases"] if case_name(e["St"], e["Sh"]) == main), None)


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
