"""What sets each study's size, for the report's cost table: read from the config section
each study's dataset records (its "config" attribute), so that the text is true under every
config (a reduced one included), never typed.

A study that records no section (its dataset missing, or written before the attribute) gets
its text without numbers.
"""
from __future__ import annotations

import json

#: the studies whose size comes from their own config section: rule -> (the report's
#: input that holds its dataset, the section)
STUDY_SECTIONS = {
    "shot_convergence": ("shot_convergence", "shot_convergence"),
    "shot_sensitivity": ("sensitivity", "impact_shots_sensitivity"),
    "shot_robustness": ("robustness", "impact_shots_robustness"),
    "pt_convergence": ("pt_convergence", "pt_convergence"),
    "pt_extremes": ("pt_extremes", "pt_extremes"),
    "dc_convergence": ("dc_convergence", "dc_convergence"),
    "dc_extremes": ("dc_extremes", "dc_extremes"),
}

#: the studies whose size their wording states without a number of the config
FIXED = {
    "study_run": "the main case's grid (or the study's hold-ups) again with one dc key "
                 "switched (studies.fluid_torque, random_bed, collisions): compared run by run "
                 "with the grid's own runs",
    "threshold_run": "a bisection in M: studies.threshold.seeds replicates per midpoint "
                     "(more, up to max_seeds, while undecided), at most max_steps steps: the "
                     "onset to the relative tolerance",
    "law_uncertainty": "studies.law_uncertainty.samples bootstrap samples of the rebound law "
                       "(of rebound.bootstrap), each the main case's numerical PT family at its "
                       "pt_numeric settings (without the stability and cap checks) and Sh_c at "
                       "critical_shields' St: enough samples to place the 2.5 and 97.5 % "
                       "quantiles",
    "compile_kernels": "numba compiles the DC and shot kernels once, before the jobs that "
                       "load them",
}

#: the reason each size was chosen, after the numbers
WHY = {
    "shot_convergence": "enough points to fit the order in n_c and to see the statistical "
                        "error fall as 1/sqrt(N)",
    "shot_sensitivity": "each shift of a, b, a_y, b_y against its bootstrap error",
    "shot_robustness": "every case converges or says why",
    "pt_convergence": "the order in the tolerance; shooting is most of the cost",
    "pt_extremes": "each converges or reports why; only the fold and the low end are examined",
    "dc_convergence": "the seed-to-seed scatter gives each difference its error bar",
    "dc_extremes": "each ends with a status",
}


def section_of(ds, name: str) -> dict | None:
    """The config section `name` a dataset records, or None."""
    if ds is None:
        return None
    try:
        return json.loads(ds.attrs.get("config", "{}")).get(name)
    except (TypeError, ValueError):
        return None


def _g(x) -> str:
    return f"{float(x):g}"


def _span(values) -> str:
    values = sorted(float(v) for v in values)
    return _g(values[0]) if len(values) == 1 else f"{_g(values[0])} to {_g(values[-1])}"


def _numbers(rule: str, s: dict) -> str:
    """The size of one study from its section."""
    if rule == "shot_convergence":
        return (f"n_c from {_span(s['steps_per_contact'])} against {_g(s['reference_steps_per_contact'])}, "
                f"and shots per angle from {_span(s['shots_per_angle'])} ({s['repeats']} repeats) "
                f"at {len(s['angles'])} angles")
    if rule == "shot_sensitivity":
        return (f"{len(s['speeds'])} speeds, the other bed and the other gamma_n reading at "
                f"{s['shots_per_angle']} shots per angle")
    if rule == "shot_robustness":
        return (f"{len(s['stiffness'])} stiffnesses, grazing and normal angles, {len(s['speeds'])} "
                f"speeds, {s['shots']} shots each, at n_c and 2 n_c")
    if rule == "pt_convergence":
        return (f"2 members (stable branch, fold), {len(s['tolerances'])} tolerances x "
                f"{len(s['initial_nodes'])} initial meshes of the collocation, "
                f"{len(s['shooting_rtols'])} shooting rtols (the smallest the reference, solved once)")
    if rule == "pt_extremes":
        factors = ", ".join(_g(f) for f in [s["near_threshold"], *s["shields_factors"]])
        return (f"{len(s['St'])} St x ({factors}) Sh_c, families of 11 members (fewer miss the "
                "continuation leaving the M = 0 end at 10 Sh_c)")
    if rule == "dc_convergence":
        return (f"M = {_g(s['hold_up'])} in a {_g(s['domain_length'])} d domain, {s['seeds']} "
                f"seeds per setting, {len(s.get('knobs', {}))} knobs")
    if rule == "dc_extremes":
        labels = "; ".join(str(r.get("label", "")) for r in s["runs"])
        return f"{len(s['runs'])} runs in a {_g(s['domain_length'])} d domain ({labels})"
    raise KeyError(rule)


def study_sizes(datasets: dict) -> dict:
    """rule -> what sets its size, for every study: datasets maps the report's input names
    (STUDY_SECTIONS) to their open datasets (or None)."""
    out = {}
    for rule, (key, name) in STUDY_SECTIONS.items():
        section = section_of(datasets.get(key), name)
        try:
            numbers = _numbers(rule, section) if section else ""
        except (KeyError, TypeError):
            numbers = ""
        out[rule] = f"{numbers}: {WHY[rule]}" if numbers else WHY[rule]
    return {**out, **FIXED}
