"""Every DC run a config gives a hold-up for, checked before any job: its particles fit in
the initial row, it holds at least half of one particle, and its memory is under
resources.max_memory_gb (run_problems, one line each, run by validate).

The places a hold-up is given (dc_run_groups): each case's dc.hold_ups (with the case's
settings), the switch studies' runs of the main case (studies.<name>, their own fluid
grid), each case's convergence check (dc_check: twice the grid's height and n_c), the DC
work-precision study (dc_convergence.hold_up, at each value of its knobs), the extreme runs
(dc_extremes.runs[j].hold_up) and the threshold study's bracket (studies.threshold.bracket).
A fold grid (fold_fractions) is checked by its checkpoint (stages.dc.dc_grid), once known.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..grids import check_hold_up, known_hold_ups
from ..params import (DCError, DCOptions, dc_memory_terms, mean_particle_volume,
                      particle_count, schema_maximum)
from .settings import dc_options, dc_settings, main_case_entry
from .studies import (SWITCH_STUDIES, dc_study_settings, switch_run_settings, switch_study,
                      threshold_study)


@dataclass(frozen=True)
class RunGroup:
    """DC runs at `hold_ups` (given at key path `key`) with the same options; `keys` says
    where a setting that is not the top-level dc's comes from ({setting: key path})."""
    key: str
    hold_ups: tuple[float, ...]
    opts: DCOptions
    keys: dict = field(default_factory=dict)

    def where(self, setting: str) -> str:
        return self.keys.get(setting, f"dc.{setting}")


def _options(settings: dict) -> DCOptions | None:
    """DCOptions of resolved settings, or None when they are not valid (said elsewhere)."""
    try:
        opts = dc_options(settings)
        opts.check()
    except (DCError, TypeError, ValueError):
        return None
    return opts


def _overrides(prefix: str, own: dict) -> dict:
    return {k: f"{prefix}.{k}" for k in own if k != "hold_ups"}


def dc_run_groups(config: dict) -> list[RunGroup]:
    """The DC runs of a validated config whose hold-ups are known before any job, by where
    their hold-ups are given (module docstring); settings that are not valid are left out
    (their own checks say why)."""
    groups = []

    def add(key, hold_ups, settings, keys):
        opts = _options(settings)
        if opts is not None and hold_ups:
            groups.append(RunGroup(key, tuple(float(m) for m in hold_ups), opts, keys))

    for i, entry in enumerate(config["cases"]):
        keys = _overrides(f"cases[{i}].dc", entry.get("dc", {}))
        grid = known_hold_ups(entry)
        add(f"cases[{i}].dc.hold_ups", grid, dc_settings(config, entry), keys)
        if config["dc_check"].get("run") and grid:
            own = dc_settings(config, entry)
            # (the grid_height variant doubles the grid up to the schema's maximum, 1e5, as
            # stages.dc does with dc.scaling.MAX_GRID_HEIGHT)
            top = schema_maximum("dc", "grid_height")
            doubled = {**own, "grid_height": min(top, 2 * float(own["grid_height"])),
                       "steps_per_contact": 2 * int(own["steps_per_contact"])}
            add(f"dc_check (cases[{i}])", [check_hold_up(grid)], doubled,
                {**keys, "grid_height": f"{keys.get('grid_height', 'dc.grid_height')} (x 2)"})
    main = main_case_entry(config)
    if main is None:
        return groups
    k = config["cases"].index(main)
    main_keys = _overrides(f"cases[{k}].dc", main.get("dc", {}))
    for name in SWITCH_STUDIES:
        runs = switch_study(config, name)
        if runs.on:
            add(f"studies.{name}.hold_ups", runs.hold_ups, switch_run_settings(config, name),
                {**main_keys, **{s: f"studies.{name}.{s}" for s in SWITCH_STUDIES[name].numerics
                                 if s in config["studies"].get(name, {})}})
    study = config["dc_convergence"]
    base = _options(dc_study_settings(config))
    if base is not None:
        keys = {**main_keys, **{s: f"dc_convergence.{s}" for s in
                                ("domain_length", "averaging_time", "max_time")}}
        groups.append(RunGroup("dc_convergence.hold_up", (float(study["hold_up"]),), base, keys))
        for knob, values in study["knobs"].items():
            if knob == "seeds":
                continue
            for j, v in enumerate(values):
                try:
                    opts = base.with_knob(knob, v)
                    opts.check()
                except (DCError, TypeError, ValueError):
                    continue
                groups.append(RunGroup(f"dc_convergence.hold_up (knobs.{knob}[{j}] = {v:g})",
                                       (float(study["hold_up"]),), opts,
                                       {**keys, knob: f"dc_convergence.knobs.{knob}[{j}]"}))
    ext = config["dc_extremes"]
    extreme = {**config["dc"], **{s: ext[s] for s in ("domain_length", "averaging_time",
                                                      "max_time")}}
    for j, run in enumerate(ext["runs"]):
        add(f"dc_extremes.runs[{j}].hold_up", [run["hold_up"]], extreme,
            {s: f"dc_extremes.{s}" for s in ("domain_length", "averaging_time", "max_time")})
    entry, settings = threshold_study(config)
    if entry is not None:
        k = config["cases"].index(entry)
        add("studies.threshold.bracket", settings["bracket"], dc_settings(config, entry),
            _overrides(f"cases[{k}].dc", entry.get("dc", {})))
    return groups


def _names(values) -> str:
    return ", ".join(f"{v:g}" for v in values)


def _fit_problem(group: RunGroup) -> str | None:
    """The group's hold-ups whose particles (params.particle_count) do not fit in the
    initial row, initial_spacing apart along domain_length: one line, or None."""
    opts = group.opts
    counts = {M: particle_count(M, opts.domain_length, opts.polydispersity) for M in group.hold_ups}
    room = int(opts.domain_length // opts.initial_spacing)
    over = [M for M, n in counts.items() if n > room]
    if not over:
        return None
    largest = room * mean_particle_volume(opts.polydispersity) / opts.domain_length
    return (f"{group.key}: M = {_names(over)} {'needs' if len(over) == 1 else 'need'} "
            f"{', '.join(str(counts[M]) for M in over)} particles, which do not fit in one row "
            f"{group.where('initial_spacing')} = {opts.initial_spacing:g} apart along "
            f"{group.where('domain_length')} = {opts.domain_length:g} (the DC runs start from "
            f"such a row: at most {room} particles, M up to about {largest:.3g})")


def _below_problem(group: RunGroup) -> str | None:
    """The group's hold-ups below half of one mean particle's volume per bed area (their
    runs would hold one particle, a hold-up far above the target): one line, or None."""
    opts = group.opts
    one = mean_particle_volume(opts.polydispersity) / opts.domain_length
    below = [M for M in group.hold_ups if M < one / 2]
    if not below or opts.domain_length < opts.initial_spacing:   # (no particle fits: said)
        return None
    return (f"{group.key}: M = {_names(below)} {'is' if len(below) == 1 else 'are'} below half "
            f"of one mean particle's volume per bed area, (pi/6) E[d^3] / "
            f"{group.where('domain_length')} = {one:.3g} / 2: a run would hold one particle, a "
            f"hold-up {one / min(below):.3g} times the target; give M >= {one / 2:.3g} or a "
            "longer domain")


def _memory_problem(group: RunGroup, limit_gb: float) -> str | None:
    """The group's largest run over resources.max_memory_gb (params.dc_memory_terms), its
    largest term named by its keys: one line, or None."""
    opts = group.opts
    M = max(group.hold_ups)
    n = particle_count(M, opts.domain_length, opts.polydispersity)
    terms = dc_memory_terms(n, opts)
    need = sum(terms.values()) / 1e9
    if need <= limit_gb:
        return None
    what = {
        "particles": f"{n} particles and their records (M = {M:g} along "
                     f"{group.where('domain_length')} = {opts.domain_length:g})",
        "bins": f"{group.where('grid_height')} / {group.where('bin_height')} = "
                f"{opts.grid_height:g} / {opts.bin_height:g} = "
                f"{math.ceil(opts.grid_height / opts.bin_height):.3g} fluid bins",
        "series": f"{group.where('max_time')} / {group.where('fluid_interval')} = "
                  f"{opts.max_time:g} / {opts.fluid_interval:g} = "
                  f"{opts.max_time / opts.fluid_interval:.3g} time-series rows",
        "blocks": f"{group.where('max_time')} / {group.where('block_time')} = "
                  f"{opts.max_time:g} / {opts.block_time:g} = "
                  f"{opts.max_time / opts.block_time:.3g} block averages",
    }
    largest = max(terms, key=terms.get)
    return (f"{group.key}: a DC run holds at least {need:.3g} GB, more than "
            f"resources.max_memory_gb = {limit_gb:g}; mostly {what[largest]} "
            "(params.dc_memory_bytes); raise resources.max_memory_gb if the machine has it")


def fit_problems(where: str, entry: dict, dc: dict, hold_ups) -> list[str]:
    """The hold-ups of a case (at key path where.dc.hold_ups; entry: its config entry, dc:
    its resolved settings) whose particles do not fit in the initial row, or that hold less
    than half of one particle: one line each (a fold grid's, once its checkpoint resolves
    it)."""
    opts = _options(dc)
    if opts is None:
        return []
    group = RunGroup(f"{where}.dc.hold_ups", tuple(map(float, hold_ups)), opts,
                     _overrides(f"{where}.dc", entry.get("dc", {})))
    return [p for p in (_fit_problem(group), _below_problem(group)) if p]


def run_problems(config: dict) -> list[str]:
    """The DC runs of dc_run_groups: their particles fit, at least half of one particle,
    their memory under resources.max_memory_gb: one line per group and check."""
    problems = []
    limit = float(config["resources"]["max_memory_gb"])
    for group in dc_run_groups(config):
        problems += [p for p in (_fit_problem(group), _below_problem(group),
                                 _memory_problem(group, limit)) if p]
    return problems
