"""Datasets of the DC simulations: one run, a case's runs, the DC studies, where the DC
runs sit against the PT, and the fluid-torque study.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..dc.layout import S_TIME, SERIES_COLUMNS
from ..dc.statistics import JUMP_MEANS, small_angle_statistics
from ..dc.statistics import SMALL_IMPACT_ANGLE  # noqa: F401 (io's name for it, as before)
from ..dc.statistics import STUDY_QUANTITIES as DC_STUDY_QUANTITIES
from ..pt.stability import stable_branch_value
from .netcdf import make_dataset
from .dc_audit import (DC_AUDIT, DC_CONTACT, DC_NUMERICS, DC_PAIR_AUDIT, audit_flags,
                       check_variables, threshold_variables, law_range_fraction)
from .variables import LENGTH, RATE, STRESS, TIME, VARIABLES, VELOCITY, annotate, register, set_flags


# --- DC simulations -------------------------------------------------------------------
_PER = {  # per-jump / per-bounce records: name -> (units, meaning)
    "impact_vx": (VELOCITY, "horizontal impact velocity xi_x-(0) at the first touch"),
    "impact_vy": (VELOCITY, "vertical impact velocity xi_y-(0) at the first touch (negative)"),
    "impact_spin": (RATE, "angular velocity at the first touch (counter-clockwise positive)"),
    "rebound_vx": (VELOCITY, "horizontal rebound velocity xi_x+(0) at the last separation"),
    "rebound_vy": (VELOCITY, "vertical rebound velocity xi_y+(0) at the last separation"),
    "rebound_spin": (RATE, "angular velocity at the last separation"),
}
register({
    "hold_up_target": ("rho_p d", "hold-up M asked for in the config (hold_up: the one simulated)"),
    "hold_up_deviation": ("1", "relative deviation of the simulated hold-up from the one asked "
                               "for, hold_up / hold_up_target - 1 (the particle count nearest "
                               "the target for the run's diameter draws)"),
    "n_particles": ("1", "number of particles of the run"),
    "moving_hold_up": ("rho_p d", "time-averaged hold-up of the particles not frozen at rest"),
    "frozen_fraction": ("1", "time-averaged fraction of the hold-up frozen at rest on the bed"),
    "deposition": ("1", "deposition regime: particles at rest on the bed (1) or not (0)"),
    "drag_rate": (STRESS, "drag the fluid gives the particles per unit bed area (particle side)"),
    "bed_momentum_rate": (STRESS, "horizontal momentum the particles give the bed in contacts "
                                  "per unit bed area and time"),
    "momentum_balance_residual": (STRESS, "s(0) from the fluid solve minus bed_momentum_rate"),
    "jump_count": ("1", "number of jumps completed in the averaging window"),
    "high_family_fraction": ("1", "fraction of the jumps higher than family_split_height"),
    "seed": ("1", "seed of the particle diameters"),
    "flight_steps": ("1", "closed-form flight steps (multirate mode)"),
    "fine_steps": ("1", "fine steps of the uniform mode"),
    "touches": ("1", "first touches of bed spheres"),
    "fluid_updates": ("1", "fluid solves (one per fluid interval)"),
    "dropped_records": ("1", "jump or bounce records lost to a full buffer (should be 0)"),
    "freezes": ("1", "times a particle was frozen at rest"),
    "releases": ("1", "times a frozen particle was released by the flow"),
    "above_grid_samples": ("1", "particle samples above the fluid grid (should be 0)"),
    "stalls": ("1", "particle-intervals taken out of the run by its guards (non-finite or runaway "
               "state, work budget exceeded); should be 0"),
    "steady_time": (TIME, "time at which the flux was found stationary (averaging starts)"),
    "end_time": (TIME, "simulated time at the end of the run"),
    "averaging_time": (TIME, "length of the averaging window"),
    "contact_time_step": (TIME, "contact time step t_c / n_c"),
    "flux_series": ("rho_p d sqrt(g' d)", "instantaneous flux Q(t) at each fluid update"),
    "moving_hold_up_series": ("rho_p d", "hold-up of the particles not frozen, at each fluid update"),
    "particle_stress_bed_series": (STRESS, "s(0)(t) from the fluid solve at each fluid update"),
    "concentration_bed_series": ("1", "c(0)(t) at each fluid update"),
    "series_time": (TIME, "simulated time of the time series (one sample per fluid update)"),
    "dc_profile_height": (LENGTH, "height y above the fluid origin of the profiles (bin centres)"),
    "dc_profile_fluid_velocity": (VELOCITY, "fluid velocity U(y), time average"),
    "dc_profile_particle_vx": (VELOCITY, "mean horizontal particle velocity xi_x(y) (volume weighted)"),
    "dc_profile_concentration": ("1", "particle volume concentration c(y)"),
    "dc_profile_particle_stress": (STRESS, "particle shear stress s(y) = Sh - S(y)"),
    "dc_profile_fluid_stress": (STRESS, "fluid shear stress S(y)"),
    "jump": ("1", "index of a jump (completed in the averaging window)"),
    "bounce": ("1", "index of a bounce (completed in the averaging window)"),
    "per_jump_end_time": (TIME, "time of the impact that ends the jump"),
    "per_jump_particle": ("1", "index of the particle"),
    "per_jump_diameter": (LENGTH, "diameter of the particle"),
    "per_jump_height": (LENGTH, "jump height H: highest centre position minus take-off height"),
    "per_jump_length": (LENGTH, "jump length L: landing x minus take-off x"),
    "per_jump_flight_time": (TIME, "duration of the jump"),
    "per_jump_impact_speed": (VELOCITY, "impact speed |xi-(0)| at the end of the jump"),
    "per_jump_rebound_speed": (VELOCITY, "rebound speed |xi+(0)| that starts the jump"),
    "per_jump_impact_angle": ("degree", "impact angle theta = atan(-xi_y-(0)/xi_x-(0))"),
    "per_jump_rebound_angle": ("degree", "rebound angle psi = atan(xi_y+(0)/xi_x+(0))"),
    "per_jump_family": ("1", "1: high family (H >= family_split_height), 0: low family"),
    "per_bounce_time": (TIME, "time of the last separation of the bounce"),
    "per_bounce_particle": ("1", "index of the particle"),
    "per_bounce_diameter": (LENGTH, "diameter of the particle"),
    **{f"per_jump_{k}": (u, m + " (of the jump's rebound and impact)") for k, (u, m) in _PER.items()},
    **{f"per_bounce_{k}": v for k, v in _PER.items()},
})
register({f"{name}_err": (VARIABLES[name][0], "statistical error (block averages) of " + name)
          for name in ("flux", "impact_angle", "impact_speed", "impact_vx", "impact_vy",
                       "rebound_angle", "rebound_speed", "rebound_vx", "rebound_vy",
                       "jump_height", "jump_length", "flight_time", "concentration_bed",
                       "particle_stress_bed", "fluid_stress_bed", "drag_rate",
                       "bed_momentum_rate", "momentum_balance_residual")})
_DC_SCALARS = ("hold_up", "hold_up_target", "hold_up_deviation", "n_particles", "flux", "flux_err", "particle_stress_bed",
               "particle_stress_bed_err", "fluid_stress_bed", "fluid_stress_bed_err",
               "concentration_bed", "concentration_bed_err", "moving_hold_up", "frozen_fraction",
               "deposition", "drag_rate", "drag_rate_err", "bed_momentum_rate",
               "bed_momentum_rate_err", "momentum_balance_residual",
               "momentum_balance_residual_err", "jump_count", "high_family_fraction",
               *[n + s for n in JUMP_MEANS for s in ("", "_err")])
_DC_META = ("wall_time", "seed", "status", "contact_steps", "flight_steps", "fine_steps", "touches",
            "fluid_updates", "dropped_records", "freezes", "releases", "above_grid_samples", "stalls",
            "steady_time", "end_time", "averaging_time", "contact_time_step")
_DC_PROFILES = ("fluid_velocity", "particle_vx", "concentration", "particle_stress", "fluid_stress")

#: the collision outputs of a run with dc.collisions = binary or count (none: no such
#: variables; count: the contacts the collision-free motion passes through)
register({
    "collision_rate": (RATE, "collisions per particle and time unit in the averaging window "
                             "(each collision counts for both its particles)"),
    "collision_rate_err": (RATE, "statistical error (block averages) of collision_rate"),
    "collision_jump_fraction": ("1", "fraction of the window's jumps with at least one "
                                     "mid-air collision"),
    "per_jump_collisions": ("1", "mid-air collisions of the jump's particle between its take-off "
                                 "and its landing"),
    "collisions_located": ("1", "pair contacts located within a fluid interval, whole run"),
    "collisions_resumed": ("1", "pair contacts cut by an interval's end and resumed, whole run"),
    "collision_missed_pair_intervals": ("1", "pair-intervals found overlapping at an interval "
                                             "start without a located contact (left to pass), "
                                             "whole run"),
    "collision_steps": ("1", "pair-contact steps, whole run"),
    "collision_pairs_compared": ("1", "pairs whose swept extents overlap, searched for a "
                                      "contact, whole run"),
    "collision_bed_handoffs": ("1", "pair contacts that ended with a sphere overlapping the bed "
                                    "(handed to the bed contact phase), whole run"),
    "collisions_enduring_cut": ("1", "pair contacts cut after 20 contact times, whole run"),
    "collision_searches_unresolved": ("1", "pair searches that ran out of windows (taken as no "
                                           "contact), whole run"),
    "collision_records_dropped": ("1", "collision records lost to a full buffer (should be 0)"),
})



# --- DC work-precision study (results/convergence/dc/<knob>.nc) ---------------------------
register({
    "knob_value": ("1", "value of the knob varied (units of the DC setting of that name)"),
    "n_particles_mean": ("1", "number of particles of a run"),
    "contact_steps_mean": ("1", "contact steps of a run"),
    "flight_steps_mean": ("1", "free-flight steps of a run"),
    **{f"{q}_mean": (VARIABLES[q][0], f"mean of {q} over the seeds of the setting")
       for q in DC_STUDY_QUANTITIES},
    **{f"{q}_seed_err": (VARIABLES[q][0], f"statistical error of {q}_mean (seed spread / sqrt(seeds))")
       for q in DC_STUDY_QUANTITIES},
    **{f"{q}_diff": (VARIABLES[q][0], f"{q}_mean minus that of the reference (last) setting: "
                     "the discretisation error, to within its _err")
       for q in DC_STUDY_QUANTITIES},
    **{f"{q}_diff_err": (VARIABLES[q][0], f"statistical error of {q}_diff")
       for q in DC_STUDY_QUANTITIES},
})


def dc_convergence_dataset(study: dict, knob: str, default: float, St: float, Sh: float,
                           hold_up: float, config_section) -> xr.Dataset:
    """Error against cost of one DC knob (see saltpipe.dc.convergence)."""
    rename = {"value": "knob_value", "n_particles": "n_particles_mean",
              "contact_steps": "contact_steps_mean", "flight_steps": "flight_steps_mean",
              **{f"{q}_err": f"{q}_seed_err" for q in DC_STUDY_QUANTITIES}}
    data = {rename.get(k, k): ("setting", np.asarray(v)) for k, v in study.items()}
    data["status"] = ("setting", data["status"][1].astype(np.int8))
    ds = make_dataset(data, {"setting": np.arange(len(study["value"]))},
                      f"DC: error against wall time, knob {knob}", config_section,
                      {"knob": knob, "default_value": default, "St": St, "Sh": Sh,
                       "hold_up_target": hold_up,
                       "reference": "the last setting",
                       "comment": "wall_time is that of one estimate: one run; for the knob "
                                  "seeds, all its runs"})
    from ..dc.run import STATUS_FLAGS

    set_flags(ds, "status", STATUS_FLAGS)
    return ds


register({
    "run": ("1", "index of a run of the study"),
    "label": ("1", "what the case tests"),
})


def dc_extremes_dataset(rows, config_section) -> xr.Dataset:
    """DC runs in stiff and extreme cases (results/convergence/dc_extremes.nc); with no
    rows (dc_extremes.runs empty), a dataset with an empty run dimension."""
    if not rows:
        return make_dataset({}, {"run": np.arange(0)}, "DC runs in stiff and extreme cases (none)",
                            config_section)
    data = {k: ("run", np.array([r[k] for r in rows], dtype=object if k in ("label", "outcome")
                                 else None)) for k in rows[0]}
    ds = make_dataset(data, {"run": np.arange(len(rows))}, "DC runs in stiff and extreme cases",
                      config_section, {"comment": "outcome: how the run ended (the status flag)"})
    from ..dc.run import STATUS_FLAGS

    set_flags(ds, "status", STATUS_FLAGS)
    return ds


#: a DC run's per-jump and per-bounce records, in their netCDF order: per_jump_<name> is a
#: DCResult's jumps[name], per_bounce_<name> its bounces[name]
JUMP_RECORDS = ("end_time", "particle", "diameter", "height", "length", "flight_time",
                "impact_speed", "rebound_speed", "impact_angle", "rebound_angle", "family",
                *_PER)
BOUNCE_RECORDS = ("time", "particle", "diameter", *_PER)


def dc_run_dataset(result, config_section, bed_variant: str = "regular",
                   threshold: dict | None = None) -> xr.Dataset:
    """One DC run (a dc.results.DCResult) as results/dc/<case>/M<value>.nc: steady averages with errors, run
    metadata, time series, profiles, every jump and bounce of the averaging window, the
    audit's checks and the numerics the run used; bed_variant: that of the bed under the
    run (dc.bed_variant resolved); threshold: {"critical_shields": the numerical PT's Sh_c}
    where the run read its case's PT (else below_threshold is -1, not known)."""
    from ..dc.run import CONVERGED_STATUSES, STATUS_FLAGS

    s, m = result.scalars, result.meta
    # hold_up_target a coordinate like the case's: the run's place in its case's grid
    data = {name: ((), s[name]) for name in _DC_SCALARS if name != "hold_up_target"}
    data.update({name: ((), m[name]) for name in _DC_META})
    checks = result.audit
    data.update({name: ((), checks[name]) for name in DC_AUDIT})
    data.update({name: ((), checks[name]) for name in DC_PAIR_AUDIT if name in checks})
    data.update({name: ((), float(result.options[name])) for name in DC_NUMERICS})
    data.update({name: ((), m[name]) for name in DC_CONTACT})
    data["converged"] = ((), np.int8(m["status"] in CONVERGED_STATUSES))
    data.update(threshold_variables(result.flow.Sh, threshold))
    series = result.series
    for k, name in enumerate(SERIES_COLUMNS):
        if k != S_TIME:
            data[name] = ("series_time", series[:, k])
    for name in _DC_PROFILES:
        data["dc_profile_" + name] = ("dc_profile_height", result.profiles[name])
    jumps, bounces = result.jumps, result.bounces
    data.update({"per_jump_" + name: ("jump", jumps[name]) for name in JUMP_RECORDS})
    collided = result.collisions is not None      # dc.collisions = binary or count
    if collided:
        data.update({name: ((), value) for name, value in result.collisions.items()})
        data["per_jump_collisions"] = ("jump", jumps["collisions"])
    data.update({"per_bounce_" + name: ("bounce", bounces[name])
                 for name in (*BOUNCE_RECORDS, "max_overlap")})
    coords = {SERIES_COLUMNS[S_TIME]: series[:, S_TIME], "dc_profile_height": result.height,
              "jump": np.arange(jumps["end_time"].size), "bounce": np.arange(bounces["time"].size),
              "hold_up_target": s["hold_up_target"]}
    opts = result.options
    ds = make_dataset(data, coords, "DC simulation: one run", config_section,
                      {"family_split_height": opts["family_split_height"],
                       "mode": opts["mode"], "coupling": opts["coupling"],
                       "fluid_origin": opts["fluid_origin"],
                       "fluid_torque": opts.get("fluid_torque", "none"),
                       "fluid_solve": opts.get("fluid_solve", "full"),
                       "bed_variant": bed_variant,
                       "scaling": opts.get("scaling", "fixed"),
                       "k_n_scaling": opts.get("k_n_scaling", "none"),
                       **({"collisions": opts["collisions"]} if collided else {}),
                       **({"replicate": int(config_section["replicate"])}
                          if isinstance(config_section, dict) and "replicate" in config_section
                          else {})},
                      case=(result.flow.St, result.flow.Sh))
    set_flags(ds, "status", STATUS_FLAGS)
    audit_flags(ds)
    return ds


def dc_case_dataset(runs: list[xr.Dataset], config_section, threshold: dict | None = None,
                    law_range: dict | None = None, checks: dict | None = None) -> xr.Dataset:
    """One case's DC runs collected over the M grid (results/dc/<case>.nc): the scalars of
    every run on hold_up_target, their audits and numerics, and their profiles on
    (hold_up_target, height). threshold: the numerical PT's Sh_c ("critical_shields") and
    the analytical one ("analytic_critical_shields"), for below_threshold and Sh over each;
    law_range: {"angles": (lo, hi), "speeds": (lo, hi)} of the impact shots' calibration,
    for each run's impacts_in_law_range; checks: {variant: run Dataset} of the case's
    convergence check (dc_check), compared with the grid's run at the same M."""
    runs = sorted(runs, key=lambda r: float(r["hold_up_target"]))
    targets = np.array([float(r["hold_up_target"]) for r in runs])
    names = [n for n in _DC_SCALARS if n != "hold_up_target"] + list(_DC_META)
    # (the audit, numerics and contact law where every run has them: a file made before
    # the audit has none)
    names += [n for n in (*DC_AUDIT, *DC_PAIR_AUDIT, *DC_NUMERICS, *DC_CONTACT, "converged")
              if runs and all(n in r for r in runs)]
    # (each run's own dtype: status, seed and the counters stay integers)
    data = {name: ("hold_up_target", np.array([r[name].values for r in runs])) for name in names}
    if law_range is not None:
        data["impacts_in_law_range"] = ("hold_up_target", np.array(
            [law_range_fraction(r, law_range["angles"], law_range["speeds"]) for r in runs]))
    Sh = float(runs[0].attrs["Sh"]) if runs else np.nan
    if threshold is not None or not runs:
        data.update(threshold_variables(Sh, threshold))
    n_height = max((r.sizes["dc_profile_height"] for r in runs), default=0)
    height = next((r["dc_profile_height"].values for r in runs
                   if r.sizes["dc_profile_height"] == n_height), np.zeros(0))
    for name in _DC_PROFILES:
        table = np.full((len(runs), n_height), np.nan)
        for k, r in enumerate(runs):
            v = r["dc_profile_" + name].values
            table[k, :v.size] = v
        data["dc_profile_" + name] = (("hold_up_target", "dc_profile_height"), table)
    attrs = {key: runs[0].attrs[key] for key in ("family_split_height", "mode",
                                                 "coupling", "fluid_origin")} if runs else {}
    if runs:    # (a run file made before a switch existed had no fluid torque, no bed variant)
        attrs["fluid_torque"] = runs[0].attrs.get("fluid_torque", "none")
        attrs["bed_variant"] = runs[0].attrs.get("bed_variant", "regular")
        attrs["scaling"] = runs[0].attrs.get("scaling", "fixed")
        attrs["k_n_scaling"] = runs[0].attrs.get("k_n_scaling", "none")
    if law_range is not None:
        attrs["law_range_angles"] = [float(a) for a in law_range["angles"]]
        attrs["law_range_speeds"] = [float(v) for v in law_range["speeds"]]
    coords = {"hold_up_target": targets, "dc_profile_height": height}
    if checks:
        check_data, check_coords = check_variables(runs, checks)
        data.update(check_data)
        coords.update(check_coords)
    ds = make_dataset(data, coords,
                      "DC simulations of one case over the hold-up grid", config_section, attrs,
                      case=(runs[0].attrs["St"], runs[0].attrs["Sh"]) if runs else None)
    from ..dc.run import STATUS_FLAGS

    set_flags(ds, "status", STATUS_FLAGS)
    if "check_status" in ds:
        set_flags(ds, "check_status", STATUS_FLAGS)
    audit_flags(ds)
    return ds


def dc_stability_variables(stability: xr.Dataset, dc: xr.Dataset) -> xr.Dataset:
    """Where each DC run sits relative to the numerical PT branches: its hold-up over the
    fold's, and its flux over the stable branch's flux at that hold-up (NaN beyond the fold)."""
    M = dc["hold_up"].values
    fold = float(stability["numeric_fold_hold_up"])
    q_pt = stable_branch_value(stability["numeric_hold_up"].values, stability["numeric_flux"].values,
                               stability["numeric_stable"].values.astype(bool), M,
                               log_hold_up=False, fold_hold_up=fold)
    with np.errstate(invalid="ignore", divide="ignore"):
        data = {"dc_hold_up": ("dc_run", M), "dc_flux": ("dc_run", dc["flux"].values),
                "dc_hold_up_over_fold": ("dc_run", M / fold if fold > 0 else np.full(M.size, np.nan)),
                "dc_flux_over_stable_pt": ("dc_run", dc["flux"].values / q_pt),
                "dc_beyond_fold": ("dc_run", (M > fold).astype(np.int8)),
                "dc_deposition": ("dc_run", dc["deposition"].values.astype(np.int8))}
    if "converged" in dc:
        data["dc_converged"] = ("dc_run", dc["converged"].values.astype(np.int8))
    out = stability.assign(data).assign_coords(dc_run=np.arange(M.size))
    return annotate(out)


def small_angle_bounces(run: xr.Dataset, max_angle: float = SMALL_IMPACT_ANGLE) -> dict:
    """dc.run.small_angle_statistics of one DC run dataset's per_bounce_* records."""
    get = lambda k: run[f"per_bounce_{k}"].values if f"per_bounce_{k}" in run else None  # noqa: E731
    return small_angle_statistics(get("impact_vx"), get("impact_vy"), get("rebound_vx"),
                                  get("rebound_vy"), get("impact_spin"), get("diameter"), max_angle)


def bounce_restitution(run: xr.Dataset) -> dict:
    """The vertical restitution of one DC run dataset's bounces (every impact angle):
    e_y = mean xi+_y / mean |xi-_y| with its standard error (impacts and rebounds both
    scatter: the delta method of dem.restitution.restitution_statistics) and their mean impact
    angle (degrees)."""
    from ..dem.restitution import STATUS_OK, restitution_statistics

    impact = np.stack([run["per_bounce_impact_vx"].values, run["per_bounce_impact_vy"].values], 1)
    rebound = np.stack([run["per_bounce_rebound_vx"].values, run["per_bounce_rebound_vy"].values], 1)
    stats = restitution_statistics(impact, rebound, np.full(len(impact), STATUS_OK),
                                   impact_varies=True)
    return {"bounce_e_y": stats["e_y"], "bounce_e_y_err": stats["e_y_err"],
            "bounce_impact_angle": stats["impact_angle"]}


register({
    "dc_run": ("1", "index of a DC run of the case (increasing hold-up)"),
    "dc_hold_up": ("rho_p d", "hold-up of a DC run"),
    "dc_flux": ("rho_p d sqrt(g' d)", "flux Q of a DC run"),
    "dc_hold_up_over_fold": ("1", "hold-up of a DC run over the numerical PT's fold hold-up M_max"),
    "dc_flux_over_stable_pt": ("1", "flux of a DC run over the stable numerical PT's flux at its "
                                    "hold-up (NaN beyond the fold)"),
    "dc_beyond_fold": ("1", "the DC run's hold-up exceeds the numerical PT's M_max (1) or not (0)"),
    "dc_deposition": ("1", "the DC run is in the deposition regime (1) or not (0)"),
    "dc_converged": ("1", "the DC run counts as converged (status converged or "
                          "converged_with_warnings): 1, else 0"),
})
