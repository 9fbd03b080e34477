"""The variables of a DC run's validity audit (dc/audit.py), the numerics and contact law
it used, its case's transport thresholds, the rebound law's calibrated range, and the
case's convergence check (dc_check): registered here, written by io.dc's run and case
datasets.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from .variables import LENGTH, TIME, VARIABLES, VELOCITY, register, set_flags


register({
    "contact_overlap_p99": ("1", "99th percentile over the averaging window's bed contacts "
                                 "(bounces) of each one's largest overlap over the particle's "
                                 "diameter"),
    "contact_overlap_max": ("1", "largest overlap of a bed contact over the particle's diameter, "
                                 "whole run"),
    "pair_overlap_p99": ("1", "99th percentile over the averaging window's pair contacts of each "
                              "one's largest overlap over the sum of the radii"),
    "pair_overlap_max": ("1", "largest overlap of a pair contact over the sum of the radii, whole "
                              "run"),
    "contact_travel_p99": ("1", "99th percentile over the averaging window's bed impacts of the "
                                "impact speed times the normal contact time t_c, over d"),
    "contact_travel_max": ("1", "largest impact speed times t_c over d of the averaging window's "
                                "bed impacts"),
    "flights_per_particle": ("1", "mean flight times in the averaging window: its length over "
                                  "the mean flight time of its jumps"),
    "flux_drift": ("1", "difference of the mean flux between the averaging window's halves, in "
                        "standard errors of the difference (block averages)"),
    "flux_block_correlation": ("1", "lag-1 correlation of the averaging window's block means of "
                                    "the flux (correlated blocks make the block errors too small)"),
    "grid_fraction": ("1", "highest particle centre above the fluid origin at a fluid update "
                           "(whole run) over the fluid grid's height"),
    "stalls_cycles": ("1", "stalls by the guard 'cycles' (dc.stall_max_cycles)"),
    "stalls_step_budget": ("1", "stalls by the guard 'step budget' (dc.stall_step_budget)"),
    "stalls_non_finite": ("1", "stalls by a non-finite state (no key applies)"),
    "stalls_speed_bound": ("1", "stalls by the speed bound |v_x| >= max(1e5, 2 St Sh grid_height) "
                                "(no key applies)"),
    "stall_guard": ("1", "the guard of the run's first stall"),
    "stall_time": (TIME, "time of the run's first stall (0: none)"),
    "stall_impact_speed": (VELOCITY, "impact speed of the bounce in which the run's first "
                                     "stall happened"),
    "stall_overlap": ("1", "largest overlap over d of the bounce in which the run's first stall "
                           "happened"),
    **{f"check_{name}": ("1", f"verdict of the audit's {name} check") for name in
       ("overlap", "travel", "flights", "drift", "grid", "stalls")},
    "converged": ("1", "the run counts as converged (status converged or "
                       "converged_with_warnings): 1, else 0"),
    "below_threshold": ("1", "the case's Sh is at or below the numerical PT's transport threshold "
                             "Sh_c (1), above it (0), or not known to this file (-1)"),
    "per_bounce_max_overlap": ("1", "largest overlap of the bounce's contacts over the particle's "
                                    "diameter"),
    # the numerics the run used (with dc.scaling = auto, or dc.k_n_scaling = overlap, not
    # those of the config)
    "grid_height": (LENGTH, "height of the fluid grid the run used"),
    "max_time": (TIME, "time limit the run used"),
    "transient_min": (TIME, "earliest steady-state time the run used"),
    "steady_window": (TIME, "window of the stationarity test the run used"),
    "stall_step_budget": ("1", "step budget of the stall guard the run used (intervals' worth "
                               "of contact steps)"),
    "gamma_t": ("m sqrt(g'/d)", "tangential damping coefficient"),
})
#: the audit's numbers and verdicts in a run file (pair_* only with dc.collisions = binary)
DC_AUDIT = ("contact_overlap_p99", "contact_overlap_max", "contact_travel_p99",
             "contact_travel_max", "flights_per_particle", "flux_drift",
             "flux_block_correlation", "grid_fraction", "stalls_cycles", "stalls_step_budget", "stalls_non_finite",
             "stalls_speed_bound", "stall_guard", "stall_time", "stall_impact_speed",
             "stall_overlap", "check_overlap", "check_travel", "check_flights", "check_drift",
             "check_grid", "check_stalls")
DC_PAIR_AUDIT = ("pair_overlap_p99", "pair_overlap_max")
#: the numerics a run used: its options (dc.scaling resolved) and its contact law (meta)
DC_NUMERICS = ("grid_height", "max_time", "transient_min", "steady_window", "stall_step_budget")
DC_CONTACT = ("k_n", "gamma_n", "gamma_t")


def audit_flags(ds: xr.Dataset) -> None:
    """flag_values / flag_meanings of the audit's verdicts and of the stall guard."""
    from ..dc.audit import CHECK_FLAGS, CHECKS, GUARD_FLAGS

    for name in CHECKS:
        if f"check_{name}" in ds:
            set_flags(ds, f"check_{name}", CHECK_FLAGS)
    if "stall_guard" in ds:
        set_flags(ds, "stall_guard", GUARD_FLAGS)
    if "below_threshold" in ds:
        set_flags(ds, "below_threshold", {-1: "not_known", 0: "above", 1: "below"})
    for name in ("converged",):
        if name in ds:
            set_flags(ds, name, {0: "no", 1: "yes"})


def threshold_variables(Sh: float, threshold: dict | None) -> dict:
    """below_threshold (1, 0; -1 without threshold) and shields_over_critical (NaN without)
    of a case's Sh against the numerical PT's Sh_c (threshold["critical_shields"]), and,
    given threshold["analytic_critical_shields"], Sh over the analytical Sh_c."""
    if threshold is None or not np.isfinite(threshold.get("critical_shields", np.nan)):
        out = {"below_threshold": ((), np.int8(-1)), "shields_over_critical": ((), np.nan)}
    else:
        sh_c = float(threshold["critical_shields"])
        out = {"below_threshold": ((), np.int8(Sh <= sh_c)),
               "shields_over_critical": ((), Sh / sh_c)}
    if threshold is not None and "analytic_critical_shields" in threshold:
        out["shields_over_critical_analytic"] = ((), Sh / float(threshold["analytic_critical_shields"]))
    return out


def law_range_fraction(run: xr.Dataset, angles, speeds) -> float:
    """The fraction of one DC run's bed impacts (its bounces) whose impact angle lies in
    angles = (lowest, highest) degrees and whose impact speed lies in speeds = (lowest,
    highest): the range over which the impact shots calibrated the rebound law (NaN
    without bounces)."""
    vx, vy = run["per_bounce_impact_vx"].values, run["per_bounce_impact_vy"].values
    if vx.size == 0:
        return float("nan")
    speed = np.hypot(vx, vy)
    angle = np.degrees(np.arctan2(-vy, vx))
    inside = ((angle >= angles[0]) & (angle <= angles[1]) & (speed >= speeds[0])
              & (speed <= speeds[1]))
    return float(inside.mean())


register({
    "impacts_in_law_range": ("1", "fraction of the DC run's bed impacts whose angle and speed lie "
                                  "in the impact shots' calibrated range (law_range_angles, "
                                  "law_range_speeds)"),
})


#: the quantities the convergence check of a case (dc_check) compares
CHECK_QUANTITIES = ("flux", "jump_height", "jump_length")
register({
    "check_variant": ("1", "a variant of the case's convergence check: the grid run with a second "
                           "seed, twice n_c, or twice the fluid grid's height"),
    "check_hold_up": ("rho_p d", "hold-up M (the grid's target) of the case's convergence check: "
                                 "the grid's nearest the geometric mean of its hold-ups"),
    "check_status": ("1", "status of the convergence check's run"),
    **{f"check_{q}": (VARIABLES[q][0], f"{VARIABLES[q][1]}, of the convergence check's run")
       for q in CHECK_QUANTITIES},
    **{f"check_{q}_diff": (VARIABLES[q][0], f"{q} of the convergence check's run minus that of "
                                            "the grid's run at check_hold_up")
       for q in CHECK_QUANTITIES},
    **{f"check_{q}_diff_err": (VARIABLES[q][0], f"statistical error of check_{q}_diff: the two "
                                                "runs' block errors in quadrature")
       for q in CHECK_QUANTITIES},
})


def check_variables(runs: list[xr.Dataset], checks: dict) -> tuple[dict, dict]:
    """The convergence check's data and coordinates: for each variant of checks
    ({variant: its run's Dataset}), Q, H, L and their differences from the grid run at the
    same hold_up_target, with errors."""
    variants = list(checks)
    target = float(next(iter(checks.values()))["hold_up_target"])
    grid = next((r for r in runs if float(r["hold_up_target"]) == target), None)
    data = {"check_hold_up": ((), target),
            "check_status": ("check_variant", np.array([int(checks[v]["status"]) for v in variants],
                                                       np.int8))}
    for q in CHECK_QUANTITIES:
        value = np.array([float(checks[v][q]) for v in variants])
        err = np.array([float(checks[v][q + "_err"]) for v in variants])
        base = float(grid[q]) if grid is not None else np.nan
        base_err = float(grid[q + "_err"]) if grid is not None else np.nan
        data[f"check_{q}"] = ("check_variant", value)
        data[f"check_{q}_diff"] = ("check_variant", value - base)
        data[f"check_{q}_diff_err"] = ("check_variant", np.hypot(err, base_err))
    return data, {"check_variant": np.array(variants, dtype=object)}
