"""The validity audit of one DC run: each check's measured number and its verdict.

A DC run resolves its contacts with a soft spring (Table 1's k_n), integrates to a steady
state judged in time units, and solves the fluid on a grid of finite height; each is sound
only within bounds that a new (St, Sh) can leave. The audit measures, from the run's own
records:

- overlap: the largest overlap of each contact over d (a bed contact: over the particle's
  diameter, one bounce is one contact; a pair contact, with dc.collisions = binary: over
  the sum of the radii); its 99th percentile over the averaging window's contacts is held
  against dc.audit.overlap_warn and overlap_fail (a linear spring's overlap, of order
  v_n sqrt(m / k_n), grows with the impact speed: past a few per cent of d the contact
  is no longer the small-deformation contact of Table 1), the largest of the whole run is
  stored beside it;
- travel: how far a bed impact carries the particle during one normal contact time t_c,
  |xi-| t_c / d; its 99th percentile over the window's bounces against dc.audit.travel_warn
  and travel_fail. A grazing impact has a small normal speed, hence a small overlap, but at
  a speed of hundreds it slides a good part of a bed sphere's width while in contact, and
  its rebound then depends on k_n: the impact shots at 3 degrees lose 5 % of e_y between
  speeds 20 and 50 (travels 0.02 and 0.05) and 30 % at 200 (0.2) with Table 1's k_n;
- flights: the mean flight times the averaging window holds, its length over the mean
  flight time of its jumps, against dc.audit.min_flights (a steady state judged over a
  window of a few flights is not one);
- drift: the difference of the mean flux between the halves of the window, in standard
  errors of that difference (block averages of each half), against dc.audit.drift_sigmas;
  beside it, the lag-1 correlation of the window's block means (no bound: blocks that are
  correlated make the block errors, and this standard error, too small by about
  sqrt((1 + rho) / (1 - rho)));
- grid: the highest particle centre above the fluid origin at a fluid update over the
  whole run, over dc.grid_height, against dc.audit.grid_fraction_warn (above the grid the
  fluid is the undisturbed flow's linear extension);
- stalls: the particle-intervals taken out by each of the kernel's guards (a stall makes
  the run failed_stalled_particles).

A check's verdict is CHECK_PASS, CHECK_WARN, CHECK_FAIL or CHECK_NOT_MEASURED (too few
records: a window without jumps has no flight time, one of fewer than four blocks no
drift). This module does no I/O.
"""
from __future__ import annotations

import math

import numpy as np

from ..params import AuditBounds
from . import kernel

CHECK_PASS, CHECK_WARN, CHECK_FAIL, CHECK_NOT_MEASURED = 0, 1, 2, 3
CHECK_FLAGS = {CHECK_PASS: "pass", CHECK_WARN: "warning", CHECK_FAIL: "failed",
               CHECK_NOT_MEASURED: "not_measured"}
#: the checks, by the name of their verdict variable (check_<name>)
CHECKS = ("overlap", "travel", "flights", "drift", "grid", "stalls")
#: the percentile of the contacts' largest overlaps held against the bounds
OVERLAP_PERCENTILE = 99.0
#: the kernel's stall guards by name, with the key that moves each (None: no key applies)
GUARDS = {kernel.GUARD_CYCLES: ("cycles", "dc.stall_max_cycles"),
          kernel.GUARD_BUDGET: ("step budget", "dc.stall_step_budget"),
          kernel.GUARD_NONFINITE: ("non-finite state", None),
          kernel.GUARD_SPEED: (f"speed bound |v_x| >= max({kernel.SPEED_BOUND:g}, 2 St Sh "
                               "grid_height)", None)}
#: the guards' codes as flags of an output variable (0: no stall)
GUARD_FLAGS = {0: "none", kernel.GUARD_CYCLES: "cycles", kernel.GUARD_BUDGET: "step_budget",
               kernel.GUARD_NONFINITE: "non_finite", kernel.GUARD_SPEED: "speed_bound"}
#: each guard's counter, by the name of its output variable
GUARD_VARIABLES = {"stalls_cycles": kernel.C_STALL_CYCLES,
                   "stalls_step_budget": kernel.C_STALL_BUDGET,
                   "stalls_non_finite": kernel.C_STALL_NONFINITE,
                   "stalls_speed_bound": kernel.C_STALL_SPEED}


def percentile(values: np.ndarray, q: float = OVERLAP_PERCENTILE) -> float:
    """The q-th percentile of the finite values (linear interpolation); NaN if none."""
    values = np.asarray(values, float)
    values = values[np.isfinite(values)]
    return float(np.percentile(values, q)) if values.size else math.nan


def half_drift(block_flux: np.ndarray) -> float:
    """|mean of the second half - mean of the first half| of the window's block means, in
    standard errors of that difference (each half's from its blocks' spread); NaN with
    fewer than two blocks in a half, inf where both halves have no spread but differ."""
    block_flux = np.asarray(block_flux, float)
    block_flux = block_flux[np.isfinite(block_flux)]
    half = block_flux.size // 2
    if half < 2:
        return math.nan
    first, second = block_flux[:half], block_flux[-half:]
    diff = abs(second.mean() - first.mean())
    se = math.sqrt(first.var(ddof=1) / half + second.var(ddof=1) / half)
    if se == 0.0:
        return 0.0 if diff == 0.0 else math.inf
    return float(diff / se)


def block_correlation(block_flux: np.ndarray) -> float:
    """The lag-1 correlation of the window's block means of the flux; NaN with fewer than
    three blocks or no spread."""
    values = np.asarray(block_flux, float)
    values = values[np.isfinite(values)]
    if values.size < 3:
        return math.nan
    a, b = values[:-1] - values.mean(), values[1:] - values.mean()
    denominator = float(np.sum((values - values.mean()) ** 2))
    return float(np.sum(a * b) / denominator) if denominator > 0 else math.nan


def _level(value: float, warn: float, fail: float = math.inf) -> int:
    if not math.isfinite(value) and not value == math.inf:
        return CHECK_NOT_MEASURED
    return CHECK_FAIL if value > fail else CHECK_WARN if value > warn else CHECK_PASS


def run_audit(bounds: AuditBounds, *, bed_overlaps, pair_overlaps, travels, audit_record,
              counters, window_time: float, flight_times, block_flux, grid_height: float) -> dict:
    """The checks of one run (module docstring). bed_overlaps, pair_overlaps: the largest
    overlap over d of each contact of the averaging window (per bounce, per pair contact;
    None without collisions); travels: |xi-| t_c / d of each bounce of the window;
    audit_record: the kernel's audit array (kernel.X_*);
    counters: the kernel's counters; window_time: the window's length; flight_times: its
    jumps' durations; block_flux: its block means of the flux. Returns the measured numbers
    and verdicts (check_<name>) by output name."""
    record = np.asarray(audit_record, float)
    out = {"contact_overlap_p99": percentile(bed_overlaps),
           "contact_overlap_max": float(record[kernel.X_BED_OVERLAP])}
    worst = out["contact_overlap_p99"]
    if pair_overlaps is not None:
        out["pair_overlap_p99"] = percentile(pair_overlaps)
        out["pair_overlap_max"] = float(record[kernel.X_PAIR_OVERLAP])
        worst = np.nanmax([worst, out["pair_overlap_p99"], -math.inf])
        worst = math.nan if worst == -math.inf else float(worst)
    travels = np.asarray(travels, float)
    out["contact_travel_p99"] = percentile(travels)
    out["contact_travel_max"] = float(np.max(travels)) if travels.size else math.nan
    flight_times = np.asarray(flight_times, float)
    mean_flight = float(flight_times.mean()) if flight_times.size else math.nan
    flights = window_time / mean_flight if mean_flight > 0 else (
        0.0 if window_time > 0 else math.nan)
    out["flights_per_particle"] = flights
    out["flux_drift"] = half_drift(block_flux)
    out["flux_block_correlation"] = block_correlation(block_flux)
    out["grid_fraction"] = float(record[kernel.X_TOP]) / grid_height
    stalls = {name: int(counters[k]) for name, k in GUARD_VARIABLES.items()}
    out.update(stalls)
    out["check_overlap"] = _level(worst, bounds.overlap_warn, bounds.overlap_fail)
    out["check_travel"] = _level(out["contact_travel_p99"], bounds.travel_warn, bounds.travel_fail)
    # (fewer flights than the bound warns; a window with no jump at all holds 0 flights)
    out["check_flights"] = (CHECK_NOT_MEASURED if not math.isfinite(flights)
                            else CHECK_WARN if flights < bounds.min_flights else CHECK_PASS)
    out["check_drift"] = _level(out["flux_drift"], bounds.drift_sigmas)
    out["check_grid"] = _level(out["grid_fraction"], bounds.grid_fraction_warn)
    out["check_stalls"] = CHECK_FAIL if sum(stalls.values()) else CHECK_PASS
    return out


def verdict_counts(checks: dict) -> tuple[int, int]:
    """(warnings, failures) among the check_<name> verdicts of run_audit."""
    levels = [checks[f"check_{name}"] for name in CHECKS]
    return levels.count(CHECK_WARN), levels.count(CHECK_FAIL)


def describe(checks: dict, bounds: AuditBounds, grid_height: float) -> list[str]:
    """One sentence per check that warned or failed: its number, its bound and the key
    that moves it."""
    lines = []
    level = {CHECK_WARN: "warning", CHECK_FAIL: "failed"}
    worst = max(checks["contact_overlap_p99"], checks.get("pair_overlap_p99", -math.inf))
    if checks["check_overlap"] in level:
        lines.append(f"overlap {level[checks['check_overlap']]}: the {OVERLAP_PERCENTILE:g}th "
                     f"percentile of the contacts' largest overlap is {worst:.3g} d (largest "
                     f"{checks['contact_overlap_max']:.3g} d), past dc.audit.overlap_"
                     f"{'fail' if checks['check_overlap'] == CHECK_FAIL else 'warn'} = "
                     f"{bounds.overlap_fail if checks['check_overlap'] == CHECK_FAIL else bounds.overlap_warn:g}: "
                     "the contacts are too soft for these impact speeds (contact.k_n, or "
                     "dc.k_n_scaling = overlap for the DC runs alone)")
    if checks["check_travel"] in level:
        bound = bounds.travel_fail if checks["check_travel"] == CHECK_FAIL else bounds.travel_warn
        lines.append(f"travel {level[checks['check_travel']]}: the {OVERLAP_PERCENTILE:g}th "
                     f"percentile of the bed impacts' travel in a contact time is "
                     f"{checks['contact_travel_p99']:.3g} d, past dc.audit.travel_"
                     f"{'fail' if checks['check_travel'] == CHECK_FAIL else 'warn'} = {bound:g}: "
                     "the rebounds depend on k_n at these impact speeds (contact.k_n, or "
                     "dc.k_n_scaling = overlap for the DC runs alone)")
    if checks["check_flights"] == CHECK_WARN:
        lines.append(f"flights warning: the averaging window holds "
                     f"{checks['flights_per_particle']:.3g} mean flight times, fewer than "
                     f"dc.audit.min_flights = {bounds.min_flights:g} (dc.averaging_time, or "
                     "dc.scaling = auto)")
    if checks["check_drift"] == CHECK_WARN:
        lines.append(f"drift warning: the flux of the window's two halves differs by "
                     f"{checks['flux_drift']:.3g} standard errors, more than dc.audit."
                     f"drift_sigmas = {bounds.drift_sigmas:g} (not yet steady: "
                     "dc.transient_min, dc.averaging_time, or dc.scaling = auto)")
    if checks["check_grid"] == CHECK_WARN:
        lines.append(f"grid warning: a particle rose to {checks['grid_fraction']:.3g} of the "
                     f"fluid grid (dc.grid_height = {grid_height:g}), past dc.audit."
                     f"grid_fraction_warn = {bounds.grid_fraction_warn:g} (dc.grid_height, "
                     "or dc.scaling = auto)")
    return lines


def stall_message(audit_record, counters) -> str:
    """What stalled the run's particles: each guard's count, and for the first stall the
    guard, its time, the impact speed and the overlap of the bounce it stalled in, and
    the key that moves the guard (or that none does)."""
    record = np.asarray(audit_record, float)
    counts = ", ".join(f"{GUARDS[g][0]} {int(counters[kernel.GUARD_COUNTERS[g]])}"
                       for g in GUARDS if counters[kernel.GUARD_COUNTERS[g]])
    guard = int(record[kernel.X_STALL_GUARD])
    if guard not in GUARDS:
        return f"{int(counters[kernel.C_STALLS])} particle-intervals stalled ({counts})"
    name, key = GUARDS[guard]
    overlap = record[kernel.X_STALL_OVERLAP]
    if guard == kernel.GUARD_CYCLES and overlap == 0.0:
        remedy = ("its bounce never took a contact step: a touch and a separation at once, "
                  "over and over (a kernel fault: report it; raising dc.stall_max_cycles "
                  "only delays the stall)")
    elif key is not None:
        remedy = f"raise {key}"
        if overlap > 0.05:
            remedy += (" if the work is genuine; with an overlap this large the contact is "
                       "too soft for the impact (contact.k_n, or dc.k_n_scaling = overlap)")
    else:
        remedy = "no key applies (a state the integration cannot carry: report it)"
    return (f"{int(counters[kernel.C_STALLS])} particle-intervals stalled ({counts}); the first "
            f"at t = {record[kernel.X_STALL_T]:.6g}, particle {int(record[kernel.X_STALL_P])}, "
            f"by the guard '{name}', in a bounce with impact speed "
            f"{record[kernel.X_STALL_IMPACT_SPEED]:.4g} and largest overlap {overlap:.3g} d "
            f"(speed then {record[kernel.X_STALL_SPEED]:.4g}): {remedy}")
