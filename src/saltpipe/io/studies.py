"""Dataset builders of the studies beyond the paper's model (results/studies/): the
switch studies (one dc key switched over the main case's grid: fluid_torque, random_bed,
collisions) and the threshold study (the onset of deposition by bisection). They read
the DC run files the studies made and compute no physics."""
from __future__ import annotations

import numpy as np
import xarray as xr

from .dc import SMALL_IMPACT_ANGLE, bounce_restitution, small_angle_bounces
from .netcdf import make_dataset
from .pt import stable_pt_value
from .variables import VARIABLES, VELOCITY, register, set_flags


# --- the switch studies (results/studies/<study>/<case>.nc: fluid_torque, random_bed,
# collisions; saltpipe.config.SWITCH_STUDIES) ------------------------------------------------
#: DC quantities of a switch study, each with its _err from the run files
_SWITCH_STUDY_DC = ("flux", "jump_height", "jump_length", "impact_angle", "impact_speed",
                    "particle_stress_bed")
#: quantities of the stable numerical PT beside them
_SWITCH_STUDY_PT = ("flux", "jump_height", "jump_length", "impact_angle", "impact_speed",
                    "particle_stress_bed", "e")
#: bins of the random-bed study's impact-speed PDFs
IMPACT_SPEED_BINS = 40
#: a switch changes Q when |Q_switched - Q_baseline| exceeds this many standard errors of
#: the difference (the errors of the two runs combined in quadrature)
FLUX_CHANGE_ERRORS = 2.0
register({
    "fluid_torque": ("1", "fluid torque on the spin of the DC particles: none (eq. 2.13, the "
                          "paper's model) or stokes (the spin relaxes towards half the fluid "
                          "vorticity)"),
    "bed_variant": ("1", "the bed under the DC runs: regular (equal diameters, the grid's) or "
                         "random (the bed section's polydispersity); the rebound law is the same"),
    "collisions": ("1", "collisions between moving DC particles: none (the paper's model) or "
                        "binary (the contact law of Table 1 for the pair)"),
    "small_angle_e": ("1", f"restitution e = mean |xi+(0)|/|xi-(0)| of the DC bounces with an "
                           f"impact angle below {SMALL_IMPACT_ANGLE:g} deg"),
    "small_angle_e_err": ("1", "standard error of small_angle_e (bounces taken as independent)"),
    "small_angle_impact_spin": ("1", f"median of omega r / xi_x-(0) at the first touch of the DC "
                                     f"bounces with an impact angle below {SMALL_IMPACT_ANGLE:g} "
                                     "deg (-1: arriving rolling forward)"),
    "small_angle_bounces": ("1", f"number of DC bounces with an impact angle below "
                                 f"{SMALL_IMPACT_ANGLE:g} deg in the averaging window"),
    **{f"pt_stable_{name}": (VARIABLES[name][0], f"stable numerical PT at the DC run's hold-up "
                             f"(NaN outside its stable branch): {VARIABLES[name][1]}")
       for name in _SWITCH_STUDY_PT},
    "impact_speed_bin": (VELOCITY, "centre of an impact-speed bin (geometric: the bins are "
                                   "uniform in log |xi-(0)|)"),
    "impact_speed_edge": (VELOCITY, "edges of the impact-speed bins (bin k between edges k "
                                    "and k + 1)"),
    "impact_speed_pdf_high": ("1/sqrt(g' d)", "PDF of the impact speed |xi-(0)| of the jumps of "
                              "the high family (H >= family_split_height), normalised with the low "
                              "family's so that the two sum to the PDF of all jumps"),
    "impact_speed_pdf_low": ("1/sqrt(g' d)", "PDF of the impact speed |xi-(0)| of the jumps of "
                             "the low family (H < family_split_height), normalised with the high "
                             "family's"),
    "impact_speed_peak_high": (VELOCITY, "impact speed at the largest bin of the high family's PDF"),
    "impact_speed_peak_low": (VELOCITY, "impact speed at the largest bin of the low family's PDF"),
    "impact_speed_mean_high": (VELOCITY, "mean impact speed of the high family's jumps"),
    "impact_speed_mean_low": (VELOCITY, "mean impact speed of the low family's jumps"),
    "bounce_e_y": ("1", "vertical restitution e_y = mean xi+_y / mean |xi-_y| of the DC run's "
                        "bounces in the averaging window (every impact angle)"),
    "bounce_e_y_err": ("1", "standard error of bounce_e_y (delta method; bounces taken as "
                            "independent)"),
    "bounce_impact_angle": (VARIABLES["impact_angle"][0],
                            "mean impact angle of the DC run's bounces in the averaging window"),
    "flux_change": (VARIABLES["flux"][0],
                    "flux of the switched run minus the grid's run at the same hold-up"),
    "flux_change_err": (VARIABLES["flux"][0], "standard error of flux_change (the two runs' "
                                              "errors in quadrature)"),
    "flux_changed": ("1", f"|flux_change| > {FLUX_CHANGE_ERRORS:g} flux_change_err, or the switched "
                          "run has no steady flux where the grid's has one (1), or not (0)"),
    "flux_changed_from": (VARIABLES["hold_up"][0], "the smallest hold-up of the study from which "
                          "on the switch changes the flux at every larger hold-up (flux_changed); "
                          "NaN if it does so at none"),
})


def switch_study_dataset(study: str, key: str, arms: dict[str, list[xr.Dataset]],
                         numeric: xr.Dataset | None, config_section) -> xr.Dataset:
    """A switch study of one case (results/studies/<study>/<case>.nc): its DC runs in two
    arms, arms = {label: runs}, the baseline (the case's own grid runs) first, then the
    runs with dc.<key> switched, on (key, hold_up_target), and the stable numerical PT at
    the same hold-ups. Each arm's runs must say they were made with that arm's setting
    (the run's attribute `key`), at the same hold-ups. Beside the common quantities:
    random_bed the impact-speed PDFs of both families, collisions the collision rate and
    the fraction of jumps with a collision, and every study where the switch changes Q."""
    labels = list(arms)
    arms = {a: sorted(runs, key=lambda r: float(r["hold_up_target"])) for a, runs in arms.items()}
    targets = np.array([float(r["hold_up_target"]) for r in arms[labels[0]]])
    for arm, runs in arms.items():
        got = np.array([float(r["hold_up_target"]) for r in runs])
        if got.shape != targets.shape or not np.array_equal(got, targets):
            raise ValueError(f"{study} study: the {arm} runs have hold-ups {got.tolist()}, "
                             f"the {labels[0]} runs {targets.tolist()}")
        made = {_run_setting(r, key) for r in runs}
        if made - {arm}:
            raise ValueError(f"{study} study: a run of the {arm} arm was made with "
                             f"{key} = {', '.join(sorted(made - {arm}))}")
    dims = (key, "hold_up_target")

    def table(fn):
        return np.array([[fn(r) for r in arms[a]] for a in labels], dtype=float)

    data = {}
    for name in ("hold_up", *[n + s for n in _SWITCH_STUDY_DC for s in ("", "_err")],
                 "jump_count", "status", "deposition", "frozen_fraction", "high_family_fraction",
                 "wall_time", "contact_steps", "flight_steps", "seed"):
        data[name] = (dims, table(lambda r, name=name: float(r[name])))
    small = {a: [small_angle_bounces(r) for r in arms[a]] for a in labels}
    for name in ("small_angle_e", "small_angle_e_err", "small_angle_impact_spin",
                 "small_angle_bounces"):
        data[name] = (dims, np.array([[row[name] for row in small[a]] for a in labels], float))
    for name, kind in (("status", np.int8), ("deposition", np.int8),
                       ("small_angle_bounces", np.int64), ("jump_count", np.int64),
                       ("contact_steps", np.int64), ("flight_steps", np.int64), ("seed", np.int64)):
        data[name] = (dims, data[name][1].astype(kind))
    at = data["hold_up"][1][0]     # (the same particles in both arms: the same seeds)
    for name in _SWITCH_STUDY_PT:
        data[f"pt_stable_{name}"] = ("hold_up_target", stable_pt_value(numeric, name, at))
    flux, err = data["flux"][1], data["flux_err"][1]
    change = flux[1] - flux[0]
    change_err = np.where(np.isfinite(change), np.hypot(err[1], err[0]), np.nan)
    # (a switched run without a steady flux where the grid's has one, e.g. a runaway, is
    # changed too: the switch took the steady state away)
    with np.errstate(invalid="ignore"):
        changed = (np.abs(change) > FLUX_CHANGE_ERRORS * change_err) \
            | (~np.isfinite(flux[1]) & np.isfinite(flux[0]))
    data["flux_change"] = ("hold_up_target", change)
    data["flux_change_err"] = ("hold_up_target", change_err)
    data["flux_changed"] = ("hold_up_target", changed.astype(np.int8))
    data["flux_changed_from"] = ((), _changed_from(targets, changed))
    coords = {key: np.array(labels, dtype=object), "hold_up_target": targets}
    if study == "collisions":
        for name in ("collision_rate", "collision_jump_fraction"):   # (none: 0 by construction)
            data[name] = (dims, table(lambda r, name=name: float(r[name]) if name in r else 0.0))
    if study == "random_bed":
        edges = _impact_speed_edges([r for a in labels for r in arms[a]])
        coords["impact_speed_bin"] = ("impact_speed_bin", np.sqrt(edges[:-1] * edges[1:]))
        coords["impact_speed_edge"] = ("impact_speed_edge", edges)
        families = {a: [_impact_speed_families(r, edges) for r in arms[a]] for a in labels}
        for name in ("pdf_high", "pdf_low", "peak_high", "peak_low", "mean_high", "mean_low"):
            values = np.array([[row[name] for row in families[a]] for a in labels], float)
            data[f"impact_speed_{name}"] = ((*dims, "impact_speed_bin")[:values.ndim], values)
        # (the bed's own rebound: the DC runs' contacts, not the law fitted on the regular bed)
        bounces = {a: [bounce_restitution(r) for r in arms[a]] for a in labels}
        for name in ("bounce_e_y", "bounce_e_y_err", "bounce_impact_angle"):
            data[name] = (dims, np.array([[row[name] for row in bounces[a]] for a in labels], float))
    from ..dem.bounce import SPIN_RATE_PER_DRAG

    first = arms[labels[0]][0].attrs if arms[labels[0]] else {}
    St = float(first.get("St", np.nan))
    attrs = {"study": study, "switched_key": f"dc.{key}", "small_impact_angle": SMALL_IMPACT_ANGLE,
             "flux_change_errors": FLUX_CHANGE_ERRORS,
             "family_split_height": float(first.get("family_split_height", np.nan)),
             "pt_rebound_source": numeric.attrs.get("rebound_source", "") if numeric is not None else ""}
    if study == "fluid_torque":
        attrs["spin_relaxation_rate"] = SPIN_RATE_PER_DRAG * 18.0 / St   # C_D = 18/St
    ds = make_dataset(data, coords, f"DC runs with dc.{key} = {' and '.join(labels)}, beside the "
                      "stable numerical PT", config_section, attrs,
                      case=(St, first["Sh"]) if first else None)
    from ..dc.run import STATUS_FLAGS

    set_flags(ds, "status", STATUS_FLAGS)
    return ds


def _run_setting(run: xr.Dataset, key: str) -> str:
    """The run's dc.<key> as its file says (files from before a switch existed: its default)."""
    return str(run.attrs.get(key, {"collisions": "none", "bed_variant": "regular",
                                   "fluid_torque": "none"}.get(key, "")))


def _changed_from(hold_ups: np.ndarray, changed: np.ndarray) -> float:
    """The smallest hold-up from which on `changed` holds at every larger one (NaN: none)."""
    if changed.size == 0 or not changed[-1]:
        return float("nan")
    k = changed.size - 1
    while k > 0 and changed[k - 1]:
        k -= 1
    return float(hold_ups[k])


def _impact_speed_edges(runs: list[xr.Dataset], bins: int = IMPACT_SPEED_BINS) -> np.ndarray:
    """Shared edges, uniform in log speed, over every jump of the runs."""
    speeds = np.concatenate([np.asarray(r["per_jump_impact_speed"].values, float)
                             for r in runs if "per_jump_impact_speed" in r] or [np.empty(0)])
    speeds = speeds[np.isfinite(speeds) & (speeds > 0)]
    low, high = (speeds.min(), speeds.max()) if speeds.size else (0.1, 10.0)
    if high <= low * 1.0001:
        low, high = low / 1.1, high * 1.1
    return np.geomspace(low, high * (1 + 1e-9), bins + 1)


def _impact_speed_families(run: xr.Dataset, edges: np.ndarray) -> dict:
    """The impact-speed PDFs of the run's two jump families on `edges` (normalised together:
    they sum to the PDF of all the jumps, as in figure 9), each family's peak (the centre of
    its largest bin) and mean; NaN for a family without jumps."""
    speed = np.asarray(run["per_jump_impact_speed"].values, float)
    family = np.asarray(run["per_jump_family"].values)
    ok = np.isfinite(speed) & (speed > 0)
    speed, family = speed[ok], family[ok]
    centres, widths = np.sqrt(edges[:-1] * edges[1:]), np.diff(edges)
    out = {}
    for name, fam in (("high", 1), ("low", 0)):
        v = speed[family == fam]
        counts = np.histogram(v, edges)[0].astype(float)
        out[f"pdf_{name}"] = counts / (max(speed.size, 1) * widths)
        out[f"peak_{name}"] = float(centres[np.argmax(counts)]) if v.size else float("nan")
        out[f"mean_{name}"] = float(v.mean()) if v.size else float("nan")
    return out


# --- the threshold study (studies.threshold) ---------------------------------------------
_THRESHOLD_RUN = ("hold_up", "frozen_fraction", "deposition", "flux", "flux_err", "status",
                  "wall_time", "seed")
register({
    "threshold_run": ("1", "index of a DC run of the threshold study (increasing M, then replicate)"),
    "bisection_step": ("1", "step k of the bisection (1: the first midpoint's runs)"),
    "replicate": ("1", "replicate r of a study's DC run at one hold-up: its seed is "
                       "config.run_seed of dc.seed, the case, M and r (r = 0: the grid run's seed)"),
    "step_hold_up": ("rho_p d", "bisection step: the bracket's midpoint M where its runs were made "
                                "(rounded to its canonical name)"),
    "step_seeds": ("1", "bisection step: runs (replicates 0 .. n-1) at its midpoint"),
    "step_frozen_fraction": ("1", "bisection step: seed mean of the runs' frozen fraction"),
    "step_frozen_fraction_err": ("1", "standard error of step_frozen_fraction (seed spread / sqrt(n))"),
    "step_decision": ("1", "bisection step: the seed mean below or above dc.deposition_fraction by "
                           "more than two standard errors, or undecided"),
    "bracket_lower": ("rho_p d", "lower end of the bisection bracket after the step (no deposition)"),
    "bracket_upper": ("rho_p d", "upper end of the bisection bracket after the step (deposition)"),
    "critical_hold_up": ("rho_p d", "onset of deposition M_c: the midpoint of the final bracket"),
    "critical_hold_up_err": ("rho_p d", "error of critical_hold_up: the final bracket's half-width"),
    "threshold_outcome": ("1", "how the bisection ended (below_bracket/above_bracket: every decision "
                               "went one way, the onset may lie outside the initial bracket)"),
    "point_hold_up": ("rho_p d", "a hold-up of the study's or the grid's DC runs"),
    "point_runs": ("1", "DC runs at point_hold_up"),
    "point_flux": ("rho_p d sqrt(g' d)", "mean flux Q of the runs at point_hold_up"),
    "point_flux_err": ("rho_p d sqrt(g' d)", "error of point_flux: the larger of the seed spread's "
                                             "standard error and the runs' own errors combined"),
    "point_frozen_fraction": ("1", "mean frozen fraction of the runs at point_hold_up"),
    "point_frozen_fraction_err": ("1", "standard error of point_frozen_fraction (seed spread / "
                                       "sqrt(runs); 0 for one run)"),
    "point_deposition": ("1", "fraction of the runs at point_hold_up flagged as deposition"),
    "point_from_grid": ("1", "the point is a run of the case's fixed DC grid (1) or of the study (0)"),
    "point_in_fit": ("1", "the point is one of those of the quadratic fit of Q(M) (1) or not (0)"),
    "flux_fit_power": ("1", "power of ln M of a coefficient of the quadratic fit"),
    "flux_fit_coefficient": ("rho_p d sqrt(g' d)", "coefficients c_k of the weighted fit "
                                                   "Q = c0 + c1 ln M + c2 (ln M)^2 around the largest Q"),
    "flux_fit_status": ("1", "how the quadratic fit of Q(M) ended"),
    "largest_flux_hold_up": ("rho_p d", "M of the largest flux: the vertex of the quadratic fit"),
    "largest_flux_hold_up_err": ("rho_p d", "error of largest_flux_hold_up (the fit's covariance, "
                                            "propagated linearly)"),
    "largest_flux": ("rho_p d sqrt(g' d)", "the fitted flux Q at largest_flux_hold_up"),
    "pt_fold_hold_up": ("rho_p d", "fold hold-up M_max of the case's numerical PT "
                                   "(results/pt_numeric/<case>.nc fold_hold_up)"),
})


def threshold_study_dataset(state: dict, runs: list[xr.Dataset], grid: xr.Dataset | None,
                            numeric: xr.Dataset | None, points: dict, fit: dict,
                            critical: tuple[float, float], config_section) -> xr.Dataset:
    """The threshold study of one case: every run made (on threshold_run), the bisection's
    steps (on bisection_step: midpoint, seeds, seed mean and error of the frozen fraction,
    decision, bracket after), M_c +- error from the final bracket, the points of Q(M) (the
    study's and the grid's runs, seed means, on flux_point) with the quadratic fit around
    the largest Q and its vertex, and the PT fold M_max. state: the last bisection state
    (dc.threshold), points and fit: as dc.threshold.seed_means / quadratic_maximum give
    them (points a dict of the point_* arrays without the prefix)."""
    from ..dc.run import STATUS_FLAGS
    from ..dc.threshold import DECISIONS, DECISION_SIGMAS, FIT_STATUS, OUTCOMES

    runs = sorted(runs, key=lambda r: (float(r["hold_up_target"]), int(r.attrs.get("replicate", 0))))
    data = {name: ("threshold_run", np.array([r[name].values for r in runs]).reshape(-1))
            for name in _THRESHOLD_RUN}
    data["replicate"] = ("threshold_run", np.array([int(r.attrs.get("replicate", 0)) for r in runs],
                                                   dtype=np.int64))
    history = state["history"]
    step = {"step_hold_up": "midpoint", "step_seeds": "seeds",
            "step_frozen_fraction": "frozen_fraction_mean",
            "step_frozen_fraction_err": "frozen_fraction_err"}
    for name, key in step.items():
        data[name] = ("bisection_step", np.array([h[key] for h in history], dtype=float))
    data["step_seeds"] = ("bisection_step", data["step_seeds"][1].astype(np.int64))
    data["step_decision"] = ("bisection_step", np.array([DECISIONS[h["decision"]] for h in history],
                                                        dtype=np.int8))
    data["bracket_lower"] = ("bisection_step", np.array([h["bracket"][0] for h in history], float))
    data["bracket_upper"] = ("bisection_step", np.array([h["bracket"][1] for h in history], float))
    data["critical_hold_up"] = ((), float(critical[0]))
    data["critical_hold_up_err"] = ((), float(critical[1]))
    data["threshold_outcome"] = ((), np.int8(OUTCOMES[state["outcome"]]))
    for name in ("runs", "flux", "flux_err", "frozen_fraction", "frozen_fraction_err",
                 "deposition", "from_grid"):
        data["point_" + name] = ("point_hold_up", np.asarray(points[name]))
    data["point_in_fit"] = ("point_hold_up", np.asarray(fit["used"], dtype=np.int8))
    data["point_from_grid"] = ("point_hold_up", data["point_from_grid"][1].astype(np.int8))
    data["flux_fit_coefficient"] = ("flux_fit_power", np.asarray(fit["coefficients"], float))
    data["flux_fit_status"] = ((), np.int8(FIT_STATUS[fit["status"]]))
    data["largest_flux_hold_up"] = ((), float(fit["hold_up"]))
    data["largest_flux_hold_up_err"] = ((), float(fit["hold_up_err"]))
    data["largest_flux"] = ((), float(fit["flux"]))
    fold = (float(numeric["fold_hold_up"]) if numeric is not None and "fold_hold_up" in numeric
            else np.nan)
    data["pt_fold_hold_up"] = ((), fold)
    first = runs[0].attrs if runs else (grid.attrs if grid is not None else {})
    coords = {"threshold_run": np.arange(len(runs)),
              "bisection_step": np.arange(1, len(history) + 1),
              "point_hold_up": np.asarray(points["hold_up"], float),
              "flux_fit_power": np.arange(3)}
    ds = make_dataset(
        data, coords,
        "Onset of deposition by bisection in M, and the M of the largest flux", config_section,
        {"initial_state": "every run starts as the grid's: a row of particles at rest near the "
                          "bed (dc.initial_height, dc.initial_spacing); the deposition regime "
                          "may depend on the initial state (paper, section 2.3)",
         "initial_bracket_lower": float(state["initial_bracket"][0]),
         "initial_bracket_upper": float(state["initial_bracket"][1]),
         "tolerance": float(state["tolerance"]), "seeds": int(state["seeds"]),
         "max_seeds": int(state["max_seeds"]), "max_steps": int(state["max_steps"]),
         "deposition_fraction": float(state["deposition_fraction"]),
         "decision_sigmas": float(DECISION_SIGMAS),
         "replicate_seed": "replicate r runs with config.run_seed(dc.seed, case, M, r); r = 0 "
                           "has the seed of a grid run at the same M"},
        case=(first["St"], first["Sh"]) if first else None)
    set_flags(ds, "status", STATUS_FLAGS)
    set_flags(ds, "step_decision", {v: k for k, v in DECISIONS.items()})
    set_flags(ds, "threshold_outcome", {v: k for k, v in OUTCOMES.items()})
    set_flags(ds, "flux_fit_status", {v: k for k, v in FIT_STATUS.items()})
    return ds
