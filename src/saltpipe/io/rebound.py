"""Datasets of the impact shots and the rebound law: shots, law, sensitivity, robustness,
the shot work-precision study and the LAMMPS cross-check.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from .netcdf import make_dataset, provenance
from .variables import LENGTH, RATE, STRESS, TIME, VARIABLES, VELOCITY, annotate, register, set_flags


def shots_dataset(sets, config_section, attrs) -> xr.Dataset:
    """Per-shot results of an impact-shot campaign (results/rebound/shots.nc)."""
    from ..dem.bounce import STATUS_FLAGS

    dims = ("nominal_angle", "shot")
    count = min(s.status.size for s in sets)
    stack = lambda f: np.array([f(s)[:count] for s in sets])  # noqa: E731
    ds = make_dataset(
        {"intercept_x": (dims, stack(lambda s: s.intercept_x)),
         "impact_x": (dims, stack(lambda s: s.impact_position[:, 0])),
         "impact_y": (dims, stack(lambda s: s.impact_position[:, 1])),
         "shot_status": (dims, stack(lambda s: s.status)),
         "impact_vx": (dims, stack(lambda s: s.impact[:, 0])),
         "impact_vy": (dims, stack(lambda s: s.impact[:, 1])),
         "rebound_vx": (dims, stack(lambda s: s.rebound[:, 0])),
         "rebound_vy": (dims, stack(lambda s: s.rebound[:, 1])),
         "rebound_spin": (dims, stack(lambda s: s.rebound[:, 2])),
         "contacts": (dims, stack(lambda s: s.contacts)),
         "contact_steps": (dims, stack(lambda s: s.steps)),
         "wall_time": ("nominal_angle", np.array([s.wall_time for s in sets]))},
        {"nominal_angle": [s.angle for s in sets], "shot": np.arange(count)},
        "Impact shots on the rigid bumpy bed", config_section, attrs)
    set_flags(ds, "shot_status", STATUS_FLAGS)
    return ds


def shot_sets_from_dataset(ds: xr.Dataset):
    """The ShotSets of a shots.nc dataset (inverse of shots_dataset)."""
    from ..dem.shots import ShotSet

    sets = []
    for i, angle in enumerate(ds["nominal_angle"].values):
        row = ds.isel(nominal_angle=i)
        sets.append(ShotSet(
            angle=float(angle), speed=float(ds.attrs["shot_speed"]),
            intercept_x=row["intercept_x"].values, status=row["shot_status"].values,
            impact=np.stack([row["impact_vx"].values, row["impact_vy"].values], -1),
            rebound=np.stack([row["rebound_vx"].values, row["rebound_vy"].values,
                              row["rebound_spin"].values], -1),
            contacts=row["contacts"].values, steps=row["contact_steps"].values,
            wall_time=float(row["wall_time"]),
            impact_position=np.stack([row["impact_x"].values, row["impact_y"].values], -1),
            incoming_spin=float(ds.attrs.get("incoming_spin", 0.0))))
    return sets


_PER_ANGLE = ("e", "e_err", "e_vec", "e_vec_err", "e_y", "e_y_err", "impact_speed",
              "rebound_angle", "rebound_angle_std", "shots_ok", "shots_failed")


register({
    "curve_angle": ("degree", "impact angle theta of the law curves"),
    "law_e_curve": ("1", "e(theta) of the fitted law (a - b sin theta)"),
    "law_e_y_curve": ("1", "e_y(theta) of the fitted law (a_y / sqrt(sin theta) - b_y)"),
    "paper_e_curve": ("1", "e(theta) of the paper's law"),
    "paper_e_y_curve": ("1", "e_y(theta) of the paper's law"),
    "dc_angle_bin": ("1", "index of an impact-angle bin of the DC run's bed impacts"),
    "dc_impact_angle": ("degree", "mean impact angle of the DC bed impacts in the bin"),
    "dc_e_vec": ("1", "mean-vector restitution e_vec of the DC bed impacts in the bin"),
    "dc_e_vec_err": ("1", "standard error of dc_e_vec (delta method)"),
    "dc_e_y": ("1", "e_y of the DC bed impacts in the bin"),
    "dc_e_y_err": ("1", "standard error of dc_e_y"),
    "dc_bounces": ("1", "number of DC bed impacts in the bin"),
})


#: the coefficients of the rebound law, in the order of rebound_law_samples
LAW_COEFFICIENTS = ("a", "b", "a_y", "b_y")

register({
    "rebound_law_samples": ("1", "bootstrap samples of the fitted rebound-law coefficients "
                                 "(shots resampled per angle, the constrained fit repeated)"),
    "sample": ("1", "index of a bootstrap sample of the rebound-law fit"),
    "coefficient": ("1", "coefficient of the rebound law: a, b (e = a - b sin(theta)), a_y, b_y "
                         "(e_y = a_y/sqrt(sin(theta)) - b_y)"),
})


def law_dataset(result: dict, fit_to: str, paper_law, nominal_angles, contacts_mean,
                config_section, attrs=None, curves=None) -> xr.Dataset:
    """Per-angle restitution, the fitted law and the paper's (results/rebound/law.nc).

    a, b, a_y, b_y fit the definition fit_to of e (e_vec or e); alt_* fit the other one.
    The *_err of the coefficients are bootstrap standard errors, the standard deviations
    of rebound_law_samples, the bootstrap's fits (sample x coefficient).
    """
    per_angle = result["angles"]
    chosen, other = result[fit_to], result["e" if fit_to == "e_vec" else "e_vec"]
    data = {k: ("impact_angle", per_angle[k]) for k in _PER_ANGLE}
    data["nominal_angle"] = ("impact_angle", np.asarray(nominal_angles, float))
    data["contacts_mean"] = ("impact_angle", np.asarray(contacts_mean, float))
    data["e_fit_residual"] = ("impact_angle", chosen["e_residual"])
    data["e_y_fit_residual"] = ("impact_angle", chosen["e_y_residual"])
    data["fit_chi2_per_dof"] = ((), chosen["chi2_per_dof"])
    data["alt_fit_chi2_per_dof"] = ((), other["chi2_per_dof"])
    for c in ("a", "b", "a_y", "b_y"):
        data[c] = ((), chosen[c])
        data[c + "_err"] = ((), chosen[c + "_bootstrap_err"])
        data["alt_" + c] = ((), other[c])
        data["alt_" + c + "_err"] = ((), other[c + "_bootstrap_err"])
        data["paper_" + c] = ((), getattr(paper_law, c))
    data["rebound_law_samples"] = (("sample", "coefficient"), chosen["bootstrap_samples"])
    coords = {"impact_angle": per_angle["impact_angle"],
              "sample": np.arange(len(chosen["bootstrap_samples"])),
              "coefficient": np.array(LAW_COEFFICIENTS, dtype=object)}
    if curves is not None:   # {"angle", "e", "e_y", "paper_e", "paper_e_y"}: the laws drawn
        coords["curve_angle"] = curves["angle"]
        for key, name in (("e", "law_e_curve"), ("e_y", "law_e_y_curve"),
                          ("paper_e", "paper_e_curve"), ("paper_e_y", "paper_e_y_curve")):
            data[name] = ("curve_angle", curves[key])
    return make_dataset(data, coords,
                        "Restitution of impacts on the rigid bumpy bed and the fitted rebound law",
                        config_section, {"fit_to": fit_to, "alt_fit_to": "e" if fit_to == "e_vec" else "e_vec",
                                         **(attrs or {})})


def rebound_law_from_dataset(ds: xr.Dataset, sample: int | None = None):
    """The fitted ReboundLaw stored in a law.nc dataset, or its bootstrap sample `sample`
    (an index of rebound_law_samples)."""
    from ..params import ReboundLaw

    if sample is None:
        a, b, a_y = (float(ds[k]) for k in ("a", "b", "a_y"))
    else:
        count = ds.sizes.get("sample", 0)
        if not (isinstance(sample, (int, np.integer)) and 0 <= sample < count):
            raise ValueError(f"sample = {sample!r}: law.nc holds {count} bootstrap samples "
                             f"(an integer in [0, {count}) is allowed)")
        drawn = ds["rebound_law_samples"].isel(sample=int(sample))
        a, b, a_y = (float(drawn.sel(coefficient=k)) for k in ("a", "b", "a_y"))
    # b_y is stored too; recompute it so that the constraint holds to round-off
    return ReboundLaw(a=a, b=b, a_y=a_y, b_y=a_y - a + b, source="fitted")


_SENSITIVITY = ("e", "e_err", "e_vec", "e_vec_err", "e_y", "e_y_err", "impact_angle")
for _group, _dims in (("speed", "shot_speed"), ("scenario", "scenario")):
    register({f"{name}_by_{_group}": (VARIABLES[name][0], f"{VARIABLES[name][1]}, by "
                                                          f"{_dims.replace('_', ' ')} and angle")
              for name in _SENSITIVITY})
register({f"{c}_by_scenario": (VARIABLES[c][0], f"{VARIABLES[c][1]}, by scenario")
          for c in ("a", "b", "a_y", "b_y", "fit_chi2_per_dof")})


register({
    **{f"{c}_by_speed": (VARIABLES[c][0], f"{VARIABLES[c][1]}, fitted at each shot speed")
       for c in ("a", "b", "a_y", "b_y")},
    "fit_chi2_per_dof_by_speed": ("1", "chi^2 per degree of freedom of the fit at each shot speed"),
    "normal_class": ("1", "class of normal (90 deg) impacts: the bed spheres touched"),
    "normal_fraction": ("1", "fraction of the normal shots in the class"),
    "normal_e": ("1", "per-shot mean restitution e of the normal shots in the class"),
    "normal_e_err": ("1", "standard error of normal_e"),
    "normal_e_vec": ("1", "mean-vector restitution e_vec of the normal shots in the class"),
    "normal_e_vec_err": ("1", "standard error of normal_e_vec"),
    **{f"no_spin_{k}": ("1", f"{k} of the same shots without incoming spin")
       for k in ("e", "e_vec", "e_y", "a", "b", "a_y", "b_y")},
    "head_on_restitution": ("1", "-v_y,out/v_y,in of a vertical shot on top of one bed sphere"),
    "immobile_normal_restitution": ("1", "closed-form normal restitution of the contact law "
                                         "against an immobile sphere (effective mass m)"),
    "binary_normal_restitution": ("1", "closed-form normal restitution of the contact law for "
                                       "two equal free spheres (effective mass m/2)"),
})


def sensitivity_dataset(by_speed, by_scenario, fits, scenarios, speeds, angles, config_section,
                        normal=None, head_on=None):
    """e, e_vec, e_y against shot speed and DEM scenario, the law fitted at each, and the
    split of normal impacts (results/rebound/sensitivity.nc)."""
    from ..dem.shots import NORMAL_CLASSES

    data = {f"{k}_by_speed": (("shot_speed", "nominal_angle"), by_speed[k]) for k in _SENSITIVITY}
    for c in ("a", "b", "a_y", "b_y", "chi2_per_dof"):
        name = f"{c}_by_speed" if c != "chi2_per_dof" else "fit_chi2_per_dof_by_speed"
        if "fit_" + c in by_speed:
            data[name] = ("shot_speed", by_speed["fit_" + c])
    coords_extra = {}
    if normal is not None:
        for k in ("fraction", "e", "e_err", "e_vec", "e_vec_err"):
            data["normal_" + k] = ("normal_class", normal[k])
        coords_extra["normal_class"] = np.array(NORMAL_CLASSES, dtype=object)
    for k, v in (head_on or {}).items():
        data[k] = ((), v)
    for k in _SENSITIVITY:
        data[f"{k}_by_scenario"] = (("scenario", "nominal_angle"), np.array([r[k] for r in by_scenario]))
    for c in ("a", "b", "a_y", "b_y"):
        data[f"{c}_by_scenario"] = ("scenario", np.array([f[c] for f in fits]))
    data["fit_chi2_per_dof_by_scenario"] = ("scenario", np.array([f["chi2_per_dof"] for f in fits]))
    return make_dataset(data, {"shot_speed": np.asarray(speeds, float),
                               "nominal_angle": np.asarray(angles, float),
                               "scenario": np.array(scenarios, dtype=object), **coords_extra},
                        "Sensitivity of the restitution to shot speed, bed variant and damping",
                        config_section)


def robustness_dataset(rows, steps_per_contact, shots, config_section):
    """Stiff and extreme impact shots, one row per case (results/rebound/robustness.nc)."""
    keys = [k for k in rows[0] if k not in ("case_label", "outcome")]
    data = {k: ("extreme_case", np.array([r[k] for r in rows])) for k in keys}
    data["case_label"] = ("extreme_case", np.array([r["case_label"] for r in rows], dtype=object))
    data["outcome"] = ("extreme_case", np.array([r["outcome"] for r in rows], dtype=object))
    return make_dataset(data, {"extreme_case": np.arange(len(rows))},
                        "Impact shots in stiff and extreme cases", config_section,
                        {"steps_per_contact": steps_per_contact, "shots_per_case": shots})


_SHOT_CONVERGENCE = ("e", "e_vec", "e_y", "a", "b", "a_y", "b_y")
register({
    "shots_per_angle": ("1", "shots per angle N of a campaign of the statistical study"),
    "repeat": ("1", "index of an independent campaign (seed) of the statistical study"),
    "quantity": ("1", "which statistic: per-angle e, e_vec, e_y or fitted coefficient a, b, a_y, b_y"),
    "time_step": (TIME, "contact time step dt = t_c / n_c"),
    "discretisation_error": ("1", "|X(n_c) - X(reference n_c)| over the same shots; for e, e_vec, "
                             "e_y the largest over the angles"),
    "discretisation_order": ("1", "measured order p of the discretisation error ~ n_c^-p "
                             "(least squares in log-log over the finer half of n_c; 2 expected)"),
    "discretisation_wall_time": ("s", "solver wall time of the discretisation study's shots at n_c"),
    "discretisation_shots_ok": ("1", "shots of the discretisation study that ended with a rebound, at n_c"),
    "reference_wall_time": ("s", "solver wall time of the discretisation study's shots at the reference n_c"),
    "reference_shots_ok": ("1", "shots at the reference n_c that ended with a rebound"),
    "statistical_error": ("1", "standard deviation of X over independent campaigns of N shots per "
                          "angle; for e, e_vec, e_y the largest over the angles"),
    "statistical_exponent": ("1", "measured exponent q of the statistical error ~ N^q "
                             "(least squares in log-log; -1/2 expected)"),
    "statistical_exponent_err": ("1", "standard error of statistical_exponent, from the relative "
                                 "uncertainty 1/sqrt(2 (repeats - 1)) of each spread"),
    "statistical_wall_time": ("s", "mean solver wall time of one campaign of N shots per angle"),
})
for _name in _SHOT_CONVERGENCE:
    _units, _meaning = VARIABLES[_name]
    register({f"{_name}_by_steps": (_units, f"{_meaning}, at each n_c (discretisation study)"),
              f"{_name}_reference": (_units, f"{_meaning}, at the reference n_c (discretisation study)"),
              f"{_name}_by_shots": (_units, f"{_meaning}, at each N and repeat (statistical study)")})


def shot_convergence_dataset(discretisation: dict, statistics: dict, steps, time_steps,
                             shots_per_angle, angles, config_section, attrs) -> xr.Dataset:
    """Work-precision study of the impact shots (results/convergence/impact_shots.nc):
    the dicts of saltpipe.dem.convergence's discretisation_study and statistical_study."""
    from ..dem.convergence import PER_ANGLE, QUANTITIES

    data = {}
    for q in QUANTITIES:
        per_angle = q in PER_ANGLE
        data[f"{q}_by_steps"] = (("steps_per_contact", "nominal_angle") if per_angle
                                 else "steps_per_contact", discretisation[f"{q}_by_steps"])
        data[f"{q}_reference"] = ("nominal_angle" if per_angle else (), discretisation[f"{q}_reference"])
        data[f"{q}_by_shots"] = (("shots_per_angle", "repeat", "nominal_angle") if per_angle
                                 else ("shots_per_angle", "repeat"), statistics[f"{q}_by_shots"])
    data["discretisation_error"] = (("quantity", "steps_per_contact"),
                                    discretisation["discretisation_error"])
    data["statistical_error"] = (("quantity", "shots_per_angle"), statistics["statistical_error"])
    data["discretisation_order"] = ("quantity", discretisation["discretisation_order"])
    for name in ("statistical_exponent", "statistical_exponent_err"):
        data[name] = ("quantity", statistics[name])
    for name in ("discretisation_wall_time", "discretisation_shots_ok"):
        data[name] = ("steps_per_contact", discretisation[name])
    for name in ("reference_wall_time", "reference_shots_ok"):
        data[name] = ((), discretisation[name])
    data["statistical_wall_time"] = ("shots_per_angle", statistics["statistical_wall_time"])
    data["time_step"] = ("steps_per_contact", np.asarray(time_steps, float))
    repeats = statistics["a_by_shots"].shape[1]
    coords = {"steps_per_contact": np.asarray(steps, int), "nominal_angle": np.asarray(angles, float),
              "shots_per_angle": np.asarray(shots_per_angle, int), "repeat": np.arange(repeats),
              "quantity": np.array(QUANTITIES, dtype=object)}
    return make_dataset(data, coords, "Impact shots: discretisation and statistical error against "
                        "wall time", config_section, attrs)


# --- the LAMMPS cross-check of the impact shots (saltpipe.verification.lammps) ---------------
register({
    "lammps_steps_per_contact": ("1", "LAMMPS time steps per normal contact time, t_c / dt"),
    "lammps_time_step": (TIME, "LAMMPS time step dt = t_c / lammps_steps_per_contact"),
    "crosscheck_saltpipe": ("1", "saltpipe's e, e_vec or e_y at verification.saltpipe_steps_per_contact, "
                            "friction bound mu |f_n| as LAMMPS, paired shots"),
    "crosscheck_lammps": ("1", "LAMMPS's e, e_vec or e_y, paired shots"),
    "crosscheck_lammps_extrapolated": ("1", "LAMMPS's e, e_vec or e_y extrapolated to dt -> 0 (first "
                                            "order, per shot, from its two time steps)"),
    "crosscheck_difference": ("1", "paired difference saltpipe - LAMMPS extrapolated to dt -> 0"),
    "crosscheck_difference_err": ("1", "standard error of crosscheck_difference (per-shot differences; "
                                  "delta method for e_vec and e_y)"),
    "crosscheck_lammps_dt_error": ("1", "|LAMMPS(coarse dt) - LAMMPS(fine dt)|: LAMMPS's time-step error "
                                   "at its finest step (first order)"),
    "crosscheck_allowed": ("1", "allowed |difference|: 3 crosscheck_difference_err + crosscheck_lammps_dt_error"),
    "crosscheck_pass": ("1", "1 if |crosscheck_difference| <= crosscheck_allowed, else 0"),
    "crosscheck_saltpipe_configured": ("1", "saltpipe's e, e_vec or e_y at impact_shots.steps_per_contact "
                                       "(friction bound mu |f_n|)"),
    "crosscheck_configured_difference": ("1", "paired difference saltpipe at impact_shots.steps_per_contact "
                                         "- LAMMPS at its finest time step"),
    "crosscheck_configured_difference_err": ("1", "standard error of crosscheck_configured_difference"),
    "crosscheck_configured_allowed": ("1", "3 crosscheck_configured_difference_err + crosscheck_lammps_dt_error"),
    "crosscheck_configured_pass": ("1", "1 if |crosscheck_configured_difference| <= "
                                   "crosscheck_configured_allowed, else 0 (for information)"),
    "crosscheck_saltpipe_positive_bound": ("1", "saltpipe's e, e_vec or e_y with its default friction "
                                           "bound mu max(f_n, 0)"),
    "friction_bound_effect": ("1", "saltpipe with mu max(f_n, 0) - saltpipe with mu |f_n|, paired shots"),
    "friction_bound_effect_err": ("1", "standard error of friction_bound_effect"),
    "shots_paired": ("1", "shots that rise through the measurement level in every run compared"),
    "shots_uncrossed_saltpipe": ("1", "shots whose rebound in saltpipe does not rise through the level"),
    "shots_uncrossed_lammps": ("1", "shots that had not risen through the level when LAMMPS stopped"),
    "saltpipe_wall_time": ("s", "wall time of saltpipe's shots at impact_shots.steps_per_contact"),
    "saltpipe_check_wall_time": ("s", "wall time of saltpipe's shots at verification.saltpipe_steps_per_contact"),
    "lammps_wall_time": ("s", "wall time of the LAMMPS process running the same shots (start-up included)"),
    "lammps_steps": ("1", "time steps of the LAMMPS run"),
    "head_on_e_n_closed_form": ("1", "normal restitution of the linear spring-dashpot against an immobile "
                                "sphere (effective mass m), closed form"),
    "head_on_e_n_free_pair": ("1", "normal restitution with a free pair's effective mass m/2 (the other "
                              "mapping of LAMMPS's damping)"),
    "head_on_e_n_saltpipe": ("1", "normal restitution of saltpipe's vertical shot on top of a bed sphere"),
    "head_on_e_n_lammps": ("1", "normal restitution of LAMMPS's vertical shot on top of a bed sphere"),
    "head_on_allowed": ("1", "allowed |LAMMPS - closed form| of the head-on shot: 2 |LAMMPS(coarse) - "
                        "LAMMPS(fine)|"),
    "head_on_pass": ("1", "1 if the head-on shot's LAMMPS e_n is within head_on_allowed of the closed form"),
})

_CROSSCHECK = {"saltpipe": "crosscheck_saltpipe", "difference": "crosscheck_difference",
               "lammps_extrapolated": "crosscheck_lammps_extrapolated",
               "difference_err": "crosscheck_difference_err",
               "lammps_dt_error": "crosscheck_lammps_dt_error", "allowed": "crosscheck_allowed",
               "passed": "crosscheck_pass", "saltpipe_configured": "crosscheck_saltpipe_configured",
               "configured_difference": "crosscheck_configured_difference",
               "configured_difference_err": "crosscheck_configured_difference_err",
               "configured_allowed": "crosscheck_configured_allowed",
               "configured_passed": "crosscheck_configured_pass",
               "saltpipe_positive_bound": "crosscheck_saltpipe_positive_bound",
               "friction_bound_effect": "friction_bound_effect",
               "friction_bound_effect_err": "friction_bound_effect_err"}


def lammps_verification_dataset(result: dict, config_section) -> xr.Dataset:
    """The LAMMPS cross-check of the impact shots (results/verification/lammps.nc), from
    the dict of saltpipe.verification.lammps.cross_check."""
    angle, quantity, steps = "nominal_angle", "quantity", "lammps_steps_per_contact"
    data = {name: ((angle, quantity), np.asarray(result[key]))
            for key, name in _CROSSCHECK.items()}
    data["crosscheck_lammps"] = ((angle, quantity, steps), np.asarray(result["lammps"]))
    for name in ("shots_paired", "shots_uncrossed_saltpipe", "saltpipe_wall_time",
                 "saltpipe_check_wall_time"):
        data[name] = (angle, np.asarray(result[name]))
    for name in ("shots_uncrossed_lammps", "lammps_wall_time", "lammps_steps"):
        data[name] = ((angle, steps), np.asarray(result[name]))
    data["lammps_time_step"] = (steps, np.asarray(result["time_steps"], float))
    h = result["head_on"]
    data["head_on_e_n_closed_form"] = ((), float(h["closed_form"]))
    data["head_on_e_n_free_pair"] = ((), float(h["free_pair"]))
    data["head_on_e_n_saltpipe"] = ((), float(h["saltpipe"]))
    data["head_on_e_n_lammps"] = (steps, np.array([h["lammps"][int(n)]
                                                   for n in result["steps_per_contact"]]))
    data["head_on_allowed"] = ((), float(h["allowed"]))
    data["head_on_pass"] = ((), np.int8(h["passed"]))
    coords = {angle: np.asarray(result["angles"], float),
              quantity: np.array(result["quantities"], dtype=object),
              steps: np.asarray(result["steps_per_contact"], int)}
    all_pass = bool(np.all(np.asarray(result["passed"]) == 1) and h["passed"])
    attrs = {"lammps_version": result["lammps_version"], "measurement_level": result["level"],
             "shot_speed": result["speed"], "shots_per_angle": result["shots_per_angle"],
             "seed": result["seed"], "max_time": result["max_time"],
             "saltpipe_steps_per_contact": result["saltpipe_steps_per_contact"],
             "configured_steps_per_contact": result["configured_steps_per_contact"],
             "all_pass": int(all_pass)}
    return make_dataset(data, coords, "Impact shots: saltpipe against LAMMPS on the same shots",
                        config_section, attrs)
