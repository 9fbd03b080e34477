"""Datasets of the PT models: the analytical and numerical families, the trajectory of
figure 12, Sh_c(St), the stability classification and the PT studies.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..pt.stability import above_unstable_branch, boundary_values, stable_branch_value
from .netcdf import make_dataset
from .variables import LENGTH, RATE, STRESS, TIME, VARIABLES, VELOCITY, register, set_flags


#: the codes of a PT member's `stable`
STABLE_FLAGS = {0: "unstable", 1: "stable"}
#: Per-member variables of an analytical PT family, in file order.
ANALYTIC_MEMBERS = (
    "rebound_vx", "rebound_speed", "rebound_angle", "impact_vx", "impact_vy", "impact_speed",
    "impact_angle", "e", "e_y", "flight_time", "apex_time", "jump_height", "jump_length",
    "fluid_shear_rate", "fluid_velocity_apex", "fluid_stress_bed", "particle_stress_bed",
    "vertical_mass_flux", "concentration_bed", "concentration_bed_ascending", "flux",
    "hold_up", "max_abs_eigenvalue", "stable", "jacobian_fd_discrepancy", "hold_up_clamped",
)
register({"analytic_critical_shields": ("rho_p g' d", "critical Shields number Sh_c of the "
                                                     "analytical PT with the same rebound law"),
          "shields_over_critical": ("1", "Sh over the numerical PT's transport threshold Sh_c of "
                                         "the rebound law used (NaN where not known to this file)"),
          "shields_over_critical_analytic": ("1", "Sh over the analytical PT's transport threshold "
                                                  "Sh_c of the rebound law used")})
register({"hold_up_clamped": ("1", "the member's M rounded below 0 at an M = 0 end of the "
                                   "family and was set to 0, with Q, c(0) and s(0)")})


def analytic_family_dataset(family, config_section) -> xr.Dataset:
    """Dataset of one analytical PT family (results/pt_analytic/<case>.nc)."""
    from ..pt.analytic import STATUS_FLAGS

    m = family.members
    n = len(m["rebound_vy"]) if m else 0
    empty = np.empty(0)
    data = {name: ("rebound_vy", m.get(name, empty)) for name in ANALYTIC_MEMBERS}
    data["status"] = ("rebound_vy", m.get("status", np.empty(0, dtype=np.int8)))
    eig = m.get("eigenvalues", np.empty((0, 2), dtype=complex))
    data["eigenvalue_real"] = (("rebound_vy", "mode"), eig.real)
    data["eigenvalue_imag"] = (("rebound_vy", "mode"), eig.imag)
    data["jacobian"] = (("rebound_vy", "jacobian_row", "jacobian_col"),
                        m.get("jacobian", np.empty((0, 2, 2))))
    for name, value in family.scalars.items():
        data[name] = ((), value)
    flow, law = family.flow, family.law
    ds = make_dataset(
        data,
        {"rebound_vy": m.get("rebound_vy", empty), "mode": [0, 1],
         "jacobian_row": ["rebound_vx", "rebound_vy"], "jacobian_col": ["rebound_vx", "rebound_vy"]},
        f"Analytical periodic-trajectory family, St = {flow.St:g}, Sh = {flow.Sh:g}", config_section,
        {"members": n, "status": np.int8(family.status), "status_message": family.message,
         "rebound_source": law.source, "rebound_a": law.a, "rebound_b": law.b,
         "rebound_a_y": law.a_y, "rebound_b_y": law.b_y},
        case=(flow.St, flow.Sh))
    set_flags(ds, "status", STATUS_FLAGS)
    set_flags(ds, "stable", STABLE_FLAGS)
    return ds


def trajectory_dataset(traj: dict, St: float, config_section) -> xr.Dataset:
    """Dataset of one analytical trajectory x(t), y(t) (figure 12)."""
    scalars = ("rebound_vy", "rebound_vx", "impact_vx", "impact_vy", "flight_time",
               "apex_time", "jump_height", "jump_length", "fluid_velocity_apex", "impact_angle")
    return make_dataset({"x": ("trajectory_time", traj["x"]), "y": ("trajectory_time", traj["y"]),
                         **{k: ((), traj[k]) for k in scalars}},
                        {"trajectory_time": traj["time"]},
                        f"Analytical periodic trajectory, St = {St:g}, w = {traj['rebound_vy']:g}",
                        config_section, {"St": St})


def critical_shields_dataset(table: dict, config_section) -> xr.Dataset:
    """Dataset of Sh_c(St) and the curves S(0)(w) (results/pt_analytic/critical_shields.nc)."""
    from ..pt.analytic import STATUS_FLAGS

    ds = make_dataset(
        {"critical_shields": ("St", table["critical_shields"]),
         "critical_rebound_vy": ("St", table["critical_rebound_vy"]),
         "critical_shields_St2": ("St", table["critical_shields"] * table["St"] ** 2),
         "status": ("St", table["status"]),
         "fluid_stress_bed_curve": (("curve_St", "curve_rebound_vy"), table["curves"])},
        {"St": table["St"], "curve_St": table["curve_St"],
         "curve_rebound_vy": table["curve_rebound_vy"]},
        "Critical Shields number of the analytical PT model", config_section)
    set_flags(ds, "status", STATUS_FLAGS)
    return ds


NUMERIC_PROFILES = ("fluid_velocity", "particle_vx_ascending", "particle_vx_descending",
                    "particle_vx", "concentration", "particle_stress", "fluid_stress")
register({"profile_" + name: (VARIABLES[name][0], VARIABLES[name][1] + ", of the member at profile_hold_up")
          for name in NUMERIC_PROFILES + ("jump_height", "jump_length", "flux", "rebound_vy")})


def numeric_family_dataset(family, rows, stability, cap, profiles_by_member, profile_members,
                           heights, config_section) -> xr.Dataset:
    """Dataset of one numerical PT family (results/pt_numeric/<case>.nc): members along
    rebound_vy (rows: the solver's per-member quantities, pt.numeric.family_quantities) with
    their profiles on height_fraction, and the profiles of the stable-branch members at the
    config's hold-ups (profile_hold_up)."""
    from ..pt.numeric import STATUS_FLAGS

    flow = family.flow
    members = family.members
    n = len(members)
    names = [k for k in ANALYTIC_MEMBERS if k not in ("max_abs_eigenvalue", "stable",
                                                      "jacobian_fd_discrepancy", "fluid_shear_rate",
                                                      "hold_up_clamped")]
    data = {k: ("rebound_vy", np.array([r.get(k, np.nan) for r in rows])) for k in names}
    data["hold_up_clamped"] = ("rebound_vy", np.array([m.clamped for m in members], np.int8))
    data["status"] = ("rebound_vy", np.array([m.status for m in members], np.int8))
    data["solver_message"] = ("rebound_vy", np.array([m.message for m in members], dtype=object))
    data["solver_nodes"] = ("rebound_vy", np.array([m.nodes for m in members]))
    data["wall_time"] = ("rebound_vy", np.array([m.wall_time for m in members]))
    stab = stability or {}
    if stab:
        eig = stab["eigenvalues"]
        data.update(
            jacobian=(("rebound_vy", "jacobian_row", "jacobian_col"), stab["jacobian"]),
            eigenvalue_real=(("rebound_vy", "mode"), eig.real),
            eigenvalue_imag=(("rebound_vy", "mode"), eig.imag),
            max_abs_eigenvalue=("rebound_vy", stab["max_abs_eigenvalue"]),
            stable=("rebound_vy", stab["stable"]),
            stability_status=("rebound_vy", stab["stability_status"]),
            jacobian_step_check=("rebound_vy", stab["jacobian_step_check"]),
            stability_boundary_rebound_vy=((), stab["stability_boundary_rebound_vy"]),
            stability_changes=((), stab["stability_changes"]),
            stability_wall_time=((), stab["wall_time"]))
    if cap is not None:
        data["hold_up_cap_sensitivity"] = ("rebound_vy", cap[0])
        data["flux_cap_sensitivity"] = ("rebound_vy", cap[1])
    for name in NUMERIC_PROFILES:
        data[name] = (("rebound_vy", "height_fraction"),
                      np.array([p[name] if p else np.full(len(heights), np.nan)
                                for p in profiles_by_member]).reshape(n, len(heights)))
        data["profile_" + name] = (("profile_hold_up", "height_fraction"),
                                   np.array([p[name] for _, p in profile_members]).reshape(
                                       len(profile_members), len(heights)))
    for name in ("jump_height", "jump_length", "flux", "rebound_vy"):
        data["profile_" + name] = ("profile_hold_up", np.array([q[name] for q, _ in profile_members]))
    for name, value in family.scalars.items():
        data[name] = ((), value)
    data["family_wall_time"] = ((), family.wall_time)
    coords = {"rebound_vy": [m.w for m in members], "height_fraction": np.asarray(heights, float),
              "profile_hold_up": [q["hold_up"] for q, _ in profile_members],
              "mode": [0, 1], "jacobian_row": ["rebound_vx", "rebound_vy"],
              "jacobian_col": ["rebound_vx", "rebound_vy"]}
    ds = make_dataset(data, coords, f"Numerical periodic-trajectory family, St = {flow.St:g}, "
                      f"Sh = {flow.Sh:g}", config_section,
                      {"members": n, "status": np.int8(family.status),
                       "status_message": family.message, "rebound_source": family.law.source,
                       "rebound_a": family.law.a, "rebound_b": family.law.b,
                       "rebound_a_y": family.law.a_y, "rebound_b_y": family.law.b_y},
                      case=(flow.St, flow.Sh))
    for var in ("status", "stability_status"):
        if var in ds:
            set_flags(ds, var, STATUS_FLAGS)
    if "stable" in ds:
        set_flags(ds, "stable", STABLE_FLAGS)
    return ds


for _model in ("analytic", "numeric"):
    register({f"{_model}_{name}": (VARIABLES[name][0], f"{_model} PT: {VARIABLES[name][1]}")
              for name in ("rebound_vy", "hold_up", "flux", "stable", "max_abs_eigenvalue")})
    for _name, _what in (("rebound_vy", "w"), ("hold_up", "M"), ("flux", "Q")):
        register({f"{_model}_boundary_{_name}": (
                      VARIABLES[_name][0], f"{_model} PT: {_what} where the stability label changes"),
                  f"{_model}_fold_{_name}": (VARIABLES[_name][0], f"{_model} PT: {_what} at the fold")})
    register({f"{_model}_impact_angle": ("degree", f"{_model} PT: impact angle theta"),
              f"{_model}_impact_speed": (VELOCITY, f"{_model} PT: impact speed |xi-(0)|"),
              f"{_model}_in_law_range": ("1", f"{_model} PT: the member's impact angle and speed "
                                              "lie in the impact shots' calibrated range "
                                              "(law_range_angles, law_range_speeds)")})
register({"analytic_member": ("1", "index of an analytical PT family member"),
          "numeric_member": ("1", "index of a numerical PT family member")})


def in_law_range(impact_angle, impact_speed, law_range: dict) -> np.ndarray:
    """1 where an impact (angle in degrees, speed) lies in the impact shots' calibrated
    range law_range = {"angles": (lo, hi), "speeds": (lo, hi)}, else 0 (0 where NaN)."""
    angle, speed = np.asarray(impact_angle, float), np.asarray(impact_speed, float)
    (a0, a1), (v0, v1) = law_range["angles"], law_range["speeds"]
    with np.errstate(invalid="ignore"):
        return ((angle >= a0) & (angle <= a1) & (speed >= v0) & (speed <= v1)).astype(np.int8)


def stability_dataset(analytic_ds: xr.Dataset, numeric_ds: xr.Dataset, config_section,
                      law_range: dict | None = None) -> xr.Dataset:
    """Both families in the (M, Q) plane with their stability labels, and where each
    model's label changes (results/stability/<case>.nc); with law_range (in_law_range),
    whether each member's impact lies in the range the impact shots calibrated the rebound
    law on."""
    data, coords = {}, {}
    for model, ds in (("analytic", analytic_ds), ("numeric", numeric_ds)):
        dim = f"{model}_member"
        n = ds.sizes["rebound_vy"]
        coords[dim] = np.arange(n)
        for name in ("hold_up", "flux", "stable", "max_abs_eigenvalue"):
            values = ds[name].values if name in ds else np.full(n, np.nan)
            data[f"{model}_{name}"] = (dim, values)
        data[f"{model}_rebound_vy"] = (dim, ds["rebound_vy"].values)
        if law_range is not None:
            angle = ds["impact_angle"].values if "impact_angle" in ds else np.full(n, np.nan)
            speed = ds["impact_speed"].values if "impact_speed" in ds else np.full(n, np.nan)
            data[f"{model}_impact_angle"] = (dim, angle)
            data[f"{model}_impact_speed"] = (dim, speed)
            data[f"{model}_in_law_range"] = (dim, in_law_range(angle, speed, law_range))
        w_b = float(ds["stability_boundary_rebound_vy"]) if "stability_boundary_rebound_vy" in ds else np.nan
        at_boundary = boundary_values(ds["rebound_vy"].values,
                                      {k: ds[k].values for k in ("hold_up", "flux")}, w_b)
        for name in ("rebound_vy", "hold_up", "flux"):
            key = "fold_" + name
            data[f"{model}_fold_{name}"] = ((), float(ds[key]) if key in ds else np.nan)
            data[f"{model}_boundary_{name}"] = ((), w_b if name == "rebound_vy" else at_boundary[name])
    attrs = {}
    if law_range is not None:
        attrs = {"law_range_angles": [float(a) for a in law_range["angles"]],
                 "law_range_speeds": [float(v) for v in law_range["speeds"]]}
    ds = make_dataset(data, coords, "Stability of the periodic trajectories: analytical and "
                      "numerical families", config_section, attrs,
                      case=(analytic_ds.attrs["St"], analytic_ds.attrs["Sh"]))
    for model in ("analytic", "numeric"):
        if f"{model}_in_law_range" in ds:
            set_flags(ds, f"{model}_in_law_range", {0: "outside", 1: "inside"})
    return ds


register({
    "setting": ("1", "index of a solver setting of the convergence study"),
    "member": ("1", "which member: on the stable branch or at the fold"),
    "method": ("1", "collocation (solve_bvp) or shooting (DOP853 + Newton)"),
    "tolerance": ("1", "solve_bvp tolerance or shooting rtol"),
    "initial_nodes": ("1", "initial mesh nodes (collocation)"),
    "hold_up_error": ("1", "relative error of M against the finest shooting solution"),
    "flux_error": ("1", "relative error of Q against the finest shooting solution"),
})


def pt_convergence_dataset(study: dict, defaults: dict, config_section) -> xr.Dataset:
    """Error against cost of the numerical PT methods (results/convergence/pt_numeric.nc)."""
    from ..pt.numeric import STATUS_FLAGS

    data = {}
    for key, value in study.items():
        data[key] = ("setting", value.astype(object) if value.dtype.kind in "US" else value)
    data["solver_nodes"] = ("setting", study["solver_nodes"])
    ds = make_dataset(data, {"setting": np.arange(len(study["method"]))},
                      "Numerical PT: error of M and Q against wall time", config_section,
                      {f"default_{k}": v for k, v in defaults.items()})
    set_flags(ds, "status", STATUS_FLAGS)
    return ds


register({
    "shields_factor": ("1", "Sh / Sh_c(St) of the case"),
    "members_failed": ("1", "members that did not converge"),
    "low_end_jump_height": (LENGTH, "jump height H of the converged member of least w (the low-w end, where that has a trajectory)"),
    "fold_max_abs_eigenvalue": ("1", "largest |eigenvalue| at the member nearest the fold"),
    "low_end_max_abs_eigenvalue": ("1", "largest |eigenvalue| at the converged member of least w"),
    "Sh": (STRESS, "Shields number Sh"),
})


def pt_extremes_dataset(rows, config_section) -> xr.Dataset:
    """Stiff and extreme cases of the numerical PT (results/convergence/pt_numeric_extremes.nc)."""
    from ..pt.numeric import STATUS_FLAGS

    data = {k: ("extreme_case",
                np.array([r[k] for r in rows], dtype=object if k == "outcome" else None))
            for k in rows[0]}
    ds = make_dataset(data, {"extreme_case": np.arange(len(rows))},
                      "Numerical PT in stiff and extreme cases", config_section)
    set_flags(ds, "status", STATUS_FLAGS)
    return ds


# --- the stable numerical PT at a hold-up, and DC bounces at small impact angles ---------
def above_unstable_pt(numeric: xr.Dataset, dc: xr.Dataset) -> bool:
    """pt.stability.above_unstable_branch of a case's DC runs (dc: results/dc/<case>.nc)
    against its numerical PT family (numeric: results/pt_numeric/<case>.nc)."""
    return above_unstable_branch(numeric["hold_up"].values, numeric["flux"].values,
                                 numeric["stable"].values == 1, dc["hold_up"].values,
                                 dc["flux"].values)


def stable_member_nearest(numeric: xr.Dataset | None, hold_up: float) -> dict | None:
    """The stable member of a numerical PT family (results/pt_numeric/<case>.nc) whose M is
    nearest hold_up in log M (members with M > 0): its flight_time, jump_height,
    impact_speed and hold_up; None if the family has no stable member (below threshold,
    or failed)."""
    if numeric is None or "stable" not in numeric or "hold_up" not in numeric:
        return None
    M = numeric["hold_up"].values
    pick = np.flatnonzero((numeric["stable"].values == 1) & np.isfinite(M) & (M > 0))
    if pick.size == 0:
        return None
    k = pick[np.argmin(np.abs(np.log(M[pick]) - np.log(hold_up)))]
    return {name: float(numeric[name].values[k])
            for name in ("flight_time", "jump_height", "impact_speed", "hold_up")}


def stable_pt_value(numeric: xr.Dataset, name: str, hold_up):
    """The numerical PT's `name` on its stable branch at hold_up (a number or an array),
    read from a results/pt_numeric/<case>.nc dataset: pt.stability.stable_branch_value
    (linear in log M; NaN outside the stable members' range)."""
    if numeric is None or name not in numeric or "hold_up" not in numeric:
        out = np.full(np.shape(hold_up), np.nan)
        return out if out.ndim else float(out)
    stable = numeric["stable"].values == 1 if "stable" in numeric else np.ones(numeric.sizes["rebound_vy"], bool)
    return stable_branch_value(numeric["hold_up"].values, numeric[name].values, stable, hold_up)


# --- study: the rebound law's uncertainty (results/studies/law_uncertainty/<case>.nc) ----
#: per-law quantities of the study -> their dimensions beside `sample`
LAW_UNCERTAINTY_QUANTITIES = {
    "fold_hold_up": (), "fold_flux": (), "fold_rebound_vy": (),
    "flux_at_hold_up": ("compared_hold_up",), "branch_flux": ("band_hold_up",),
    "critical_shields": ("threshold_St",), "case_critical_shields": (),
}
#: the laws solved beside the samples: rebound.source's fit and rebound.paper
LAW_UNCERTAINTY_REFERENCES = {"fitted": "with the fitted rebound law (law.nc a, b, a_y, b_y)",
                              "paper": "with the paper's rebound law (rebound.paper)"}
register({
    "compared_hold_up": ("rho_p d", "hold-up M (pt_numeric.profile_hold_ups) at which the flux "
                                    "of the branch above the fold is compared across rebound laws"),
    "band_hold_up": ("rho_p d", "hold-up M of the grid on which the flux of the branch above "
                                "the fold is compared across rebound laws"),
    "threshold_St": ("1", "Stokes number St of the analytical Sh_c(St) (critical_shields' grid)"),
    "flux_at_hold_up": ("rho_p d sqrt(g' d)", "flux Q of the numerical PT's branch above the "
                                              "fold (stable) at the hold-up, solved there"),
    "branch_flux": ("rho_p d sqrt(g' d)", "flux Q of the numerical PT's branch above the fold "
                                          "(stable) at the hold-up, interpolated in log M between "
                                          "its members (NaN beyond them or M_max)"),
    "case_critical_shields": (STRESS, "critical Shields number Sh_c of the analytical PT at the "
                                      "case's St"),
})
for _name in LAW_UNCERTAINTY_QUANTITIES:
    _units, _meaning = VARIABLES[_name]
    register({f"{_name}_std": (_units, f"standard deviation over the rebound law's bootstrap "
                                       f"samples of: {_meaning}"),
              f"{_name}_q025": (_units, f"2.5 % quantile over the rebound law's bootstrap samples "
                                        f"of: {_meaning}"),
              f"{_name}_q975": (_units, f"97.5 % quantile over the rebound law's bootstrap "
                                        f"samples of: {_meaning}"),
              **{f"{law}_{_name}": (_units, f"{_meaning}, {words}")
                 for law, words in LAW_UNCERTAINTY_REFERENCES.items()}})
register({f"{law}_{name}": (VARIABLES[name][0], f"{VARIABLES[name][1]}, {words}")
          for law, words in LAW_UNCERTAINTY_REFERENCES.items() for name in ("status", "wall_time")})


def law_uncertainty_dataset(samples: list[dict], references: dict, coefficients, hold_ups,
                            band_hold_ups, St_values, case, config_section) -> xr.Dataset:
    """The rebound law's uncertainty through the PT of one case: pt.law_uncertainty.
    law_solution of each bootstrap sample (on `sample`, with its coefficients (K, 4) as
    rebound_law_samples), of the laws of LAW_UNCERTAINTY_REFERENCES (fitted_*, paper_*),
    and the spread over the samples whose family converged (*_std, *_q025, *_q975).
    case: (St, Sh)."""
    from ..pt.law_uncertainty import SPREAD_QUANTILES, spread
    from ..pt.numeric import STATUS_CONVERGED, STATUS_FLAGS
    from .rebound import LAW_COEFFICIENTS

    status = np.array([s["status"] for s in samples], np.int8)
    data = {"status": ("sample", status),
            "wall_time": ("sample", np.array([s["wall_time"] for s in samples], float)),
            "rebound_law_samples": (("sample", "coefficient"),
                                    np.asarray(coefficients, float).reshape(len(samples), 4))}
    for name, dims in LAW_UNCERTAINTY_QUANTITIES.items():
        shape = tuple({"compared_hold_up": len(hold_ups), "band_hold_up": len(band_hold_ups),
                       "threshold_St": len(St_values)}[d] for d in dims)
        values = np.array([s[name] for s in samples], float).reshape((len(samples), *shape))
        data[name] = (("sample", *dims), values)
        for key, value in spread(values[status == STATUS_CONVERGED]).items():
            data[f"{name}_{key}"] = (dims, value)
        for law, solution in references.items():
            data[f"{law}_{name}"] = (dims, np.asarray(solution[name], float))
    for law, solution in references.items():
        data[f"{law}_status"] = ((), np.int8(solution["status"]))
        data[f"{law}_wall_time"] = ((), float(solution["wall_time"]))
    ds = make_dataset(data, {"sample": np.arange(len(samples)), "compared_hold_up":
                             np.asarray(hold_ups, float), "band_hold_up": np.asarray(band_hold_ups, float),
                             "threshold_St": np.asarray(St_values, float),
                             "coefficient": np.array(LAW_COEFFICIENTS, dtype=object)},
                      f"The rebound law's statistical uncertainty through the PT, St = {case[0]:g}, "
                      f"Sh = {case[1]:g}", config_section,
                      {"samples": len(samples),
                       "samples_failed": int(np.count_nonzero(status != STATUS_CONVERGED)),
                       "spread_quantiles": list(SPREAD_QUANTILES)}, case=case)
    for name in ("status", *(f"{law}_status" for law in references)):
        set_flags(ds, name, STATUS_FLAGS)
    return ds
